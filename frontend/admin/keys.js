// Station keys: create (the secret is in the server's answer only: shown once here, with a copy
// button), list, revoke (a second press confirms). A supervisor makes keys for their own
// account and sees the keys they made; an admin may make a key for any account and sees all.
import { api, el, t } from "../review/common.js";
import { buildForm } from "./forms.js";
import { cell, enumText, put, utc } from "./show.js";

const SCOPES = ["ingest", "read", "account"];

function specs(ctx) {
  /** @type {import("./forms.js").FieldSpec[]} */
  const out = [
    { name: "name", type: "text", required: true, maxLength: 100 },
    { name: "scope", type: "select", required: true, default: "ingest", options: () => SCOPES.map((s) => [s, enumText("scope", s)]) },
  ];
  if (ctx.role === "admin") {
    out.push({ name: "user_id", type: "select", cast: "int", required: true, default: ctx.user.id,
      options: () => (ctx.lists.users || []).map((u) => [u.id, u.id === ctx.user.id ? t("admin.keys.me", { name: u.username })
        : `${u.username} · ${enumText("role", u.role)}`]) });
  }
  return out;
}

/** The one place the secret appears: a read-only field, Copy, and the warning. */
function onceBox(created, onDone) {
  const secret = el("input", { id: "key-secret", type: "text", readonly: true, value: created.key, "aria-label": t("admin.keys.once_title") });
  const note = el("span", { id: "key-copy-status", role: "status" });
  const copy = el("button", { type: "button", id: "key-copy" }, t("admin.keys.copy"));
  copy.addEventListener("click", async () => {
    secret.select();
    try {
      await navigator.clipboard.writeText(created.key);
      note.textContent = t("admin.keys.copied");
    } catch (_e) {
      note.textContent = t("admin.keys.copy_failed");
    }
  });
  const done = el("button", { type: "button", class: "secondary", id: "key-done", onclick: onDone }, t("admin.keys.done"));
  return el("div", { class: "card once", id: "key-once", role: "alert", dataset: { keyId: String(created.id) } },
    el("h3", {}, t("admin.keys.once_title"), ` — ${created.name}`),
    el("p", { class: "warn" }, t("admin.keys.once_warning")),
    el("div", { class: "secret-row" }, secret, copy, note), el("div", { class: "actions" }, done));
}

export async function renderKeys(section, ctx) {
  const rows = await api("/api/v1/api-keys");
  const slot = el("div", { class: "form-slot", id: "slot-keys" });
  const openForm = () => {
    slot.replaceChildren(buildForm({
      prefix: "keys", specs: specs(ctx), mode: "create",
      onCancel: () => slot.replaceChildren(),
      onSubmit: async (body) => {
        const created = await api("/api/v1/api-keys", { method: "POST", body });
        await renderKeys(section, ctx);
        // the secret lives in this box only; "done" (or leaving the page) drops it for good
        document.getElementById("slot-keys").replaceChildren(onceBox(created, () => renderKeys(section, ctx)));
        /** @type {HTMLInputElement} */ (document.getElementById("key-secret")).select();
      },
    }));
  };
  const revokeButton = (row) => {
    const b = el("button", { type: "button", class: "danger revoke", dataset: { id: String(row.id) } }, t("admin.keys.revoke"));
    b.addEventListener("click", async () => {
      if (b.dataset.armed !== "1") {
        b.dataset.armed = "1";
        b.textContent = t("admin.keys.confirm_revoke");
        return;
      }
      b.disabled = true;
      try {
        await api(`/api/v1/api-keys/${row.id}`, { method: "DELETE" });
        await renderKeys(section, ctx);
      } catch (err) {
        b.disabled = false;
        b.after(el("span", { class: "error", role: "alert" }, err.status === 403 ? t("admin.forbidden") : err.message));
      }
    });
    return b;
  };
  const head = el("tr", {}, ["admin.id", "admin.f.name", "admin.f.prefix", "admin.f.scope", "admin.f.user_id",
    "admin.created_at", "admin.f.last_used_at", "admin.f.revoked_at", "admin.actions"].map((k) => el("th", {}, t(k))));
  const body = rows.map((r) => el("tr", { dataset: { id: String(r.id) }, class: r.revoked_at ? "revoked" : "" },
    el("td", { class: "num" }, String(r.id)), el("td", { dataset: { field: "name" } }, r.name),
    el("td", { dataset: { field: "prefix" } }, el("code", {}, `sk_${r.prefix}_…`)),
    el("td", { dataset: { field: "scope" } }, enumText("scope", r.scope)),
    el("td", { dataset: { field: "user_id" } }, cell("user_id", r.user_id, ctx)),
    el("td", {}, utc(r.created_at)), el("td", {}, utc(r.last_used_at)),
    el("td", { dataset: { field: "revoked_at" } }, r.revoked_at ? t("admin.keys.revoked", { when: utc(r.revoked_at) }) : t("admin.keys.active")),
    el("td", {}, r.revoked_at ? null : revokeButton(r))));
  put(section, 
    el("div", { class: "section-head" }, el("h2", {}, t("admin.sec.keys")),
      el("button", { type: "button", id: "new-keys", onclick: openForm }, t("admin.new"))),
    el("p", { class: "muted" }, t("admin.keys.intro")),
    ctx.role === "admin" ? null : el("p", { class: "muted" }, t("admin.keys.own_only")),
    slot,
    rows.length ? el("div", { class: "scroll" }, el("table", { id: "list-keys" }, el("thead", {}, head), el("tbody", {}, body)))
      : el("p", { class: "muted", id: "list-keys" }, t("admin.none")));
}
