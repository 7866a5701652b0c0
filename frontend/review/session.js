// Session review page: the session's two verdicts, results and charts, rule checks, rejected
// readings, sightings with exclusions (supervisors exclude / restore with a reason), the
// supervisor's approve/return with a comment, the audit trail, exports and the report link.
import { api, el, initI18n, languageSwitch, nightSwitch, showError, signOut, t, table2, withLogin } from "./common.js";
import { headerFacts, provenanceBlock, renderPointingModel, renderResults, sightingsTable } from "./sessionview.js";
import { exclusionControls, sessionVerdicts } from "./sessionchecks.js";

const main = document.getElementById("main");
const id = Number(new URLSearchParams(location.search).get("id"));

function auditTable(entries) {
  const summary = (e) => {
    const after = e.after || {};
    if (e.action.startsWith("status:")) return `${after.status || ""} ${after.review_comment ? `— ${after.review_comment}` : ""}`;
    if (e.entity === "sightings" && e.action !== "create") return `${after.excluded ? t("review.excluded") : ""} ${after.reason || after.exclusion_reason || ""}`;
    if (e.entity === "reductions") return `v${after.version ?? ""}`;
    return "";
  };
  return table2([t("review.when"), t("review.who"), t("review.what"), "", ""],
    entries.map((e) => ({ cells: [e.at.replace("T", " ").slice(0, 19), e.username, e.action, `${e.entity} #${e.entity_id}`, summary(e)] })),
    { id: "audit-table" });
}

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
    box.append(el("p", {}, `${t("review.status")}: ${bundle.session.status}`));
  }
  const comment = el("textarea", { id: "comment", name: "comment", placeholder: t("review.comment") });
  const msg = el("p", { id: "decision-msg", role: "status" });
  const send = async (decision) => {
    if (!comment.value.trim()) { msg.textContent = t("review.comment_required"); msg.className = "error"; return; }
    try {
      await api(`/api/v1/review/sessions/${id}/decision`, { method: "POST", body: { decision, comment: comment.value } });
      msg.textContent = t("review.decision_done");
      msg.className = "pass";
      await reload();
    } catch (e) {
      msg.textContent = `${e.status}: ${e.message}`;
      msg.className = "error";
    }
  };
  // observers see the buttons disabled: the server refuses them too (403)
  const disabled = !bundle.can_review;
  box.append(el("label", { style: "display:flex" }, t("review.comment"), comment),
    el("div", { class: "actions" },
      el("button", { type: "button", id: "approve", disabled, onclick: () => send("approve") }, t("review.approve")),
      el("button", { type: "button", id: "return", class: "danger", disabled, onclick: () => send("return") }, t("review.return"))),
    msg);
  return box;
}

async function render() {
  const bundle = await withLogin(main, () => api(`/api/v1/review/sessions/${id}`));
  const who = document.getElementById("who");
  who.replaceChildren(`${bundle.viewer.username} (${bundle.viewer.role}) `,
    el("button", { type: "button", class: "secondary", id: "sign-out", onclick: signOut }, t("review.logout")));
  const results = el("section", { id: "results-section" });
  let verdicts;
  try {
    verdicts = sessionVerdicts(await api(`/api/v1/history/sessions/${id}`));
  } catch (e) {
    verdicts = el("p", { class: "error", id: "session-verdicts" }, `${e.status || ""}: ${e.message}`);
  }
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
