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
      leftovers.push(p.message === "network" ? t("errors.network")
        : p.field ? t("errors.field", { field: p.field, message: p.message }) : p.message);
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
