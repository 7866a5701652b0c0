// Star catalogs and IERS uploads: a file read in the browser and sent as text (the API takes
// JSON {content, ...}), and the lists the server keeps. Uploading, renaming or describing a
// catalog (Edit: PATCH name, description), making it the default (PATCH is_default) and
// deleting an unused one are a supervisor's; putting an earlier IERS
// upload back in use is an admin's (POST /api/v1/eop/{id}/activate).
import { api, el, t } from "../review/common.js";
import { announce, deleteButton, editButton, openForm } from "./crud.js";
import { buildForm } from "./forms.js";
import { problems } from "./servererrors.js";
import { enumText, mjdDate, put, utc } from "./show.js";

const MAX_BYTES = 5_000_000; // the server's body limit is 5 MiB, the JSON quoting included
const NAME = /^[A-Za-z0-9_.-]+$/;
const CATALOG_NAME = { name: "name", type: "text", required: true, maxLength: 100, pattern: NAME, patternChars: "_ . -" };
const CATALOG_DESCRIPTION = { name: "description", type: "textarea", maxLength: 2000, wide: true };

/** A name the API accepts made from a file's name ("os bsc (v2).utf8" → "os_bsc_v2"). */
export function plainName(fileName) {
  return fileName.replace(/\.[^.]*$/, "").replace(/[^A-Za-z0-9_.-]+/g, "_").replace(/^[_.]+|_+$/g, "").slice(0, 100) || "catalog";
}

function table(id, headers, rows) {
  if (!rows.length) return el("p", { class: "muted", id }, t("admin.none"));
  return el("div", { class: "scroll" }, el("table", { id }, el("thead", {}, el("tr", {}, headers.map((h) => el("th", {}, t(h))))),
    el("tbody", {}, rows)));
}

function head(titleKey, buttonId, onNew) {
  return el("div", { class: "section-head" }, el("h2", {}, t(titleKey)),
    onNew ? el("button", { type: "button", id: buttonId, onclick: onNew }, t("admin.new")) : null);
}

export async function renderCatalogs(section, ctx) {
  const rows = await api("/api/v1/catalogs");
  const slot = el("div", { class: "form-slot", id: "slot-catalogs" });
  const status = el("p", { class: "status", id: "status-catalogs", role: "status" });
  const open = () => {
    const form = buildForm({
      prefix: "catalogs", mode: "create",
      specs: [
        { name: "content", type: "file", required: true, maxBytes: MAX_BYTES, label: "admin.f.file", accept: ".csv,.utf8,.txt,.dat,text/*" },
        CATALOG_NAME,
        { name: "format", type: "select", required: true, default: "csv", options: () => ["csv", "os-bsc"].map((f) => [f, enumText("format", f)]) },
        CATALOG_DESCRIPTION,
      ],
      onCancel: () => slot.replaceChildren(),
      onSubmit: async (_body, values) => {
        const body = { name: values.name, format: values.format, content: await values.content.text() };
        if (values.description) body.description = values.description;
        const row = await api("/api/v1/catalogs", { method: "POST", body });
        await renderCatalogs(section, ctx);
        announce("catalogs", t("admin.catalogs.uploaded", { name: row.name, n: row.n_stars }), row.id);
      },
    });
    const file = form.querySelector("#f-catalogs-content");
    file.addEventListener("change", () => {
      const f = file.files[0];
      if (!f) return;
      const name = form.querySelector("#f-catalogs-name");
      if (!name.value) name.value = plainName(f.name);
      form.querySelector("#f-catalogs-format").value = /\.csv$/i.test(f.name) ? "csv" : "os-bsc";
    });
    slot.replaceChildren(form);
  };
  const may = ctx.role !== "observer";
  const done = async (key, r) => {
    await renderCatalogs(section, ctx);
    announce("catalogs", t(key, { name: r.name, id: r.id }), r.id);
  };
  // Edit: the name and description (PATCH sends only what changed; a taken name is refused at the field)
  const edit = (r) => editButton(r.id, () => openForm(slot, {
    prefix: "catalogs", path: "/api/v1/catalogs", specs: [CATALOG_NAME, CATALOG_DESCRIPTION], record: r,
    saved: (row) => done("admin.catalogs.saved", row),
  }));
  const makeDefault = (r) => {
    const b = el("button", { type: "button", class: "secondary make-default", dataset: { id: String(r.id) } },
      t("admin.catalogs.make_default"));
    b.addEventListener("click", async () => {
      b.disabled = true;
      try {
        await api(`/api/v1/catalogs/${r.id}`, { method: "PATCH", body: { is_default: true } });
        await done("admin.catalogs.made_default", r);
      } catch (err) {
        b.disabled = false;
        b.after(el("span", { class: "error", role: "alert" }, problems(err).map((p) => p.text).join(" ")));
      }
    });
    return b;
  };
  // the built-in Hipparcos-2 catalog and the default one are never deleted (the server says so too)
  const builtin = (r) => r.source_format === "hipparcos2";
  const body = rows.map((r) => el("tr", { dataset: { id: String(r.id) }, class: r.is_default ? "active" : "" },
    el("td", { class: "num" }, String(r.id)), el("td", { dataset: { field: "name" } }, r.name),
    el("td", { dataset: { field: "source_format" } }, enumText("format", r.source_format),
      builtin(r) ? el("small", { class: "muted" }, ` (${t("admin.catalogs.builtin")})`) : null),
    el("td", { class: "num", dataset: { field: "n_stars" } }, String(r.n_stars)),
    el("td", { dataset: { field: "is_default" } }, r.is_default ? el("span", { class: "status-badge approved" }, t("admin.yes")) : t("admin.no")),
    el("td", {}, r.description || t("admin.not_set")),
    el("td", {}, utc(r.created_at)),
    may ? el("td", { class: "row-actions" }, edit(r), " ", r.is_default ? null : makeDefault(r), " ",
      r.is_default || builtin(r) ? null : deleteButton(`/api/v1/catalogs/${r.id}`, r.id, () => done("admin.deleted", r))) : null));
  put(section, head("admin.sec.catalogs", "new-catalogs", may ? open : null),
    el("p", { class: "muted" }, t("admin.catalogs.intro")), status, slot,
    table("list-catalogs", ["admin.id", "admin.f.name", "admin.f.format", "admin.f.n_stars", "admin.f.is_default",
      "admin.f.description", "admin.created_at", ...(may ? ["admin.actions"] : [])], body));
}

function rowsOf(description) {
  const m = /(\d+) rows/.exec(description || "");
  return m ? t("admin.eop.rows", { n: m[1] }) : "";
}

export async function renderEop(section, ctx) {
  const rows = await api("/api/v1/eop");
  const slot = el("div", { class: "form-slot", id: "slot-eop" });
  const status = el("p", { class: "status", id: "status-eop", role: "status" });
  const open = () => {
    const form = buildForm({
      prefix: "eop", mode: "create",
      specs: [
        { name: "content", type: "file", required: true, maxBytes: MAX_BYTES, label: "admin.f.file", accept: ".data,.all,.daily,.txt,text/*" },
        { name: "filename", type: "text", maxLength: 200, pattern: /^[A-Za-z0-9_][A-Za-z0-9_.-]*$/, patternChars: "_ . -" },
      ],
      onCancel: () => slot.replaceChildren(),
      onSubmit: async (_body, values) => {
        const body = { filename: values.filename || "finals2000A.data", content: await values.content.text() };
        const row = await api("/api/v1/eop", { method: "POST", body });
        await renderEop(section, ctx);
        announce("eop", t("admin.eop.uploaded", { id: row.id }), row.id);
      },
    });
    const file = form.querySelector("#f-eop-content");
    file.addEventListener("change", () => {
      const f = file.files[0];
      const name = form.querySelector("#f-eop-filename");
      if (f && !name.value) name.value = f.name.replace(/[^A-Za-z0-9_.-]+/g, "_").replace(/^[.-]+/, "");
    });
    slot.replaceChildren(form);
  };
  const activate = (row) => {
    const b = el("button", { type: "button", class: "secondary activate", dataset: { id: String(row.id) } }, t("admin.eop.activate"));
    b.addEventListener("click", async () => {
      b.disabled = true;
      try {
        await api(`/api/v1/eop/${row.id}/activate`, { method: "POST" });
        await renderEop(section, ctx);
        announce("eop", t("admin.eop.activated", { id: row.id }), row.id);
      } catch (err) {
        b.disabled = false;
        b.after(el("span", { class: "error", role: "alert" }, err.status === 403 ? t("admin.forbidden") : err.message));
      }
    });
    return b;
  };
  const body = rows.map((r) => el("tr", { dataset: { id: String(r.id) }, class: r.active ? "active" : "" },
    el("td", { class: "num" }, String(r.id)), el("td", { dataset: { field: "filename" } }, r.filename),
    el("td", { dataset: { field: "coverage" } }, t("admin.eop.range", { from: mjdDate(r.mjd_first), to: mjdDate(r.mjd_last) }), " ", el("small", { class: "muted" }, rowsOf(r.description))),
    el("td", { dataset: { field: "measured_until" } }, mjdDate(r.measured_until_mjd)),
    el("td", { dataset: { field: "predicted_from" } }, mjdDate(r.predicted_from_mjd)),
    el("td", {}, utc(r.created_at)), el("td", {}, utc(r.activated_at)),
    el("td", { dataset: { field: "active" } }, r.active ? el("span", { class: "status-badge approved" }, t("admin.eop.in_use")) : ""),
    el("td", { class: "sha" }, el("code", { title: r.sha256 }, r.sha256.slice(0, 12))),
    el("td", {}, !r.active && ctx.role === "admin" ? activate(r) : null)));
  put(section, head("admin.sec.eop", "new-eop", ctx.role !== "observer" ? open : null),
    el("p", { class: "muted" }, t("admin.eop.intro")),
    rows.some((r) => r.active) ? null : el("p", { class: "muted", id: "eop-none-active" }, t("admin.eop.none_active")),
    ctx.role === "admin" ? null : el("p", { class: "muted", id: "eop-admin-activates" }, t("admin.eop.admin_activates")),
    status, slot,
    table("list-eop", ["admin.id", "admin.f.filename", "admin.f.coverage", "admin.f.measured", "admin.f.predicted_from", "admin.created_at",
      "admin.f.activated_at", "admin.f.active_eop", "admin.f.sha256", "admin.actions"], body));
}
