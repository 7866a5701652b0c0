// One register (users, instruments, sites, base points, campaigns): its list, a "New" form, an
// "Edit" form per row (PATCH) and "Delete" (a second press confirms; a row still referred to is
// refused by the server, whose message is shown at the row). Which role may do what comes from
// the resource.
import { api, el, t } from "../review/common.js";
import { buildForm } from "./forms.js";
import { problems } from "./servererrors.js";
import { cell, put } from "./show.js";

/**
 * A "Delete" button: the first press arms it ("Delete now (cannot be undone)"), the second
 * sends DELETE ``url``; a refusal (409: still referred to) is shown after it, in the page's
 * language. ``done`` runs after the delete.
 * @param {string} url @param {string|number} id @param {() => Promise<void>} done
 */
export function deleteButton(url, id, done) {
  const b = el("button", { type: "button", class: "danger delete", dataset: { id: String(id) } }, t("admin.delete"));
  b.addEventListener("click", async () => {
    if (b.dataset.armed !== "1") {
      b.dataset.armed = "1";
      b.textContent = t("admin.confirm_delete");
      return;
    }
    b.disabled = true;
    for (const old of b.parentElement ? b.parentElement.querySelectorAll(".delete-refused") : []) old.remove();
    try {
      await api(url, { method: "DELETE" });
      await done();
    } catch (err) {
      b.disabled = false;
      b.dataset.armed = "0";
      b.textContent = t("admin.delete");
      b.after(el("span", { class: "error delete-refused", role: "alert", dataset: { id: String(id) } },
        problems(err).map((p) => p.text).join(" ")));
    }
  });
  return b;
}

/**
 * Open the form of a register's "New" (``record`` null: POST ``path``) or a row's "Edit"
 * (PATCH ``path``/id, only the changed fields) in ``slot``, its first field focused; the
 * server's refusals are shown at the fields they name. ``saved(row)`` runs after the server
 * took it (redraw the list, say what was done).
 * @param {HTMLElement} slot
 * @param {{prefix: string, path: string, specs: import("./forms.js").FieldSpec[], record?: object | null,
 *   validate?: (values: object, mode: string, record: object | null) => Array<{field: string, key: string, params?: object}>,
 *   saved: (row: object) => Promise<void>}} options
 */
export function openForm(slot, { prefix, path, specs, record = null, validate, saved }) {
  const mode = record ? "edit" : "create";
  const form = buildForm({
    prefix, specs, record, mode, validate,
    onCancel: () => slot.replaceChildren(),
    onSubmit: async (body) => {
      const row = record
        ? await api(`${path}/${record.id}`, { method: "PATCH", body })
        : await api(path, { method: "POST", body });
      await saved(row);
    },
  });
  if (record) form.prepend(el("h3", {}, `${t("admin.edit")} #${record.id}`));
  slot.replaceChildren(form);
  const first = /** @type {HTMLElement | null} */ (form.querySelector("input, select, textarea"));
  if (first) first.focus();
  return form;
}

/** The section's status line (``#status-<key>``, in the freshly drawn section): ``text``, and
 *  the id of the record it speaks of (``data-id``). */
export function announce(key, text, id) {
  const msg = /** @type {HTMLElement} */ (document.getElementById(`status-${key}`));
  msg.textContent = text;
  msg.dataset.id = String(id);
}

/** An "Edit" button of a row (class ``edit``, ``data-id``): ``onclick`` opens its form. */
export function editButton(id, onclick) {
  return el("button", { type: "button", class: "secondary edit", dataset: { id: String(id) }, onclick }, t("admin.edit"));
}

/**
 * res: {key, path, title, columns: [name | {name, render}], specs: (ctx) => [...],
 *       canCreate(role), canEdit(role), canDelete?(role), validate?, intro?}
 * ctx: {user, role, lists} (lists: the other registers, loaded once for the selects)
 */
export async function renderRegister(section, res, ctx) {
  const rows = await api(res.path);
  const status = el("p", { class: "status", id: `status-${res.key}`, role: "status" });
  const slot = el("div", { class: "form-slot", id: `slot-${res.key}` });
  const mayCreate = res.canCreate(ctx.role);
  const mayEdit = res.canEdit(ctx.role);
  const mayDelete = Boolean(res.canDelete && res.canDelete(ctx.role));

  const open = (record) => openForm(slot, {
    prefix: res.key, path: res.path, specs: res.specs(ctx, record ? "edit" : "create"), record,
    validate: res.validate,
    saved: async (saved) => {
      await renderRegister(section, res, ctx); // a fresh section: the form and old status go
      announce(res.key, record ? t("admin.saved") : t("admin.created", { id: saved.id }), saved.id);
      if (res.after) await res.after(saved, ctx);
    },
  });

  const columns = res.columns.map((c) => (typeof c === "string" ? { name: c } : c));
  const head = el("tr", {}, el("th", {}, t("admin.id")),
    columns.map((c) => el("th", {}, t(c.label || `admin.f.${c.name}`))),
    mayEdit || mayDelete ? el("th", {}, t("admin.actions")) : null);
  const body = rows.map((row) => el("tr", { dataset: { id: String(row.id) } },
    el("td", { class: "num" }, String(row.id)),
    columns.map((c) => el("td", { dataset: { field: c.name } }, c.render ? c.render(row, ctx) : cell(c.name, row[c.name], ctx))),
    mayEdit || mayDelete ? el("td", { class: "row-actions" },
      mayEdit ? editButton(row.id, () => open(row)) : null,
      mayDelete ? " " : null,
      mayDelete ? deleteButton(`${res.path}/${row.id}`, row.id, async () => {
        await renderRegister(section, res, ctx);
        announce(res.key, t("admin.deleted", { id: row.id }), row.id);
      }) : null) : null));
  put(section, 
    el("div", { class: "section-head" }, el("h2", {}, t(res.title)),
      mayCreate ? el("button", { type: "button", id: `new-${res.key}`, onclick: () => open(null) }, t("admin.new")) : null),
    res.intro ? el("p", { class: "muted" }, t(res.intro)) : null,
    !mayEdit && res.readOnlyNote ? el("p", { class: "muted", id: `readonly-${res.key}` }, t(res.readOnlyNote)) : null,
    status, slot,
    rows.length ? el("div", { class: "scroll" }, el("table", { id: `list-${res.key}` }, el("thead", {}, head), el("tbody", {}, body)))
      : el("p", { class: "muted", id: `list-${res.key}` }, t("admin.none")));
  if (ctx.lists) ctx.lists[res.key] = rows;
}
