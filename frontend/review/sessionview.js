// What the session page and the printable report share: summary numbers, charts per method,
// rule checks, sightings with exclusions, rejected points and provenance.
import { label } from "../enums.js";
import { api, el, fmt, passFail, t, table2 } from "./common.js";
import { arcLengthFigures, draw, equalAltitudeFigures, groupDeviations, pairFlag, pointingModelFigures,
  timeAngleFigures, timeAngleRows } from "./charts.js";
import { rejectionsTable } from "./sessionchecks.js";

export function instrumentName(names) {
  const i = names.instrument;
  return i ? `${i.model || i.kind} ${i.serial}`.trim() : "—";
}

export function headerFacts(bundle) {
  const s = bundle.session;
  const n = bundle.names;
  const site = n.site ? `${n.site.name} (${fmt(n.site.latitude_deg, 4)}°, ${fmt(n.site.longitude_deg, 4)}°)` : "—";
  return el("dl", { class: "kv", id: "facts" },
    el("dt", {}, t("review.session")), el("dd", {}, `#${s.id} ${s.title || ""}`),
    el("dt", {}, t("review.method")), el("dd", { id: "fact-method", dataset: { value: s.method } }, label("method", s.method)),
    el("dt", {}, t("review.instrument")), el("dd", { id: "fact-instrument" }, instrumentName(n)),
    el("dt", {}, t("review.observer")), el("dd", { id: "fact-observer" }, n.observer || s.observer),
    el("dt", {}, t("review.site")), el("dd", { id: "fact-site" }, site),
    el("dt", {}, t("review.date")), el("dd", {}, (s.started_at || s.created_at || "").replace("T", " ").slice(0, 19)),
    el("dt", {}, t("review.status")), el("dd", {}, el("span", { class: `status-badge ${s.status}`, id: "status", dataset: { value: s.status } }, label("status", s.status))),
    s.reviewed_at ? [el("dt", {}, t("review.approved_by")),
      el("dd", { id: "reviewed" }, `${n.reviewer || ""} ${s.reviewed_at.slice(0, 16).replace("T", " ")} — ${s.review_comment || ""}`)] : null,
    approvedFacts(bundle),
    s.register_changed ? [el("dt", {}, t("review.register")),
      el("dd", { id: "register-changed", class: "status-expiring" }, t("review.register_changed"))] : null,
    n.campaign ? [el("dt", {}, t("review.campaign")), el("dd", {}, `${n.campaign.name} (${label("phase", n.campaign.phase)})`)] : null);
}

/** The reduction version and report SHA-256 an approval pinned (none before approval). */
function approvedFacts(bundle) {
  const a = bundle.approved;
  if (!a) return null;
  return [el("dt", {}, t("review.approved_record")),
    el("dd", { id: "approved-record" }, `v${a.version} · SHA-256 `, el("code", { id: "approved-sha256" }, a.report_sha256),
      a.verified ? "" : ` (${t("review.digest_mismatch")})`)];
}

function resultFacts(report) {
  const rows = [];
  const add = (label, value, id) => rows.push(el("dt", {}, label), el("dd", { id }, value));
  if (report.method === "arc_length") {
    add(t("review.pointing_error"), `${fmt(report.pointing_error_arcsec, 2)}″`, "res-delta");
    add("σ", `${fmt(report.sigma_arcsec, 2)}″`, "res-sigma");
    add(t("review.n_pairs"), String(report.n_pairs), "res-n");
    add(t("review.mode"), label("mode", report.mode), "res-mode");
  } else if (report.method === "time_angle") {
    add("ΔA·cosE", `${fmt(report.mean_daz_cos_el_arcsec, 2)}″ ± ${fmt(report.sigma_daz_cos_el_arcsec, 2)}″`, "res-daz");
    add("ΔE", `${fmt(report.mean_del_arcsec, 2)}″ ± ${fmt(report.sigma_del_arcsec, 2)}″`, "res-del");
    add("n", String(report.n), "res-n");
  } else if (report.method === "equal_altitude") {
    add(t("review.latitude"), `${fmt(report.latitude_deg, 7)}° ± ${fmt(report.sigma_latitude_arcsec, 3)}″`, "res-lat");
    add(t("review.longitude"), `${fmt(report.longitude_deg, 7)}° ± ${fmt(report.sigma_longitude_s, 4)} s`, "res-lon");
    add(t("review.m0"), `${fmt(report.unit_weight_rms_arcsec, 2)}″`, "res-m0");
    if (report.personal_equation_s !== undefined) {
      add(t("review.personal_equation"), `${fmt(report.personal_equation_s, 3)} s ± ${fmt(report.sigma_personal_equation_s, 3)} s`, "res-pe");
    }
    add(t("review.group"), String(report.n_groups), "res-groups");
    if (report.rule_set) add(t("review.rule_set"), `${report.rule_set.name}, ${t("review.grade")} ${report.rule_set.grade}`, "res-ruleset");
  }
  return el("dl", { class: "kv", id: "results" }, rows);
}

export function checksTable(report) {
  const checks = report.checks || [];
  if (!checks.length) return el("p", { id: "checks-none" }, `${t("review.checks")}: ${t("review.none")}`);
  const lim = (c) => (typeof c.limit === "number" ? `${c.op || ""} ${c.limit}` : JSON.stringify(c.limit));
  return table2([t("review.rule"), t("review.group"), t("review.value"), t("review.limit"), "", t("review.result")],
    checks.map((c) => ({ attrs: { class: c.passed ? "" : "rejected", dataset: { rule: c.rule } },
      cells: [el("span", { title: c.text || "" }, label("rule", c.rule)), c.group ?? "", typeof c.value === "number" ? fmt(c.value, 3) : String(c.value),
        lim(c), label("unit", c.unit), passFail(c.passed)] })), { id: "checks-table" });
}

function flaggedList(report) {
  const items = [];
  if (report.method === "arc_length") {
    (report.pairs || []).forEach((p, i) => {
      const why = pairFlag(p);
      if (why) items.push([`pair ${i + 1}`, p.target, fmt(p.residual_arcsec, 2), why]);
    });
  }
  if (report.method === "time_angle") {
    timeAngleRows(report).forEach((r, i) => { if (r.rejected || r.excluded) items.push([`#${i + 1}`, r.target, "", r.reason || ""]); });
  }
  for (const g of report.groups || []) {
    for (const r of g.rejected || []) items.push([`${t("review.group")} ${g.group}`, r.target, fmt(r.residual_arcsec, 2), r.reason]);
    if (g.rejected_group) items.push([`${t("review.group")} ${g.group}`, "", "", (g.failed_rules || []).map((r) => label("rule", r)).join(", ")]);
  }
  for (const s of report.skipped || []) items.push([`#${s.index}`, s.target || "", "", s.reason]);
  return table2(["", t("review.target"), t("review.residual"), t("review.reason")],
    items.map((c) => ({ attrs: { class: "rejected" }, cells: c })), { id: "rejected-table" });
}

export function sightingsTable(sightings) {
  return table2(["#", t("review.target"), t("review.utc"), t("review.azimuth"), t("review.elevation"), "face",
    t("review.group"), t("review.excluded"), t("review.reason")],
  sightings.map((s, i) => ({ attrs: { class: s.excluded ? "excluded" : "", dataset: { id: String(s.id) } },
    cells: [String(i), s.target, (s.utc || "").replace("T", " ").slice(0, 23), fmt(s.azimuth_deg, 5),
      fmt(s.elevation_deg, 5), s.face || "", s.group || "", s.excluded ? t("review.excluded") : "",
      s.exclusion_reason || ""] })), { id: "sightings-table" });
}

/** "key: value; …" of an object's scalar and short-list fields (min/max ranges as a–b). */
export function describe(value) {
  if (value === null || value === undefined || value === "") return "—";
  if (typeof value !== "object") return String(value);
  if (Array.isArray(value)) return value.map(describe).join(", ");
  const parts = [];
  for (const [k, v] of Object.entries(value)) {
    if (v === null || v === undefined || (Array.isArray(v) && !v.length)) continue;
    if (typeof v === "object" && !Array.isArray(v) && "min" in v && "max" in v) {
      parts.push(`${k}: ${v.min === v.max ? v.min : `${v.min} … ${v.max}`}`);
    } else if (typeof v !== "object" || Array.isArray(v)) {
      parts.push(`${k}: ${Array.isArray(v) ? v.map(describe).join(", ") : v}`);
    }
  }
  return parts.join("; ");
}

export function provenanceBlock(bundle) {
  const red = bundle.reduction;
  const prov = (red && (red.report.provenance || red.provenance)) || {};
  const eop = prov.eop || prov.earth_orientation || {};
  const rows = [
    [t("review.catalog"), describe(prov.catalog)],
    [t("review.eop"), describe(eop)],
    [t("review.refraction"), describe(prov.refraction || prov.refraction_model)],
    [t("review.software"), prov.software_version || prov.starcal_version || bundle.software_version],
    [t("review.reduction_version"), red ? `v${red.version} (${red.created_at.slice(0, 19).replace("T", " ")})` : "—"],
  ];
  return el("section", { id: "provenance" }, el("h2", {}, t("review.provenance")),
    el("dl", { class: "kv" }, rows.flatMap(([k, v]) => [el("dt", {}, k), el("dd", {}, String(v))])),
    el("details", { class: "no-print" }, el("summary", {}, "provenance JSON"), el("pre", { class: "json" }, JSON.stringify(prov, null, 1))));
}

function chartDiv(id) {
  return el("div", { class: "chart", id });
}

/** Render the method's charts into ``container``; returns the chart divs by id. */
export async function renderCharts(container, bundle, { staticPlot = false } = {}) {
  const report = bundle.reduction.report;
  const grid = el("div", { class: "charts", id: "charts" });
  container.append(grid);
  const figs = {};
  if (report.method === "arc_length") {
    const f = arcLengthFigures(report, bundle.sightings);
    figs["chart-arc-az"] = f.az; figs["chart-arc-el"] = f.el; figs["chart-arc-time"] = f.time;
  } else if (report.method === "time_angle") {
    const f = timeAngleFigures(report);
    figs["chart-ta-az"] = f.az; figs["chart-ta-el"] = f.el; figs["chart-ta-compass"] = f.compass;
  } else if (report.method === "equal_altitude") {
    const f = equalAltitudeFigures(report);
    figs["chart-ea-stars"] = f.perStar; figs["chart-ea-quadrants"] = f.quads; figs["chart-ea-groups"] = f.groupDev;
  }
  // lay every div out first, so each chart is drawn at its final width
  const divs = Object.keys(figs).map((id) => chartDiv(id));
  grid.append(...divs);
  for (const div of divs) await draw(div, figs[div.id], { staticPlot });
  return figs;
}

function groupTable(report) {
  const dev = groupDeviations(report);
  const lim = (report.point && report.point.difference_limits) || {};
  return el("section", { id: "group-table" },
    el("h3", {}, `${t("review.group_dev")} — ${t("review.limits_k")}: ±${fmt(lim.k2 && lim.k2.longitude_s, 3)} s / ±${fmt(lim.k3 && lim.k3.longitude_s, 3)} s`),
    table2([t("review.group"), "v λ (s)", "v φ (″)", "k = 2", "k = 3"],
      dev.map((d) => ({ cells: [d.group, fmt(d.dlon_s, 3), fmt(d.dlat_arcsec, 2),
        d.within_k2 === undefined ? "" : passFail(d.within_k2), d.within_k3 === undefined ? "" : passFail(d.within_k3)] }))));
}

/** The results section: numbers, charts, checks, rejected points (``opts.onExclude(sighting,
 * reason)``: an exclude button on each rejected reading). */
export async function renderResults(container, bundle, opts = {}) {
  const red = bundle.reduction;
  if (!red) {
    container.append(el("p", { id: "no-reduction" }, t("review.no_reduction")));
    return;
  }
  const report = red.report;
  container.append(el("h2", {}, `${t("review.results")} (${t("review.version")} ${red.version})`), resultFacts(report));
  await renderCharts(container, bundle, opts);
  if (report.method === "equal_altitude") container.append(groupTable(report));
  container.append(el("h2", {}, t("review.checks")), checksTable(report),
    el("h2", {}, `${t("review.rejected")} / ${t("review.excluded")}`), flaggedList(report),
    rejectionsTable(report, bundle.sightings, opts.onExclude));
  if ((report.warnings || []).length) {
    container.append(el("h3", {}, t("review.warnings")), el("ul", { id: "report-warnings" }, report.warnings.map((w) => el("li", {}, w))));
  }
  if (report.method === "arc_length") {
    const used = modelUsedSection(report);
    const fit = arcPointingSection(report);
    if (used) container.append(used);
    if (fit) container.append(fit);
  }
}

const signed = (x, digits) => (typeof x === "number" && Number.isFinite(x) && x > 0 ? `+${fmt(x, digits)}` : fmt(x, digits));

/** "IE +20.01 ± 0.11″; CA …" of a model's terms and errors. */
export function termsText(terms, errors, digits = 2) {
  return Object.entries(terms || {}).map(([k, v]) => {
    const e = (errors || {})[k];
    return `${k} ${signed(v, digits)}″${typeof e === "number" ? ` ± ${fmt(e, digits)}″` : ""}`;
  }).join("; ");
}

/** Arc-length reports made from readings corrected by a pointing model (options.pointing_model,
 * or a stored model by id: pointing_model.stored_model): which model, and Δ before / after. */
export function modelUsedSection(report) {
  const pmod = report.pointing_model;
  if (!pmod || typeof pmod !== "object") return null;
  const stored = pmod.stored_model;
  const key = "pointing_error_arcsec";
  const before = (pmod.before || {})[key], after = (pmod.after || {})[key];
  const explained = (pmod.explained_arcsec || {})[key];
  const rows = [
    [t("review.pmu_model"), stored ? `${stored.name} (#${stored.id})` : t("review.pmu_inline"), "pmu-model"],
    stored ? [t("review.pmu_source"), `${stored.source || "—"} · ${(stored.created_at || "").slice(0, 10)}`, "pmu-source"] : null,
    [t("review.pm_terms"), termsText(pmod.terms, null, 2), "pmu-terms"],
    [t("review.pmu_before"), `${fmt(before, 2)}″`, "pmu-before"],
    [t("review.pmu_after"), `${fmt(after, 2)}″`, "pmu-after"],
    [t("review.pmu_explained"), `${fmt(explained, 2)}″`, "pmu-explained"],
  ].filter(Boolean);
  return el("section", { id: "pointing-model-used", dataset: stored ? { modelId: String(stored.id) } : {} },
    el("h2", {}, t("review.pmu_title")),
    el("dl", { class: "kv" }, rows.flatMap(([k, v, id]) => [el("dt", {}, k), el("dd", { id }, v)])),
    el("p", { class: "muted" }, t("review.pmu_note")));
}

const ROTATION_TERMS = ["IA", "AN", "AW"];

/** Research mode (options.fit_pointing_terms): TPOINT terms fitted to the arc residuals d − K,
 * the terms the arcs cannot see with their reasons, rms before / after, and the warnings. */
export function arcPointingSection(report) {
  const pf = report.pointing_fit;
  if (!pf || typeof pf !== "object") return null;
  const lev = pf.leverage || {};
  const fitted = Object.keys(pf.terms || {});
  const unobs = pf.unobservable || [];
  const reasons = pf.unobservable_reasons || {};
  const fittedRows = fitted.map((k) => ({ attrs: { class: "fitted", dataset: { term: k } },
    cells: [k, el("span", { class: "num", dataset: { value: String(pf.terms[k]) } }, fmt(pf.terms[k], 3)),
      fmt((pf.errors || {})[k], 3), fmt(lev[k], 3), el("span", { class: "pass" }, t("review.af_fitted"))] }));
  const unobsRows = unobs.map((k) => ({ attrs: { class: "unobservable", dataset: { term: k } },
    cells: [k, "—", "—", typeof lev[k] === "number" ? lev[k].toExponential(1) : "—",
      el("span", {}, el("strong", {}, t("review.af_unobservable")), ": ",
        ROTATION_TERMS.includes(k) ? t(`review.af_why_${k}`) : "",
        el("br", {}), el("small", { class: "muted reason" }, reasons[k] || ""))] }));
  const facts = [
    [t("review.af_rms_before"), `${fmt(pf.rms_before_arcsec, 2)}″`, "af-rms-before"],
    [t("review.af_rms_after"), `${fmt(pf.rms_after_arcsec, 2)}″`, "af-rms-after"],
    [t("review.af_mean"), `${fmt(pf.mean_before_arcsec, 2)}″ → ${fmt(pf.mean_after_arcsec, 2)}″`, "af-mean"],
    ["σ", `${fmt(pf.sigma_arcsec, 2)}″`, "af-sigma"],
    [t("review.af_condition"), fmt(pf.condition_number, 1), "af-condition"],
    [t("review.n_pairs"), String(pf.n_pairs ?? "—"), "af-n"],
    [t("review.af_outliers"), String((pf.outlier_candidates || []).length), "af-outliers"],
  ];
  const strong = [];
  const limit = (pf.settings && pf.settings.correlation_limit) || 0.95;
  fitted.forEach((a, i) => fitted.slice(i + 1).forEach((b) => {
    const r = ((pf.correlations || {})[a] || {})[b];
    if (typeof r === "number" && Math.abs(r) > limit) strong.push(`${a}–${b} ${signed(r, 3)}`);
  }));
  return el("section", { id: "arc-pointing-fit" },
    el("h2", {}, t("review.af_title")),
    el("p", { class: "muted" }, t("review.af_intro")),
    table2([t("review.pm_terms"), "″", "σ (″)", t("review.af_leverage"), ""], [...fittedRows, ...unobsRows],
      { id: "af-terms-table" }),
    el("dl", { class: "kv", id: "af-facts" }, facts.flatMap(([k, v, id]) => [el("dt", {}, k), el("dd", { id }, v)])),
    strong.length ? el("p", { id: "af-correlations", class: "fail" }, `${t("review.af_correlated")}: ${strong.join(", ")}`) : null,
    (pf.warnings || []).length ? [el("h3", {}, t("review.warnings")),
      el("ul", { id: "af-warnings" }, pf.warnings.map((w) => el("li", {}, w)))] : null);
}

/** Time-angle sessions: the TPOINT-style pointing model fitted on the server (nothing stored):
 * residuals on the sky before and after, and the term table with formal errors. */
export async function renderPointingModel(container, bundle, { staticPlot = false, store = false } = {}) {
  if (bundle.session.method !== "time_angle" || !bundle.reduction) return;
  const section = el("section", { id: "pointing-model" }, el("h2", {}, t("review.pm_title")));
  container.append(section);
  let fit;
  try {
    fit = await api("/api/v1/pointing/fit", { method: "POST", body: { session_id: bundle.session.id } });
  } catch (e) {
    section.append(el("p", { class: "error" }, e.message));
    return;
  }
  const figs = pointingModelFigures(fit);
  const sky = el("div", { class: "chart", id: "chart-pm-sky" });
  const bars = el("div", { class: "chart", id: "chart-pm-terms" });
  section.append(el("div", { class: "charts" }, sky, bars));
  await draw(sky, figs.sky, { staticPlot });
  await draw(bars, figs.terms, { staticPlot });
  const names = Object.keys(fit.terms || {});
  section.append(
    el("p", { id: "pm-rms" }, `${t("review.pm_before")}: ${fmt(fit.sky_rms_before_arcsec, 2)}″ rms → `,
      `${t("review.pm_after")}: ${fmt(fit.sky_rms_arcsec, 2)}″ rms · n = ${fit.n}`),
    table2([t("review.pm_terms"), "″", "σ (″)"], names.map((k) => ({ cells: [k, fmt(fit.terms[k], 2),
      fmt((fit.errors || {})[k], 2)] })), { id: "pm-terms-table" }),
    (fit.warnings || []).length ? el("ul", { id: "pm-warnings" }, fit.warnings.map((w) => el("li", {}, w))) : null);
  if (store) await renderStoredModels(section, bundle, fit);
}

/** The instrument's stored pointing models (newest first) and, for supervisors and admins, the
 * control that keeps this fit as one (POST /api/v1/instruments/{id}/pointing-models {name, fit}). */
async function renderStoredModels(section, bundle, fit) {
  const instrumentId = bundle.session.instrument_id ?? (bundle.names.instrument && bundle.names.instrument.id);
  const canStore = ["supervisor", "admin"].includes(bundle.viewer.role);
  const box = el("div", { id: "pm-models" }, el("h3", {}, t("review.pm_models_title")));
  section.append(box);
  if (!instrumentId) {
    box.append(el("p", { id: "pm-no-instrument" }, t("review.pm_no_instrument")));
    return;
  }
  const list = el("div", { id: "pm-models-list" });
  let highlight = null;
  const refresh = async () => {
    let models;
    try {
      models = await api(`/api/v1/instruments/${instrumentId}/pointing-models`);
    } catch (e) {
      list.replaceChildren(el("p", { class: "error" }, `${e.status || ""} ${e.message}`));
      return;
    }
    list.replaceChildren(models.length ? table2(
      ["#", t("review.pm_model_name"), t("review.pm_model_created"), t("review.pm_model_source"), "n",
        t("review.pm_model_rms"), t("review.pm_terms")],
      models.map((md) => ({ attrs: { class: md.id === highlight ? "just-stored" : "", dataset: { id: String(md.id) } },
        cells: [String(md.id), md.name, md.created_at.slice(0, 16).replace("T", " "), md.source,
          md.n_points ?? "—", md.sky_rms_arcsec == null ? "—" : `${fmt(md.sky_rms_arcsec, 2)}″`,
          termsText(md.terms, md.errors, 2)] })), { id: "pm-models-table" })
      : el("p", { id: "pm-models-none" }, t("review.pm_models_none")));
  };
  if (canStore) {
    const n = Object.keys(fit.terms || {}).length;
    const date = (bundle.session.started_at || bundle.session.created_at || "").slice(0, 10);
    const name = el("input", { id: "pm-store-name", name: "pm-store-name", size: 40, maxlength: 200,
      value: t("review.pm_store_default", { instrument: instrumentName(bundle.names), date, n }) });
    const msg = el("p", { id: "pm-store-msg", role: "status" });
    const button = el("button", { type: "button", id: "pm-store" }, t("review.pm_store"));
    button.addEventListener("click", async () => {
      if (!name.value.trim()) { msg.textContent = t("review.pm_store_name_required"); msg.className = "error"; return; }
      button.disabled = true;
      msg.textContent = "…";
      msg.className = "";
      try {
        const row = await api(`/api/v1/instruments/${instrumentId}/pointing-models`,
          { method: "POST", body: { name: name.value.trim(), fit } });
        highlight = row.id;
        msg.textContent = t("review.pm_stored", { id: row.id, name: row.name });
        msg.className = "pass";
        msg.dataset.modelId = String(row.id);
        await refresh();
      } catch (e) {
        msg.textContent = e.status === 403 ? `${t("review.pm_store_forbidden")} (403: ${e.message})` : `${e.status || ""}: ${e.message}`;
        msg.className = "error";
      } finally {
        button.disabled = false;
      }
    });
    box.append(el("div", { class: "card no-print", id: "pm-store-box" },
      el("label", { class: "wide" }, t("review.pm_model_name"), name),
      el("div", { class: "actions" }, button), msg));
  }
  box.append(list);
  await refresh();
}
