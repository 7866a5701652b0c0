// History dashboard: pick an instrument or an observer (click 1) and read the verdict,
// the control charts, the change band, pre/post pairs and validity; print the proof (click 2).
import { label } from "../enums.js";
import { api, el, initI18n, languageSwitch, nightSwitch, me, showError, signOut, t, withLogin } from "./common.js";
import { campaignsTable, expiryTable, nameOf, peCharts, pointingCharts, sessionsTable, verdictCard } from "./historyview.js";

const main = document.getElementById("main");
const FILTER_KEYS = ["from", "to", "instrument_id", "observer_id", "site_id", "grade"];

export function query(params) {
  const q = new URLSearchParams();
  for (const [k, v] of Object.entries(params)) if (v !== undefined && v !== null && v !== "") q.append(k, v);
  return q.toString();
}

function stateFromUrl() {
  const u = new URLSearchParams(location.search);
  const st = {};
  for (const k of FILTER_KEYS) if (u.get(k)) st[k] = u.get(k);
  return st;
}

function pushState(st) {
  history.replaceState(null, "", `${location.pathname}?${query(st)}`);
}

function select(id, label, options, value) {
  return el("label", {}, label, el("select", { id, name: id },
    el("option", { value: "" }, t("review.any")),
    options.map((o) => el("option", { value: String(o.id), selected: String(o.id) === String(value) }, o.name))));
}

function renderFilters(facets, st, onApply) {
  const form = el("form", { class: "filters", id: "filters" },
    el("label", {}, t("review.from"), el("input", { type: "date", id: "from", name: "from", value: st.from || "" })),
    el("label", {}, t("review.to"), el("input", { type: "date", id: "to", name: "to", value: st.to || "" })),
    select("site_id", t("review.site"), facets.sites, st.site_id),
    select("grade", t("review.grade_filter"), [{ id: 1, name: "1" }, { id: 2, name: "2" }], st.grade),
    el("button", { type: "submit", id: "apply" }, t("review.apply")));
  form.addEventListener("submit", (ev) => {
    ev.preventDefault();
    for (const k of ["from", "to", "site_id", "grade"]) st[k] = form.querySelector(`#${k}`).value || undefined;
    onApply();
  });
  return form;
}

function picker(facets, st, onPick) {
  const list = (kind, items, key) => el("ul", { id: `pick-${kind}` }, items.map((it) => el("li", {},
    el("button", { type: "button", "aria-pressed": String(String(st[key]) === String(it.id)),
      dataset: { kind, id: String(it.id) }, onclick: () => onPick(key, it.id) },
    el("span", {}, it.name), el("span", { class: "count" }, String(it.n_sessions))))));
  return el("nav", { class: "picker" },
    el("h2", {}, t("review.instruments")), list("instrument", facets.instruments, "instrument_id"),
    el("h2", {}, t("review.observers")), list("observer", facets.observers, "observer_id"));
}

async function renderView(view, st) {
  document.body.dataset.ready = "0";
  view.replaceChildren(el("p", {}, "…"));
  if (!st.instrument_id && !st.observer_id) {
    // before a choice: every calibration that has lapsed or lapses soon, across the fleet
    const exp = await api(`/api/v1/history/expiry?${query(st)}`);
    exp.items = exp.items.filter((i) => i.status !== "valid");
    view.replaceChildren(el("p", { id: "hint" }, t("review.select_hint")), expiryTable(exp));
    document.body.dataset.ready = "1";
    return;
  }
  const q = query(st);
  const [summary, pointing, pe, camp, exp] = await Promise.all([
    api(`/api/v1/history/summary?${q}`), api(`/api/v1/history/pointing?${q}`),
    api(`/api/v1/history/personal-equation?${q}`), api(`/api/v1/history/campaigns?${q}`),
    api(`/api/v1/history/expiry?${q}`)]);
  const title = st.instrument_id ? nameOf(summary.names, "instruments", st.instrument_id)
    : nameOf(summary.names, "observers", st.observer_id);
  const reportHref = `report.html?${q}`;
  view.replaceChildren(
    el("div", { class: "actions" }, el("h2", { id: "view-title" }, title),
      el("a", { href: reportHref, id: "print-link" }, el("button", { type: "button" }, t("review.print"))),
      el("a", { href: `/api/v1/exports/history.csv?${q}`, id: "export-csv" }, t("review.export_csv")),
      el("a", { href: `/api/v1/exports/history.json?${q}`, id: "export-json" }, t("review.export_json"))),
    verdictCard(summary, pe, st));
  await pointingCharts(view, pointing);
  await peCharts(view, pe);
  view.append(campaignsTable(camp), expiryTable(exp), sessionsTable(pointing, pe));
  document.body.dataset.ready = "1";
}

async function start() {
  await initI18n();
  document.title = `StarCal — ${t("review.title")}`;
  for (const n of /** @type {NodeListOf<HTMLElement>} */ (document.querySelectorAll("[data-i18n]"))) n.textContent = t(n.dataset.i18n);
  document.getElementById("lang").append(languageSwitch(), " ", nightSwitch());
  const st = stateFromUrl();
  try {
    const facets = await withLogin(main, () => api("/api/v1/history/facets"));
    const user = await me();
    if (user) {
      document.getElementById("who").append(`${user.username} (${label("role", user.role)}) `,
        el("button", { type: "button", class: "secondary", id: "sign-out", onclick: signOut }, t("review.logout")));
    }
    const view = el("section", { id: "view" });
    const apply = () => { pushState(st); renderView(view, st).catch((e) => showError(view, e)); };
    const pick = (key, id) => {
      delete st.instrument_id;
      delete st.observer_id;
      st[key] = String(id);
      for (const b of /** @type {NodeListOf<HTMLElement>} */ (main.querySelectorAll(".picker button"))) {
        b.setAttribute("aria-pressed", String(b.dataset.id === String(id)
          && key === (b.dataset.kind === "instrument" ? "instrument_id" : "observer_id")));
      }
      apply();
    };
    main.replaceChildren(renderFilters(facets, st, apply),
      el("div", { class: "layout" }, picker(facets, st, pick), view));
    apply();
  } catch (e) {
    showError(main, e);
  }
}

start();
