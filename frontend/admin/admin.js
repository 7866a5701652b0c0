// Administration pages (/admin/): one page, a section per register chosen by the address's
// hash (#instruments, #sites, ...). Supervisors and admins only; an observer is told so.
import "./text.js";
import { api, el, initI18n, languageSwitch, signOut, t, withLogin } from "../review/common.js";
import { renderRegister } from "./crud.js";
import { renderCatalogs, renderEop } from "./files.js";
import { renderKeys } from "./keys.js";
import { BASE_POINTS, CAMPAIGNS, INSTRUMENTS, SITES, USERS, atLeast } from "./resources.js";
import { problems } from "./servererrors.js";
import { enumText } from "./show.js";

const main = document.getElementById("main");

/** @typedef {(section: HTMLElement, ctx: object) => Promise<void>} Render */

/** [hash key, title key, render] of each section. @type {Array<[string, string, Render]>} */
export const SECTIONS = [
  ["instruments", "admin.sec.instruments", (s, ctx) => renderRegister(s, INSTRUMENTS, ctx)],
  ["sites", "admin.sec.sites", (s, ctx) => renderRegister(s, SITES, ctx)],
  ["base-points", "admin.sec.base_points", (s, ctx) => renderRegister(s, BASE_POINTS, ctx)],
  ["campaigns", "admin.sec.campaigns", (s, ctx) => renderRegister(s, CAMPAIGNS, ctx)],
  ["users", "admin.sec.users", (s, ctx) => renderRegister(s, USERS, ctx)],
  ["keys", "admin.sec.keys", renderKeys],
  ["catalogs", "admin.sec.catalogs", renderCatalogs],
  ["eop", "admin.sec.eop", renderEop],
];

function current() {
  const want = location.hash.replace(/^#/, "");
  return SECTIONS.find(([k]) => k === want) || SECTIONS[0];
}

/** The registers the forms pick from (users for observers and key owners, sites, the rule sets, ...). */
async function loadLists(ctx) {
  const [users, instruments, sites, basePoints, ruleSets] = await Promise.all([
    api("/api/v1/users"), api("/api/v1/instruments"), api("/api/v1/sites"), api("/api/v1/base-points"),
    api("/api/v1/rule-sets")]);
  ctx.lists = { users, instruments, sites, base_points: basePoints, rule_sets: ruleSets };
}

async function show(nav, section, ctx) {
  const [key, , render] = current();
  document.body.dataset.ready = "0";
  for (const a of nav.querySelectorAll("a")) a.setAttribute("aria-current", String(a.dataset.section === key));
  section.dataset.section = key;
  section.replaceChildren(el("p", {}, t("admin.loading")));
  try {
    await loadLists(ctx);
    await render(section, ctx);
  } catch (err) {
    section.replaceChildren(...problems(err).map((p) => el("p", { class: "error", role: "alert" }, `${t("admin.error")}: ${p.text}`)));
  }
  document.body.dataset.ready = "1";
}

async function start() {
  await initI18n();
  document.title = `StarCal — ${t("admin.title")}`;
  for (const n of /** @type {NodeListOf<HTMLElement>} */ (document.querySelectorAll("[data-i18n]"))) n.textContent = t(n.dataset.i18n);
  document.getElementById("lang").append(languageSwitch());
  let user;
  try {
    user = await withLogin(main, () => api("/api/v1/auth/me"));
  } catch (err) {
    main.replaceChildren(...problems(err).map((p) => el("p", { class: "error", role: "alert" }, p.text)));
    document.body.dataset.ready = "1";
    return;
  }
  document.getElementById("who").append(`${user.username} · ${enumText("role", user.role)} `,
    el("button", { type: "button", class: "secondary", id: "sign-out", onclick: signOut }, t("review.logout")));
  document.body.dataset.role = user.role;
  if (!atLeast(user.role, "supervisor")) {
    main.replaceChildren(el("p", { class: "verdict bad", id: "not-allowed", role: "alert" },
      t("admin.not_allowed", { user: user.username, role: enumText("role", user.role) })));
    document.body.dataset.ready = "1";
    return;
  }
  const ctx = { user, role: user.role, lists: {} };
  const nav = el("nav", { class: "admin-nav", id: "admin-nav", "aria-label": t("admin.title") },
    SECTIONS.map(([key, label]) => el("a", { href: `#${key}`, dataset: { section: key } }, t(label))));
  const section = el("section", { id: "admin-section" });
  main.replaceChildren(nav, section);
  window.addEventListener("hashchange", () => show(nav, section, ctx));
  await show(nav, section, ctx);
}

start();
