// Forms of the administration pages, built from field specs: check before sending, send only
// what was entered (create) or what changed (PATCH), and show the server's problems at the
// fields it names.
//
// A spec: {name, type: text|password|textarea|number|int|select|checkbox|date|file, required, min,
// max, gt, minLength, maxLength, pattern (RegExp), patternChars, options: () => [[value, label]],
// cast: "int" (select), nullable (empty sends null on PATCH), label: key | (mode) => key,
// only: "create" | "edit", hint: key, clears: group (a checkbox that, checked, sends the group
// as null on PATCH)}. Names with a dot ("camera.rotation_deg") form an object.
import { el, t } from "../review/common.js";
import { fieldLabel, problems } from "./servererrors.js";

/**
 * @typedef {{name: string, type: string, required?: boolean, min?: number, max?: number, gt?: number,
 *   minLength?: number, maxLength?: number, maxBytes?: number, pattern?: RegExp, patternChars?: string,
 *   options?: () => Array<[unknown, string]>, cast?: string, nullable?: boolean, accept?: string,
 *   label?: string | ((mode: string) => string), only?: string, hint?: string, wide?: boolean,
 *   default?: unknown, clears?: string}} FieldSpec
 */

const NUMBER = /^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/;
const INTEGER = /^[+-]?\d+$/;

export function inputId(prefix, name) {
  return `f-${prefix}-${name.replace(/\./g, "-")}`;
}

function labelKey(spec, mode) {
  if (typeof spec.label === "function") return spec.label(mode);
  return spec.label || `admin.f.${spec.name}`;
}

function getPath(obj, name) {
  return name.split(".").reduce((o, k) => (o === null || o === undefined ? undefined : o[k]), obj);
}

function shown(value) {
  return value === null || value === undefined ? "" : String(value);
}

function control(prefix, spec, value) {
  const id = inputId(prefix, spec.name);
  const common = { id, name: spec.name, "aria-describedby": `${id}-err` };
  if (spec.type === "checkbox") {
    return el("input", { ...common, type: "checkbox", checked: Boolean(value) });
  }
  if (spec.type === "select") {
    const opts = spec.options();
    return el("select", common,
      (!spec.required || spec.nullable) ? el("option", { value: "" }, t("admin.not_set")) : null,
      opts.map(([v, label]) => el("option", { value: String(v), selected: shown(value) === String(v) }, label)));
  }
  if (spec.type === "file") return el("input", { ...common, type: "file", accept: spec.accept || null });
  if (spec.type === "textarea") return el("textarea", { ...common, rows: 2 }, shown(value));
  /** @type {Record<string, string>} */
  const attrs = { ...common, value: shown(value), autocomplete: "off" };
  if (spec.type === "number") Object.assign(attrs, { type: "text", inputmode: "decimal" });
  else if (spec.type === "int") Object.assign(attrs, { type: "text", inputmode: "numeric" });
  else if (spec.type === "date") attrs.type = "date";
  else if (spec.type === "password") Object.assign(attrs, { type: "password", autocomplete: "new-password" });
  else attrs.type = "text";
  return el("input", attrs);
}

/**
 * A form for ``specs`` (mode "create" or "edit", ``record`` the stored row when editing).
 * @param {{prefix: string, specs: FieldSpec[], record?: object | null, mode?: string,
 *   onSubmit: (body: object, values: object) => Promise<void>, onCancel?: () => void,
 *   validate?: (values: object, mode: string, record: object | null) => Array<{field: string, key: string, params?: object}>}} options
 */
export function buildForm({ prefix, specs, record = null, mode = "create", onSubmit, onCancel, validate }) {
  const live = specs.filter((s) => !s.only || s.only === mode);
  const summary = el("div", { class: "form-errors", id: `err-${prefix}`, role: "alert" });
  const fields = live.map((spec) => {
    const input = control(prefix, spec, record ? getPath(record, spec.name) : spec.default);
    const label = t(labelKey(spec, mode)) + (spec.required && spec.type !== "checkbox" ? " *" : "");
    return el("label", { class: `field${spec.type === "checkbox" ? " check" : ""}${spec.wide ? " wide" : ""}`,
      dataset: { field: spec.name } },
      el("span", {}, label), input,
      spec.hint ? el("small", { class: "hint" }, t(spec.hint)) : null,
      el("small", { class: "field-error", id: `${inputId(prefix, spec.name)}-err` }));
  });
  const save = el("button", { type: "submit", id: `save-${prefix}` }, t(mode === "create" ? "admin.create" : "admin.save"));
  const cancel = el("button", { type: "button", class: "secondary", id: `cancel-${prefix}` }, t("admin.cancel"));
  const form = el("form", { id: `form-${prefix}`, class: "card admin-form", novalidate: true, dataset: { mode } },
    el("div", { class: "grid" }, fields), summary, el("div", { class: "actions" }, save, cancel));
  cancel.addEventListener("click", () => onCancel && onCancel());
  form.addEventListener("submit", async (ev) => {
    ev.preventDefault();
    clearErrors(form);
    const values = readValues(prefix, live);
    const found = check(live, values, mode).concat(validate ? validate(values, mode, record) : []);
    if (found.length) {
      showProblems(form, prefix, found.map((p) => ({ field: p.field, text: t(p.key, { field: fieldLabel(p.field), ...p.params }) })));
      summary.prepend(el("p", {}, t("admin.form_invalid")));
      form.dataset.state = "invalid";
      return;
    }
    const body = mode === "create" ? createBody(live, values) : patchBody(live, values, record);
    save.disabled = true;
    form.dataset.state = "sending";
    try {
      await onSubmit(body, values);
      form.dataset.state = "sent";
    } catch (err) {
      form.dataset.state = "refused";
      showServerError(form, prefix, err);
    } finally {
      save.disabled = false;
    }
  });
  return form;
}

/** The raw value of each field: text trimmed (strings), checkboxes as booleans. */
export function readValues(prefix, specs) {
  const out = {};
  for (const spec of specs) {
    const node = /** @type {HTMLInputElement | null} */ (document.getElementById(inputId(prefix, spec.name)));
    if (!node) continue;
    out[spec.name] = spec.type === "checkbox" ? node.checked
      : spec.type === "file" ? (node.files && node.files[0]) || ""
      : spec.type === "password" ? node.value : node.value.trim();
  }
  return out;
}

function typed(spec, raw) {
  if (spec.type === "checkbox") return raw;
  if (raw === "" || raw === undefined) return null;
  if (spec.type === "number") return Number(raw);
  if (spec.type === "int" || spec.cast === "int") return Number.parseInt(raw, 10);
  return raw;
}

/** The problems the browser can find: {field, key, params}. */
export function check(specs, values, mode) {
  const out = [];
  for (const spec of specs) {
    const raw = values[spec.name];
    if (spec.type === "checkbox") continue;
    const field = spec.name;
    const required = typeof spec.required === "function" ? spec.required(mode) : spec.required;
    if (raw === "" || raw === undefined) {
      if (required) out.push({ field, key: "admin.v.required" });
      continue;
    }
    if (spec.type === "file") {
      if (spec.maxBytes && raw.size > spec.maxBytes) {
        out.push({ field, key: "admin.v.file_too_big", params: { mb: (raw.size / 1048576).toFixed(1) } });
      }
      continue;
    }
    if (spec.type === "number" || spec.type === "int") {
      if (!(spec.type === "int" ? INTEGER : NUMBER).test(raw)) {
        out.push({ field, key: spec.type === "int" ? "admin.v.integer" : "admin.v.number" });
        continue;
      }
      const x = Number(raw);
      if (spec.gt !== undefined && !(x > spec.gt)) out.push({ field, key: "admin.v.gt", params: { min: spec.gt } });
      else if (spec.min !== undefined && x < spec.min) out.push({ field, key: "admin.v.min", params: { min: spec.min } });
      else if (spec.max !== undefined && x > spec.max) out.push({ field, key: "admin.v.max", params: { max: spec.max } });
      continue;
    }
    const n = [...raw].length;
    if (spec.minLength && n < spec.minLength) out.push({ field, key: "admin.v.minlen", params: { n: spec.minLength } });
    else if (spec.maxLength && n > spec.maxLength) out.push({ field, key: "admin.v.maxlen", params: { n: spec.maxLength } });
    else if (spec.pattern && !spec.pattern.test(raw)) out.push({ field, key: "admin.v.pattern", params: { chars: spec.patternChars || "" } });
  }
  return out;
}

function setPath(obj, name, value) {
  const parts = name.split(".");
  let o = obj;
  for (const p of parts.slice(0, -1)) o = (o[p] = o[p] || {});
  o[parts[parts.length - 1]] = value;
}

/** POST body: every field entered (empty optional fields left out: the server's defaults). */
export function createBody(specs, values) {
  const body = {};
  for (const spec of specs) {
    const v = typed(spec, values[spec.name]);
    if (v === null || spec.clears) continue;
    setPath(body, spec.name, v);
  }
  return body;
}

/** PATCH body: the fields that differ from ``record``; an emptied optional field sends null
 * (text fields send ""), a password only when one was typed. Dotted groups go whole; a group
 * emptied, or its ``clears`` box checked, sends null (the server clears it). */
export function patchBody(specs, values, record) {
  const body = {};
  const groups = new Set();
  const cleared = new Set();
  for (const spec of specs) {
    const raw = values[spec.name];
    if (spec.clears) {
      if (raw) cleared.add(spec.clears);
      continue;
    }
    if (spec.name.includes(".")) {
      groups.add(spec.name.split(".")[0]);
      continue;
    }
    if (spec.type === "password") {
      if (raw) body[spec.name] = raw;
      continue;
    }
    let v = typed(spec, raw);
    if (v === null && ["text", "textarea"].includes(spec.type || "text") && !spec.nullable) v = "";
    const before = record[spec.name] === undefined ? null : record[spec.name];
    if (v === before) continue;
    if (v === null && !spec.nullable) continue;
    body[spec.name] = v;
  }
  for (const group of groups) {
    const members = specs.filter((s) => s.name.startsWith(`${group}.`));
    const obj = {};
    for (const spec of members) {
      const v = typed(spec, values[spec.name]);
      if (v !== null) obj[spec.name.slice(group.length + 1)] = v;
    }
    const before = record[group] || null;
    const now = Object.keys(obj).length && !cleared.has(group) ? obj : null;
    if (now === null) {
      if (before !== null) body[group] = null;
    } else if (JSON.stringify(normal(now)) !== JSON.stringify(normal(before || {}))) body[group] = now;
  }
  for (const group of cleared) if (!groups.has(group) && record[group] != null) body[group] = null;
  return body;
}

function normal(obj) {
  return Object.fromEntries(Object.entries(obj).filter(([, v]) => v !== null && v !== undefined).sort());
}

export function clearErrors(form) {
  for (const n of form.querySelectorAll(".field-error")) n.textContent = "";
  for (const n of form.querySelectorAll("[aria-invalid]")) n.removeAttribute("aria-invalid");
  form.querySelector(".form-errors").replaceChildren();
}

/** Show [{field, text}] at their fields (and all of them in the form's summary). */
export function showProblems(form, prefix, list) {
  const summary = form.querySelector(".form-errors");
  const items = [];
  for (const p of list) {
    const name = p.field ? fieldOf(form, p.field) : null;
    if (name) {
      const input = document.getElementById(inputId(prefix, name));
      const slot = document.getElementById(`${inputId(prefix, name)}-err`);
      if (slot) slot.textContent = slot.textContent ? `${slot.textContent} ${p.text}` : p.text;
      if (input) input.setAttribute("aria-invalid", "true");
    }
    items.push(el("li", { dataset: { field: p.field || "" } }, p.text));
  }
  summary.append(el("ul", {}, items));
  const first = form.querySelector("[aria-invalid='true']");
  if (first) first.focus();
}

/** The form field a server field names (itself, or its first part: "content: row 3" → content). */
function fieldOf(form, field) {
  const names = [...form.querySelectorAll("label.field")].map((n) => n.dataset.field);
  if (names.includes(field)) return field;
  const head = field.split(/[:[ ]/)[0];
  return names.includes(head) ? head : null;
}

export function showServerError(form, prefix, err) {
  form.querySelector(".form-errors").append(el("p", {}, t("admin.server_refused")));
  showProblems(form, prefix, problems(err));
}
