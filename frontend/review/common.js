// Shared helpers of the review pages: messages, API calls with the stored token, small DOM tools.
import { ApiError, forgetLogin, keepLogin, me, request, signIn, token } from "../js/api.js";
import { MESSAGES } from "./messages.js";

let i18n = null;
let lang = "en";

/** Register our keys with the app's single message table (frontend/i18n.js). */
export async function initI18n() {
  const asked = new URLSearchParams(location.search).get("lang");
  try {
    i18n = await import("../i18n.js");
    i18n.registerMessages(MESSAGES);
    lang = asked ? i18n.setLanguage(asked, { persist: false }) : i18n.getLanguage();
  } catch (_err) {
    i18n = null;
    const pick = asked || navigator.language || "en";
    lang = pick.toLowerCase().startsWith("zh") ? "zh-CN" : "en";
  }
  document.documentElement.lang = lang;
  return lang;
}

export function language() {
  return lang;
}

export function t(key, params = {}) {
  if (i18n) return i18n.t(key, params);
  const text = (MESSAGES[lang] || MESSAGES.en)[key] ?? MESSAGES.en[key] ?? key;
  return text.replace(/\{(\w+)\}/g, (m, name) => (params[name] !== undefined ? String(params[name]) : m));
}

/** A language switch that reloads the page in the chosen language. */
export function languageSwitch() {
  const sel = el("select", { id: "lang-select", "aria-label": t("review.language") },
    [["en", "English"], ["zh-CN", "简体中文"]].map(([v, label]) =>
      el("option", { value: v, selected: v === lang }, label)));
  sel.addEventListener("change", () => {
    if (i18n) i18n.setLanguage(sel.value);
    else localStorage.setItem("starcal.lang", sel.value);
    const u = new URL(location.href);
    u.searchParams.delete("lang");
    location.href = u.toString();
  });
  return sel;
}

const NIGHT_KEY = "starcal.night"; // the field app's key (frontend/night-mode.js reads it before the first paint)

/** The review pages' own night switch: the whole page through the red night filter, kept where
 *  the field app keeps its choice, so both apps stay dark (or light) together. */
export function nightSwitch() {
  const on = () => document.documentElement.classList.contains("night");
  const btn = el("button", { type: "button", id: "night-toggle", class: "secondary toggle no-print", "aria-pressed": String(on()) },
    t("review.night"));
  btn.addEventListener("click", () => {
    const next = !on();
    document.documentElement.classList.toggle("night", next);
    btn.setAttribute("aria-pressed", String(next));
    try { localStorage.setItem(NIGHT_KEY, next ? "1" : "0"); } catch (_e) { /* private mode: this page only */ }
  });
  return btn;
}

/** The kept bearer token (the one store of frontend/js/api.js: one sign-in serves both apps). */
export const getToken = token;

/** Keep the token where the field app keeps it, so one sign-in serves both.
 *  @param {string} accessToken @param {string} username */
export function setToken(accessToken, username) {
  keepLogin(accessToken, username);
}

export async function signOut() {
  await forgetLogin();
  location.reload();
}

export { ApiError, me, request as api, signIn as login };

export function el(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === undefined || v === null || v === false) continue;
    if (k === "class") node.className = v;
    else if (k.startsWith("on")) node.addEventListener(k.slice(2), v);
    else if (k === "dataset") Object.assign(node.dataset, v);
    else node.setAttribute(k, v === true ? "" : v);
  }
  for (const c of children.flat()) {
    if (c === null || c === undefined || c === false) continue;
    node.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
  return node;
}

export function fmt(x, digits = 2) {
  if (x === null || x === undefined || Number.isNaN(x)) return "—";
  return typeof x === "number" ? x.toFixed(digits) : String(x);
}

export function table2(headers, rows, attrs = {}) {
  return el("table", attrs,
    el("thead", {}, el("tr", {}, headers.map((h) => el("th", {}, h)))),
    el("tbody", {}, rows.map((r) => el("tr", r.attrs || {}, r.cells.map((c) => el("td", {}, c))))));
}

export function passFail(passed) {
  return el("span", { class: passed ? "pass" : "fail" }, passed ? t("review.passed") : t("review.failed"));
}

/** A login form shown when a request answers 401. Resolves once signed in. */
export function loginForm(container) {
  return new Promise((resolve) => {
    const user = el("input", { id: "login-user", name: "username", autocomplete: "username" });
    const pass = el("input", { id: "login-pass", name: "password", type: "password" });
    const msg = el("p", { class: "error", id: "login-error" });
    const form = el("form", { id: "login-form", class: "card" },
      el("h2", {}, t("review.login")),
      el("label", {}, t("review.username"), user),
      el("label", {}, t("review.password"), pass),
      el("button", { type: "submit", id: "login-submit" }, t("review.login")), msg);
    form.addEventListener("submit", async (ev) => {
      ev.preventDefault();
      try {
        await signIn(user.value, pass.value);
        form.remove();
        resolve();
      } catch (e) {
        msg.textContent = e.message;
      }
    });
    container.replaceChildren(form);
  });
}

/** Run ``fn``; on 401 ask for credentials and run it again. */
export async function withLogin(container, fn) {
  for (;;) {
    try {
      return await fn();
    } catch (e) {
      if (e instanceof ApiError && e.status === 401) {
        await loginForm(container);
        continue;
      }
      throw e;
    }
  }
}

/** An error at the end of `container`: the server's own words, or, when the server could not
 *  be reached (fetch's TypeError) and the service worker kept no copy, what to do about it. */
export function showError(container, e) {
  const unreachable = e instanceof TypeError;
  const text = unreachable ? t(navigator.onLine ? "review.unreachable" : "review.offline_not_kept")
    : `${t("review.error")}: ${e.message || e}`;
  for (const n of container.querySelectorAll(":scope > p.loading")) n.remove(); // the page's "…"
  container.append(el("p", { class: "error", role: "alert", "data-unreachable": unreachable ? "true" : "false" }, text));
}
