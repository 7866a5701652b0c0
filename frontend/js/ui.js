// Small DOM helpers and the one place that puts server 4xx problems next to their fields.

import { t } from "../i18n.js";
import { parseAngle } from "./angles.js";

export const $ = (sel, root = document) => root.querySelector(sel);
export const $$ = (sel, root = document) => [...root.querySelectorAll(sel)];

export function h(tag, attrs = {}, ...children) {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === undefined || v === null || v === false) continue;
    if (k === "class") el.className = v;
    else if (k === "text") el.textContent = v;
    else if (k.startsWith("data-")) el.setAttribute(k, v);
    else el.setAttribute(k, v);
  }
  for (const c of children.flat()) {
    if (c === null || c === undefined) continue;
    el.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
  return el;
}

/** Fill a <table> with a header row and rows of cells (numbers right-aligned, null as "—").
 * @param {HTMLElement} el @param {any[]} headers @param {{cells: any[]}[]} rows
 * @param {(row: any, index: number) => string|null} [rowClass] */
export function table(el, headers, rows, rowClass = () => "") {
  el.replaceChildren(
    h("thead", {}, h("tr", {}, headers.map((x) => h("th", {}, x)))),
    h("tbody", {}, rows.map((r, i) => h("tr", { class: rowClass(r, i) || null },
      r.cells.map((c) => (c instanceof Node ? h("td", {}, c) : h("td", { class: typeof c === "number" ? "num" : null }, c == null ? "—" : c)))))),
  );
}

export function fmt(x, digits = 2) {
  return x === null || x === undefined || !Number.isFinite(Number(x)) ? "—" : Number(x).toFixed(digits);
}

/** Clear the error slots and invalid marks of a container. */
export function clearProblems(root) {
  for (const el of $$(".field-error", root)) el.textContent = "";
  for (const el of $$(".invalid", root)) el.classList.remove("invalid");
  for (const el of $$(".field-error.inline-problem", root)) el.remove();
}

/** The form label (i18n key) of each field the server or the tablet can name in a problem. */
const FIELD_KEYS = {
  username: "login.username", password: "login.password",
  method: "setup.method", "options.mode": "setup.arc_mode", instrument_id: "setup.instrument",
  title: "setup.instrument_text", instrument: "setup.instrument", observer_id: "setup.observer",
  site_id: "setup.site", site: "setup.site", "site.latitude_deg": "setup.latitude",
  "site.longitude_deg": "setup.longitude", "site.height_m": "setup.height", latitude_deg: "setup.latitude",
  longitude_deg: "setup.longitude", height_m: "setup.height", "site.approximate": "setup.approximate",
  temperature_c: "setup.temperature", pressure_hpa: "setup.pressure", relative_humidity: "setup.humidity",
  "meteo.temperature_c": "setup.temperature", "meteo.pressure_hpa": "setup.pressure",
  "meteo.relative_humidity": "setup.humidity",
  start_utc: "plan.start", window_s: "plan.window", n_stars: "plan.n_stars", max_mag: "plan.max_mag",
  min_elevation_deg: "plan.min_el", max_elevation_deg: "plan.max_el", altitude_deg: "plan.altitude",
  target: "observe.target", azimuth_deg: "observe.azimuth", elevation_deg: "observe.elevation",
  face: "observe.face", utc: "errors.utc", group: "errors.group",
};

function shortLabel(key) {
  return t(key).replace(/\s*[（(][^（()）]*[）)]\s*$/, "");
}

/**
 * A problem's field path in the user's words: "sightings[3].elevation_deg" → "sighting 4 ·
 * Elevation" ("第 4 条观测 · 高度角"), "site.latitude_deg" → "Latitude". A path it does not know
 * is shown as it came (so nothing is hidden).
 * @param {string | null | undefined} path
 * @returns {string}
 */
export function fieldLabel(path) {
  if (!path) return "";
  let rest = String(path).replace(/^body\./, "");
  const parts = [];
  const m = /^sightings\[(\d+)\]\.?(.*)$/.exec(rest);
  if (m) {
    parts.push(t("errors.sighting", { n: Number(m[1]) + 1 }));
    rest = m[2];
  }
  if (rest) {
    const key = FIELD_KEYS[rest] || FIELD_KEYS[rest.split(".").pop()];
    parts.push(key ? shortLabel(key) : rest);
  }
  return parts.join(" · ");
}

/** "Label: message" of one {field, message} problem (just the message without a field). */
export function problemText(p) {
  if (p.message === "network") return t("errors.network");
  return p.field ? t("errors.field", { field: fieldLabel(p.field), message: p.message }) : p.message;
}

function fieldMatches(inputField, problemField) {
  if (!problemField || !inputField) return false;
  const p = problemField.replace(/^sightings\[\d+\]\./, "").replace(/^body\./, "");
  return inputField === problemField || inputField === p || inputField.endsWith(`.${p}`) || p.endsWith(`.${inputField}`);
}

/** Show each {field, message} next to the input whose data-field names it; the rest in the
 *  container's general slot (.field-error[data-for]). */
export function showProblems(root, problems) {
  const general = $(".field-error[data-for]", root);
  const leftovers = [];
  for (const p of problems) {
    const input = $$("[data-field]", root).find((el) => fieldMatches(el.dataset.field, p.field));
    if (input) {
      input.classList.add("invalid");
      let slot = input.parentElement.querySelector(".field-error.inline-problem");
      if (!slot) {
        slot = h("span", { class: "field-error inline-problem", "data-problem-for": input.dataset.field });
        input.insertAdjacentElement("afterend", slot);
      }
      slot.textContent = p.message === "network" ? t("errors.network") : p.message;
    } else {
      leftovers.push(problemText(p));
    }
  }
  if (general) general.textContent = leftovers.join(" · ");
}

/** Read an input as an angle (DMS or decimal) or number within its data-angle/data-number range. */
export function readValue(input, problems) {
  const raw = input.value.trim();
  const field = input.dataset.field;
  if (!raw) {
    problems.push({ field, message: t("errors.required") });
    return null;
  }
  const spec = input.dataset.angle || input.dataset.number;
  const [min, max] = (spec || "-1e99,1e99").split(",").map(Number);
  const v = input.dataset.angle ? parseAngle(raw) : (/^[-+]?(\d+\.?\d*|\.\d+)(e[-+]?\d+)?$/i.test(raw.replace(",", ".")) ? Number(raw.replace(",", ".")) : null);
  if (v === null || !Number.isFinite(v)) {
    problems.push({ field, message: input.dataset.angle ? t("errors.angle") : t("errors.range", { min, max }) });
    return null;
  }
  if (v < min || v > max) {
    problems.push({ field, message: t("errors.range", { min, max }) });
    return null;
  }
  return v;
}

export function banner(text) {
  const el = $("#banner");
  el.textContent = text || "";
  el.hidden = !text;
}

/** The header's secondary controls (language, night mode, review, sign out): in the header row on a
 * tablet; on a phone folded behind #menu-toggle (css/field.css) so the header stays one row. The
 * menu closes on a second touch of the toggle, a touch elsewhere or Escape. */
export function initHeaderMenu() {
  const bar = $("#topbar");
  const toggle = $("#menu-toggle");
  const setOpen = (open) => {
    bar.classList.toggle("menu-open", open);
    toggle.setAttribute("aria-expanded", String(open));
  };
  toggle.addEventListener("click", () => setOpen(!bar.classList.contains("menu-open")));
  document.addEventListener("click", (e) => {
    if (!bar.contains(/** @type {Node} */ (e.target))) setOpen(false);
  });
  document.addEventListener("keydown", (e) => { if (e.key === "Escape") setOpen(false); });
}
