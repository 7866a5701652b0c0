// One session on the review page: its two verdicts (GET /api/v1/history/sessions/{id}), the
// readings its reduction rejected with the suggested identification (report.rejected), and the
// supervisor's exclude / restore of a sighting with a reason (a new reduction version).
import { label } from "../enums.js";
import { api, el, fmt, t, table2 } from "./common.js";
import { ruleSourceText, verdictBadge as badge } from "./historyview.js";

const QUANTITY = { arc_delta: "review.arc_delta", ta_daz_cos_el: "review.ta_daz_cos_el", ta_del: "review.ta_del" };

function failedText(codes) {
  return (codes || []).map((c) => {
    const key = `review.spec_failed.${c}`;
    const text = t(key);
    return text === key ? label("rule", c) : text;
  }).join(", ");
}

function controlText(row) {
  const l = row.control_limits || {};
  if (row.control === "not_enough_history") return t("review.control_too_few", { n: row.control_n, min: row.min_reference });
  return t("review.control_against", { n: row.control_n, median: fmt(l.median, row.digits), sigma: fmt(l.sigma, row.digits),
    z: fmt(row.control_z, 1) });
}

/** The session's verdicts: one row per quantity (pointing) or for the personal equation. */
export function sessionVerdicts(v) {
  const rows = v.pointing.map((p) => ({ ...p, label: t(QUANTITY[p.quantity]), value: `${fmt(p.value_arcsec, 2)}″`,
    limits: [p.spec_limits.pointing_error_max_arcsec != null ? `|Δ| ≤ ${p.spec_limits.pointing_error_max_arcsec}″` : null,
      p.spec_limits.sigma_max_arcsec != null ? `σ ≤ ${p.spec_limits.sigma_max_arcsec}″` : null,
      p.spec_limits.rms_max_arcsec != null ? `RMS ≤ ${p.spec_limits.rms_max_arcsec}″ (${fmt(p.rms_arcsec, 2)}″)` : null]
      .filter(Boolean).join(", "), digits: 2 }));
  const pe = v.personal_equation;
  if (pe) {
    rows.push({ ...pe, quantity: "personal_equation", label: t("review.personal_equation"), value: `${fmt(pe.personal_equation_s, 3)} s`,
      limits: ruleSourceText(pe.rules), digits: 3 });
  }
  const section = el("section", { id: "session-verdicts", class: "card" }, el("h2", {}, t("review.session_verdicts")));
  if (!rows.length) {
    section.append(el("p", { id: "verdicts-none" }, t("review.no_reduction")));
    return section;
  }
  section.append(table2([t("review.series"), t("review.value"), t("review.verdict_spec"), t("review.spec_limits"),
    t("review.verdict_control"), t("review.control_basis")],
  rows.map((r) => ({ attrs: { dataset: { quantity: r.quantity } }, cells: [r.label, r.value,
    el("span", {}, badge("spec", r.spec), r.spec_failed && r.spec_failed.length ? ` (${failedText(r.spec_failed)})` : ""),
    r.limits || t("review.spec_no_limits"), badge("control", r.control),
    el("small", { class: "muted" }, controlText({ ...r, min_reference: v.min_reference }))] })), { id: "verdicts-table" }),
  el("p", { class: "muted" }, t("review.control_note")));
  return section;
}

/** Readings the reduction rejected (report.rejected: index, target, residual, reason, identified_as). */
export function rejectionsTable(report, sightings = [], onExclude = null) {
  const rejected = Array.isArray(report.rejected) ? report.rejected : [];
  const section = el("section", { id: "rejections" }, el("h2", {}, t("review.rejections")));
  if (!rejected.length) {
    section.append(el("p", { id: "rejections-none" }, t("review.rejections_none")));
    return section;
  }
  const suggestion = (id) => (id ? `HIP ${id.hip}${id.name ? ` ${id.name}` : ""} (${fmt(id.residual_arcsec, 2)}″)` : "—");
  section.append(table2(["#", t("review.target"), t("review.residual"), t("review.reason"), t("review.identified_as"),
    onExclude ? "" : null].filter((h) => h !== null),
  rejected.map((r) => {
    const s = sightings[r.index];
    const cells = [String(r.index), r.target, fmt(r.residual_arcsec, 2), r.reason || "", suggestion(r.identified_as)];
    if (onExclude) {
      cells.push(s && !s.excluded ? el("button", { type: "button", class: "secondary exclude-rejected", dataset: { id: String(s.id) },
        onclick: () => onExclude(s, r.identified_as ? t("review.reason_identified", { reason: r.reason || "", star: suggestion(r.identified_as) })
          : r.reason || "") }, t("review.exclude")) : (s && s.excluded ? t("review.excluded") : ""));
    }
    return { attrs: { class: "rejected", dataset: { index: String(r.index) } }, cells };
  }), { id: "rejections-table" }));
  return section;
}

/** Exclude / restore buttons on the sightings table and the form that asks for the reason. */
export function exclusionControls(table, bundle, reload) {
  const form = el("div", { id: "exclusion-form", class: "card no-print", hidden: true });
  const title = el("h3", { id: "exclusion-title" });
  const reason = el("textarea", { id: "exclusion-reason", name: "exclusion-reason", maxlength: 500, rows: 2 });
  const msg = el("p", { id: "exclusion-msg", role: "status" });
  const confirm = el("button", { type: "button", id: "exclusion-confirm" });
  const cancel = el("button", { type: "button", class: "secondary", id: "exclusion-cancel", onclick: () => { form.hidden = true; } },
    t("review.cancel"));
  form.append(title, el("label", { class: "wide" }, t("review.reason_required"), reason), el("div", { class: "actions" }, confirm, cancel), msg);
  let current = null;
  const open = (s, prefill = "") => {
    current = s;
    const index = bundle.sightings.findIndex((x) => x.id === s.id);
    title.textContent = `${s.excluded ? t("review.restore") : t("review.exclude")}: #${index} ${s.target}`;
    confirm.textContent = s.excluded ? t("review.restore") : t("review.exclude");
    confirm.className = s.excluded ? "" : "danger";
    reason.value = prefill;
    msg.textContent = "";
    msg.className = "";
    form.hidden = false;
    reason.focus();
  };
  confirm.addEventListener("click", async () => {
    if (!current) return;
    if (!reason.value.trim()) { msg.textContent = t("review.reason_missing"); msg.className = "error"; return; }
    confirm.disabled = true;
    msg.textContent = "…";
    try {
      const out = await api(`/api/v1/review/sessions/${bundle.session.id}/sightings/${current.id}/exclusion`,
        { method: "POST", body: { excluded: !current.excluded, reason: reason.value.trim() } });
      msg.textContent = t("review.exclusion_done", { version: out.reduction.version });
      msg.className = "pass";
      await reload();
    } catch (e) {
      msg.textContent = `${e.status || ""}: ${e.message}`;
      msg.className = "error";
    } finally {
      confirm.disabled = false;
    }
  });
  const head = table.querySelector("thead tr");
  head.append(el("th", {}, ""));
  for (const tr of table.querySelectorAll("tbody tr")) {
    const s = bundle.sightings.find((x) => String(x.id) === tr.dataset.id);
    tr.append(el("td", {}, el("button", { type: "button", class: `secondary ${s.excluded ? "restore-btn" : "exclude-btn"}`,
      dataset: { id: String(s.id) }, onclick: () => open(s) }, s.excluded ? t("review.restore") : t("review.exclude"))));
  }
  return { form, open };
}
