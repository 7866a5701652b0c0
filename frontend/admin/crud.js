// One register (users, instruments, sites, base points, campaigns): its list, a "New" form and
// an "Edit" form per row (PATCH). Which role may create and edit comes from the resource.
import { api, el, t } from "../review/common.js";
import { buildForm } from "./forms.js";
import { cell, put } from "./show.js";

/**
 * res: {key, path, title, columns: [name | {name, render}], specs: (ctx) => [...],
 *       canCreate(role), canEdit(role), validate?, intro?}
 * ctx: {user, role, lists} (lists: the other registers, loaded once for the selects)
 */
export async function renderRegister(section, res, ctx) {
  const rows = await api(res.path);
  const status = el("p", { class: "status", id: `status-${res.key}`, role: "status" });
  const slot = el("div", { class: "form-slot", id: `slot-${res.key}` });
  const mayCreate = res.canCreate(ctx.role);
  const mayEdit = res.canEdit(ctx.role);

  const open = (record) => {
    const mode = record ? "edit" : "create";
    const form = buildForm({
      prefix: res.key, specs: res.specs(ctx, mode), record, mode, validate: res.validate,
      onCancel: () => slot.replaceChildren(),
      onSubmit: async (body) => {
        const saved = record
          ? await api(`${res.path}/${record.id}`, { method: "PATCH", body })
          : await api(res.path, { method: "POST", body });
        await renderRegister(section, res, ctx); // a fresh section: the form and old status go
        const msg = document.getElementById(`status-${res.key}`);
        msg.textContent = record ? t("admin.saved") : t("admin.created", { id: saved.id });
        msg.dataset.id = String(saved.id);
        if (res.after) await res.after(saved, ctx);
      },
    });
    if (record) form.prepend(el("h3", {}, `${t("admin.edit")} #${record.id}`));
    slot.replaceChildren(form);
    const first = form.querySelector("input, select, textarea");
    if (first) first.focus();
  };

  const columns = res.columns.map((c) => (typeof c === "string" ? { name: c } : c));
  const head = el("tr", {}, el("th", {}, t("admin.id")),
    columns.map((c) => el("th", {}, t(c.label || `admin.f.${c.name}`))),
    mayEdit ? el("th", {}, t("admin.actions")) : null);
  const body = rows.map((row) => el("tr", { dataset: { id: String(row.id) } },
    el("td", { class: "num" }, String(row.id)),
    columns.map((c) => el("td", { dataset: { field: c.name } }, c.render ? c.render(row, ctx) : cell(c.name, row[c.name], ctx))),
    mayEdit ? el("td", {}, el("button", { type: "button", class: "secondary edit", dataset: { id: String(row.id) },
      onclick: () => open(row) }, t("admin.edit"))) : null));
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
