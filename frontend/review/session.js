// Session review page: the session's two verdicts, results and charts, rule checks, rejected
// readings, sightings with exclusions (supervisors exclude / restore with a reason), the
// supervisor's approve/return with a comment, the audit trail, exports and the report link.
import { label } from "../enums.js";
import { api, el, initI18n, languageSwitch, nightSwitch, showError, signOut, t, table2, withLogin } from "./common.js";
import { headerFacts, provenanceBlock, renderPointingModel, renderResults, sightingsTable } from "./sessionview.js";
import { exclusionControls, sessionVerdicts } from "./sessionchecks.js";

const main = document.getElementById("main");
const id = Number(new URLSearchParams(location.search).get("id"));

/** @typedef {import("../types/api").AuditEntry} AuditEntry
 *  @typedef {import("../types/api").ReviewBundle} ReviewBundle */

/** A batch of sightings stored by one request has one audit entry: after {session_id, count, ids}.
 *  @param {AuditEntry} e @returns {{count: number, first: number, last: number}|null} */
function batchOf(e) {
  const after = e.after || {};
  if (e.entity !== "sightings" || e.action !== "create" || !Number.isInteger(after.count)) return null;
  const ids = Array.isArray(after.ids) && after.ids.length ? after.ids : [e.entity_id];
  return { count: after.count, first: ids[0], last: ids[ids.length - 1] };
}

/** @param {AuditEntry[]} entries */
export function auditTable(entries) {
  const count = (n) => Number(n).toLocaleString("en-US");
  /** @param {AuditEntry} e */
  const summary = (e) => {
    const after = e.after || {};
    const batch = batchOf(e);
    if (batch) {
      return batch.count === 1 ? t("review.audit_batch_one", { first: batch.first })
        : t("review.audit_batch", { count: count(batch.count), first: batch.first, last: batch.last });
    }
    if (e.action.startsWith("status:")) {
      return `${label("status", after.status)} ${after.review_comment ? `— ${after.review_comment}` : ""}`.trim();
    }
    if (e.action === "four-eyes-override") return after.reason || "";
    if (e.entity === "sightings" && e.action !== "create") return `${after.excluded ? t("review.excluded") : ""} ${after.reason || after.exclusion_reason || ""}`;
    if (e.entity === "reductions") return `v${after.version ?? ""}`;
    return "";
  };
  /** @param {AuditEntry} e */
  const what = (e) => {
    const batch = batchOf(e);
    const ids = batch && batch.count > 1 ? `#${batch.first}–#${batch.last}` : `#${e.entity_id}`;
    return `${label("entity", e.entity)} ${ids}`;
  };
  return table2([t("review.when"), t("review.who"), t("review.what"), t("review.audit_object"), t("review.audit_detail")],
    entries.map((e) => ({ attrs: { dataset: { action: e.action, entity: e.entity } },
      cells: [e.at.replace("T", " ").slice(0, 19), e.username, label("action", e.action), what(e), summary(e)] })),
    { id: "audit-table" });
}

/** @param {ReviewBundle} bundle @param {() => Promise<void>} reload */
function decisionForm(bundle, reload) {
  const box = el("section", { id: "decision", class: "card no-print" }, el("h2", {}, `${t("review.approve")} / ${t("review.return")}`));
  if (bundle.immutable) {
    box.append(el("p", { id: "immutable" }, t("review.approved_immutable")));
    return box;
  }
  if (bundle.viewer.role === "observer") {
    box.append(el("p", { id: "supervisor-only" }, t("review.supervisor_only")));
  }
  if (!bundle.can_review && bundle.viewer.role !== "observer") {
    box.append(el("p", {}, `${t("review.status")}: ${label("status", bundle.session.status)}`));
  }
  const comment = el("textarea", { id: "comment", name: "comment", placeholder: t("review.comment") });
  const msg = el("p", { id: "decision-msg", role: "status" });
  // admins may override the four-eyes rule (approving a session they observed or reduced):
  // only with a written reason, which the server keeps in the audit trail
  const isAdmin = bundle.viewer.role === "admin";
  const override = el("input", { type: "checkbox", id: "override" });
  const reason = el("textarea", { id: "override-reason", name: "override_reason", maxlength: "2000",
    placeholder: t("review.override_reason"), disabled: true });
  override.addEventListener("change", () => {
    reason.disabled = !override.checked;
    if (override.checked) reason.focus();
  });
  const overrideBox = isAdmin ? el("fieldset", { id: "override-box" },
    el("legend", {}, t("review.override")),
    el("label", { class: "check" }, override, t("review.override_check")),
    el("label", { style: "display:flex" }, t("review.override_reason"), reason),
    el("p", { class: "muted" }, t("review.override_note"))) : null;
  /** @param {"approve"|"return"} decision */
  const send = async (decision) => {
    if (!comment.value.trim()) { msg.textContent = t("review.comment_required"); msg.className = "error"; return; }
    /** @type {import("../types/api").DecisionIn} */
    const body = { decision, comment: comment.value };
    if (decision === "approve" && isAdmin && override.checked) {
      if (reason.value.trim().length < 3) {
        msg.textContent = t("review.override_reason_required");
        msg.className = "error";
        reason.focus();
        return;
      }
      body.override_reason = reason.value.trim();
    }
    try {
      await api(`/api/v1/review/sessions/${id}/decision`, { method: "POST", body });
      msg.textContent = t("review.decision_done");
      msg.className = "pass";
      await reload();
    } catch (e) {
      msg.textContent = `${e.status}: ${e.message}`;
      msg.className = "error";
      if (isAdmin && e.status === 403 && /four eyes/i.test(e.message) && !override.checked) {
        msg.textContent += ` — ${t("review.override_hint")}`;
        override.focus();
      }
    }
  };
  // observers see the buttons disabled: the server refuses them too (403)
  const disabled = !bundle.can_review;
  box.append(el("label", { style: "display:flex" }, t("review.comment"), comment), overrideBox,
    el("div", { class: "actions" },
      el("button", { type: "button", id: "approve", disabled, onclick: () => send("approve") }, t("review.approve")),
      el("button", { type: "button", id: "return", class: "danger", disabled, onclick: () => send("return") }, t("review.return"))),
    msg);
  return box;
}

async function render() {
  // the verdicts are asked at once with the bundle (one round trip, not two, on a slow link)
  const historyUrl = `/api/v1/history/sessions/${id}`;
  /** @param {Promise<any>} p @returns {Promise<{v?: any, e?: any}>} */
  const settle = (p) => p.then((v) => ({ v }), (e) => ({ e }));
  const verdictsAnswer = settle(api(historyUrl));
  const bundle = await withLogin(main, () => api(`/api/v1/review/sessions/${id}`));
  const who = document.getElementById("who");
  who.replaceChildren(`${bundle.viewer.username} (${label("role", bundle.viewer.role)}) `,
    el("button", { type: "button", class: "secondary", id: "sign-out", onclick: signOut }, t("review.logout")));
  const results = el("section", { id: "results-section" });
  let answer = await verdictsAnswer;
  if (answer.e && answer.e.status === 401) answer = await settle(api(historyUrl)); // signed in since
  const verdicts = answer.e
    ? el("p", { class: "error", id: "session-verdicts" }, `${answer.e.status || ""}: ${answer.e.message}`)
    : sessionVerdicts(answer.v);
  const sightings = sightingsTable(bundle.sightings);
  // supervisors exclude / restore while the session is a draft or returned: a submitted one is
  // frozen (return it first), an approved one immutable
  const supervises = ["supervisor", "admin"].includes(bundle.viewer.role);
  const canExclude = supervises && ["draft", "returned"].includes(bundle.session.status);
  const exclusion = canExclude ? exclusionControls(sightings, bundle, render) : null;
  const frozenNote = supervises && bundle.session.status === "submitted"
    ? el("p", { id: "exclusion-frozen", class: "muted no-print" }, t("review.exclusion_frozen")) : null;
  main.replaceChildren(
    el("div", { class: "actions" },
      el("a", { href: `report.html?session=${id}`, id: "print-link" }, el("button", { type: "button" }, t("review.print"))),
      el("a", { href: `/api/v1/exports/sessions/${id}.json`, id: "export-json" }, t("review.export_json")),
      el("a", { href: `/api/v1/exports/sessions/${id}.csv?part=sightings`, id: "export-csv" }, `${t("review.export_csv")} (${t("review.sightings")})`),
      el("a", { href: `/api/v1/exports/sessions/${id}.csv?part=results`, id: "export-results-csv" }, `${t("review.export_csv")} (${t("review.results")})`)),
    headerFacts(bundle), verdicts, results);
  await renderResults(results, bundle, { onExclude: exclusion ? exclusion.open : null });
  await renderPointingModel(results, bundle, { store: true });
  main.append(decisionForm(bundle, render),
    el("h2", {}, t("review.sightings")), frozenNote, sightings, exclusion ? exclusion.form : null,
    provenanceBlock(bundle),
    el("h2", {}, t("review.audit")), auditTable(bundle.audit));
  document.body.dataset.ready = "1";
}

async function start() {
  await initI18n();
  for (const n of /** @type {NodeListOf<HTMLElement>} */ (document.querySelectorAll("[data-i18n]"))) n.textContent = t(n.dataset.i18n);
  document.getElementById("lang").append(languageSwitch(), " ", nightSwitch());
  try {
    await render();
  } catch (e) {
    showError(main, e);
  }
}

start();
