// Printable calibration report: one session (?session=ID) or the history of an instrument or
// an observer (?instrument_id=…, ?observer_id=…, with the dashboard's filters). Charts are
// drawn static so that print / page.pdf gives a clean PDF (review.css @media print).
import { label } from "../enums.js";
import { api, el, fmt, initI18n, languageSwitch, nightSwitch, showError, t, table2, withLogin } from "./common.js";
import { campaignsTable, expiryTable, nameOf, ruleSourceText, peCharts, peTables, pointingCharts, pointingTables, verdictCard } from "./historyview.js";
import { headerFacts, instrumentName, provenanceBlock, renderPointingModel, renderResults, sightingsTable } from "./sessionview.js";

const main = document.getElementById("main");
const params = new URLSearchParams(location.search);

function footer(extra) {
  return el("footer", { class: "report-footer" },
    `StarCal · ${t("review.generated")} ${new Date().toISOString().slice(0, 19).replace("T", " ")} UTC · ${extra}`);
}

async function sessionReport(id) {
  const bundle = await withLogin(main, () => api(`/api/v1/review/sessions/${id}`));
  const s = bundle.session;
  document.title = `StarCal — ${t("review.report_title")} #${id}`;
  const body = el("article", { id: "report" },
    el("h1", { id: "report-title" }, `${t("review.report_title")} — ${instrumentName(bundle.names)} — ${label("method", s.method)}`),
    headerFacts(bundle));
  main.replaceChildren(body);
  await renderResults(body, bundle, { staticPlot: true });
  await renderPointingModel(body, bundle, { staticPlot: true });
  body.append(provenanceBlock(bundle),
    el("h2", {}, t("review.audit")),
    table2([t("review.when"), t("review.who"), t("review.what")],
      bundle.audit.filter((e) => e.entity === "sessions").map((e) => ({ cells: [e.at.replace("T", " ").slice(0, 19), e.username,
        `${label("action", e.action)}${e.after && e.after.review_comment ? ` — ${e.after.review_comment}` : ""}`] })), { id: "report-audit" }),
    el("h2", {}, t("review.sightings")), sightingsTable(bundle.sightings),
    footer(`${t("review.session")} #${id} · ${t("review.software")} ${bundle.software_version}`));
}

async function historyReport() {
  const q = new URLSearchParams(params);
  q.delete("lang");
  const qs = q.toString();
  const [summary, pointing, pe, camp, exp] = await withLogin(main, () => Promise.all([
    api(`/api/v1/history/summary?${qs}`), api(`/api/v1/history/pointing?${qs}`),
    api(`/api/v1/history/personal-equation?${qs}`), api(`/api/v1/history/campaigns?${qs}`),
    api(`/api/v1/history/expiry?${qs}`)]));
  const st = Object.fromEntries(q.entries());
  const who = st.instrument_id ? nameOf(summary.names, "instruments", st.instrument_id)
    : nameOf(summary.names, "observers", st.observer_id);
  const kind = st.instrument_id ? t("review.instrument_report") : t("review.observer_report");
  document.title = `StarCal — ${kind} — ${who}`;
  const f = summary.filters;
  const body = el("article", { id: "report" },
    el("h1", { id: "report-title" }, `${kind} — ${who}`),
    el("dl", { class: "kv", id: "report-filters" },
      el("dt", {}, t("review.from")), el("dd", {}, f.date_from || "—"),
      el("dt", {}, t("review.to")), el("dd", {}, f.date_to || "—"),
      el("dt", {}, t("review.site")), el("dd", {}, (f.site_id || []).map((i) => nameOf(summary.names, "sites", i)).join(", ") || t("review.any")),
      el("dt", {}, t("review.grade")), el("dd", {}, f.grade ? String(f.grade) : t("review.any")),
      el("dt", {}, t("review.sessions")), el("dd", { id: "report-n" }, String(summary.n_sessions))),
    verdictCard(summary, pe, st));
  main.replaceChildren(body);
  await pointingCharts(body, pointing, { staticPlot: true });
  body.append(pointingTables(pointing));
  await peCharts(body, pe, { all: true, staticPlot: true });
  body.append(peTables(pe));
  const rules = pe.series.length ? ruleSourceText(pe.series[0].rules) : "";
  body.append(campaignsTable(camp), expiryTable(exp),
    el("section", { id: "provenance" }, el("h2", {}, t("review.provenance")),
      el("dl", { class: "kv" },
        el("dt", {}, t("review.rule_set")), el("dd", {}, rules || "—"),
        el("dt", {}, t("review.control_state")), el("dd", {}, t("review.control_note")),
        el("dt", {}, t("review.generated")), el("dd", {}, summary.now))),
    footer(`${kind} · ${who} · ${fmt(summary.n_sessions, 0)} ${t("review.sessions")}`));
}

async function start() {
  document.getElementById("print").addEventListener("click", () => window.print());
  await initI18n();
  for (const n of /** @type {NodeListOf<HTMLElement>} */ (document.querySelectorAll("[data-i18n]"))) n.textContent = t(n.dataset.i18n);
  document.getElementById("lang").append(languageSwitch(), " ", nightSwitch());
  try {
    if (params.get("session")) await sessionReport(Number(params.get("session")));
    else await historyReport();
    document.body.dataset.ready = "1";
  } catch (e) {
    showError(main, e);
  }
}

start();
