// Observing: the guided Polaris → star → Polaris sequence (arc length) and the star-by-star
// equal-altitude group. The Mark button takes the instant (device clock + measured server
// offset, ms); the readings are typed after it. Every sighting goes to the outbox first.
// Live numbers (pair residuals, group m0) come from the server's stateless
// POST /api/v1/reductions on the sightings entered so far, whenever the server is reachable.
// Until the server's value is there (offline, the normal case on a mountain), each arc pair
// shows a provisional residual computed on the tablet from the plan's ephemeris
// (js/arcmath.js: the server's compensated-mode theory, face-left readings only); a star the
// plan's targets lack (re-targeted to a bright star) from the coarse bright-star table, marked
// data-coarse and left out of the provisional Δ/σ.

import { t } from "../i18n.js";
import * as api from "./api.js";
import { formatDms } from "./angles.js";
import { COARSE_ARC_BOUND_ARCSEC, isPolarisName, provisionalArc } from "./arcmath.js";
import * as clock from "./clock.js";
import { byCrossing, renderCrossings, renderReadingCheck, tickCrossings } from "./crossings.js";
import * as outbox from "./outbox.js";
import { starName } from "./plan.js";
import { pairLimit, pairVerdict, timerText } from "./pairguard.js";
import { pointNow } from "./pointnow.js";
import { checkReading, showWrongStar } from "./wrongstar.js";
import { save, state } from "./state.js";
import { FROZEN, statusText } from "./submit.js";
import { lastError, syncNow } from "./sync.js";
import { $, banner, clearProblems, fmt, h, problemText, readValue, showProblems, table } from "./ui.js";

let mark = null; // {ms}
let rows = []; // outbox records of the current session the server has not refused
let allRows = []; // all of them, for the sightings table
let arcReport = null;
let eaReport = null;
let lastPair = null; // {lim, dt} of the last saved star: its verdict, redrawn in the current language
let shownTarget = null; // which step / star last filled the target input (never overwrite typing)
let offeredValue = ""; // what the app last put in the target input (or what a saved sighting used)

/** Suggest the next target, unless the crew has typed one of their own since the last offer:
 *  a late, asynchronous refresh must never replace a target being typed or already typed. */
function offerTarget(key, target) {
  if (mark || shownTarget === key) return;
  const input = $("#obs-target");
  if (document.activeElement === input) return; // being typed: offer again at the next refresh
  shownTarget = key;
  if (input.value.trim() && input.value !== offeredValue) return;
  input.value = target || "";
  offeredValue = input.value;
}

/** The reference star of arc-length mode (one name list: arcmath.js). */
export const isPolaris = isPolarisName;

function rules() {
  const r = state.plan?.rules || {};
  const v = (id, fallback) => (r[id] ? Number(r[id].limit) : fallback);
  // fallbacks are only used before a plan (which carries the rule set) has been fetched
  return {
    perStarMin: v("sightings_per_star_min", 10), perStarMax: v("sightings_per_star_max", 12),
    starsMin: v("stars_per_group_min", 12), starsMax: v("stars_per_group_max", 16),
    groupMin: v("sightings_per_group_min", 120), groupMin_min: v("group_duration_max", 60),
    m0Max: v("unit_weight_rms_max", 2.5),
  };
}

function planStar(target) {
  return (state.plan?.stars || []).find((s) => s.target === target);
}

// --- arc-length sequence -----------------------------------------------------------------

function arcExpected() {
  const seq = state.plan?.method === "arc_length" ? state.plan.sequence : null;
  const step = state.arc.step || 0;
  if (seq && step < seq.length) {
    const item = seq[step];
    const starIndex = seq.slice(0, step + 1).filter((x) => x.role === "star").length;
    return { ...item, index: starIndex, star: item.role === "star" ? planStar(item.target) : null };
  }
  if (seq && step >= seq.length) return { done: true, role: step % 2 ? "star" : "polaris", target: step % 2 ? "" : "Polaris" };
  return step % 2 === 0 ? { role: "polaris", target: "Polaris" } : { role: "star", target: "", index: (step + 1) / 2 };
}

function lastPolaris() {
  for (let i = rows.length - 1; i >= 0; i--) if (isPolaris(rows[i].data.target)) return rows[i];
  return null;
}

function toleranceFor(target) {
  const s = planStar(target);
  return s ? s.tolerance_1as_s : null;
}

function renderArcInstruction() {
  const e = arcExpected();
  const next = $("#next-target");
  if (e.done) next.textContent = t("observe.done");
  else if (e.role === "polaris") next.textContent = t("observe.next_polaris");
  else next.textContent = t("observe.next_star", { i: e.index, target: starName(e.target) || "…" });
  next.dataset.role = e.role;
  next.dataset.target = e.target || "";
  renderWhereNow(e);
  offerTarget(`${state.session.key}:arc:${state.arc.step}`, e.target);
}

/** The target's place at this instant (encoder reading once Polaris is sighted), live; the
 *  plan's mid-window place when the ephemeris cannot give it. */
function renderWhereNow(e = arcExpected()) {
  const el = $("#next-where");
  const eph = sessionEphemeris();
  const target = e.role === "polaris" ? "Polaris" : e.target;
  const polaris = [...rows].reverse().find((r) => isPolaris(r.data.target) && r.data.face !== "R")?.data || null;
  const now = clock.nowMs();
  const p = eph && target ? pointNow(eph, target, now, { polaris, meteo: state.session.meteo }) : null;
  if (p) {
    el.textContent = t(p.mode === "encoder" ? "point.encoder" : "point.true",
      { az: fmt(p.azimuth_deg, 2), el: fmt(p.elevation_deg, 2), utc: polaris ? polaris.utc.slice(11, 19) : "" });
    el.dataset.mode = p.mode;
    el.dataset.az = String(p.azimuth_deg);
    el.dataset.el = String(p.elevation_deg);
    el.dataset.utc = clock.isoUtc(now);
    return;
  }
  const where = e.role === "polaris" ? state.plan?.polaris : e.star;
  el.textContent = where ? t("observe.where", { az: fmt(where.azimuth_deg, 1), el: fmt(where.elevation_deg, 1) }) : "";
  el.dataset.mode = where ? "plan" : "";
}

/** Question a star reading far from its target's place (js/wrongstar.js), before the next one. */
function checkWrongStar(s, record) {
  const before = rows.filter((r) => r.seq < record.seq);
  const polaris = [...before].reverse().find((r) => isPolaris(r.data.target) && r.data.face !== "R")?.data || null;
  const result = record.data.face === "R" ? null : checkReading(sessionEphemeris(), record.data, polaris, s.meteo);
  showWrongStar(s, record, result, async () => {
    await syncNow();
    await refreshObserve();
    window.dispatchEvent(new CustomEvent("starcal:saved"));
    scheduleLive();
  });
}

function tickTimer() {
  const el = $("#pair-timer");
  if (!state.session || state.session.method !== "arc_length") return;
  const e = arcExpected();
  const p = lastPolaris();
  const last = rows[rows.length - 1];
  if (e.role === "star" && p && last && last === p) {
    const startMs = Date.parse(p.data.utc);
    const nowMs = mark ? mark.ms : clock.nowMs();
    const s = (nowMs - startMs) / 1000;
    const lim = pairLimit(state.session, toleranceFor($("#obs-target").value.trim() || e.target));
    el.textContent = timerText(lim, s);
    el.dataset.s = s.toFixed(1);
    el.dataset.mode = lim.mode;
    el.dataset.limit = String(lim.limit_s ?? "");
    el.classList.toggle("over", lim.limit_s !== null && s > lim.limit_s);
  } else {
    const flag = lastPair ? pairVerdict(lastPair.lim, lastPair.dt) : "";
    el.textContent = flag || t("arc.pair_timer_idle");
    el.classList.toggle("over", flag.startsWith("!"));
  }
}

function arcPairs() {
  const pairs = [];
  let pol = null;
  rows.forEach((r, i) => {
    if (isPolaris(r.data.target)) pol = { r, i };
    else if (pol) pairs.push({ polaris: pol.r, star: r, starIndex: i, dt_s: (Date.parse(r.data.utc) - Date.parse(pol.r.data.utc)) / 1000 });
  });
  return pairs;
}

/** The plan's ephemeris when it can serve this session (its site within 0.5°: the arc needs
 *  only an approximate site), else null. */
function sessionEphemeris() {
  const eph = state.plan?.method === "arc_length" ? state.plan.ephemeris : null;
  const site = state.session?.site;
  if (!eph || !site || !eph.site) return null;
  const dLon = ((Number(site.longitude_deg) - eph.site.longitude_deg + 540) % 360) - 180;
  return Math.abs(Number(site.latitude_deg) - eph.site.latitude_deg) <= 0.5 && Math.abs(dLon) <= 0.5 ? eph : null;
}

/** Provisional pair results by the star sighting's client_id (see js/arcmath.js). */
function provisionalPairs() {
  const eph = sessionEphemeris();
  if (!eph) return { byStar: new Map(), result: null };
  try {
    const result = provisionalArc(rows.map((r) => ({ ...r.data, client_id: r.client_id })), eph, { isRef: isPolaris });
    return { byStar: new Map(result.pairs.map((p) => [p.star_client_id, p])), result };
  } catch (_e) {
    return { byStar: new Map(), result: null }; // never let a provisional value break the screen
  }
}

function residualCell(p, rep, prov) {
  if (rep) {
    return h("span", { class: "residual", "data-client-id": p.star.client_id, "data-value": rep.residual_arcsec,
      "data-dk": rep.d_minus_k_arcsec }, fmt(rep.residual_arcsec, 2));
  }
  if (prov) {
    // a star the plan does not hold (e.g. re-targeted to a bright star): the bright-star table's
    // coarse track, good to ±COARSE_ARC_BOUND_ARCSEC, marked "≈*" and data-coarse
    const el = h("span", { class: prov.coarse ? "residual provisional coarse" : "residual provisional",
      "data-client-id": p.star.client_id, "data-provisional": prov.residual_arcsec,
      "data-provisional-dk": prov.d_minus_k_arcsec, "data-pairing": prov.pairing,
      "data-coarse": prov.coarse ? "true" : "false" }, `${prov.coarse ? "≈*" : "≈"}${fmt(prov.residual_arcsec, 2)}`);
    el.title = t("arc.provisional_title", { dk: fmt(prov.d_minus_k_arcsec, 2) })
      + (prov.coarse ? `. ${t("arc.coarse_title", { bound: COARSE_ARC_BOUND_ARCSEC })}` : "");
    return el;
  }
  return h("span", { class: "residual pending" }, navigator.onLine ? "…" : t("arc.pending"));
}

function renderArcPairs() {
  const byStar = new Map();
  for (const p of arcReport?.pairs || []) for (const k of p.star_sightings || []) byStar.set(k, p);
  const provisional = provisionalPairs();
  const pairs = arcPairs();
  let nProvisional = 0, nCoarse = 0;
  table($("#pairs-table"), ["#", t("plan.star"), t("arc.dt"), pairLimit(state.session, null).mode === "classic" ? t("plan.tol1") : t("guard.column"), t("arc.residual")],
    pairs.map((p, i) => {
      const tol = pairLimit(state.session, toleranceFor(p.star.data.target)).limit_s;
      const rep = byStar.get(p.starIndex);
      const prov = rep ? null : provisional.byStar.get(p.star.client_id);
      if (prov) nProvisional += 1;
      if (prov?.coarse) nCoarse += 1;
      return {
        over: tol !== null && p.dt_s > tol,
        cells: [i + 1, p.star.data.target, fmt(p.dt_s, 1), tol ?? "—", residualCell(p, rep, prov)],
      };
    }), (r) => (r.over ? "flag" : ""));
  renderProvisionalLegend(nProvisional, nCoarse);
  const sum = $("#arc-summary");
  const pr = provisional.result;
  if (arcReport && arcReport.pointing_error_arcsec !== undefined) {
    sum.textContent = t("arc.summary", { delta: fmt(arcReport.pointing_error_arcsec, 2), sigma: fmt(arcReport.sigma_arcsec, 2), n: arcReport.n_pairs });
    sum.dataset.delta = arcReport.pointing_error_arcsec;
    sum.dataset.sigma = arcReport.sigma_arcsec ?? "";
    sum.dataset.n = String(arcReport.n_sightings_used);
    delete sum.dataset.provisionalDelta;
    sum.classList.remove("provisional");
    delete sum.dataset.coarse;
  } else if (pr && pr.n_pairs) {
    // Δ and σ of the fine pairs only (js/arcmath.js provisionalArc); the coarse pairs' when no other
    sum.textContent = t("arc.summary_provisional", { delta: fmt(pr.delta_arcsec, 2), sigma: fmt(pr.sigma_arcsec, 2), n: pr.n_pairs })
      + (pr.coarse ? t("arc.summary_coarse", { bound: COARSE_ARC_BOUND_ARCSEC })
        : pr.n_coarse ? t("arc.summary_coarse_left_out", { k: pr.n_coarse }) : "");
    sum.dataset.provisionalDelta = String(pr.delta_arcsec);
    sum.dataset.coarse = pr.coarse ? "true" : "false";
    sum.classList.add("provisional");
  } else {
    sum.textContent = "";
    delete sum.dataset.provisionalDelta;
    delete sum.dataset.coarse;
    sum.classList.remove("provisional");
  }
}

/** "≈ computed on the tablet; the server's value replaces it when online", under the pairs,
 *  and a line for the pairs from the coarse bright-star table when there are some. */
function renderProvisionalLegend(n, nCoarse = 0) {
  let legend = $("#provisional-legend");
  if (!legend) {
    legend = h("p", { id: "provisional-legend", class: "note provisional-legend arc-only" });
    $("#pairs-table").closest(".scroll").insertAdjacentElement("afterend", legend);
  }
  legend.textContent = n ? t("arc.provisional_legend") : "";
  if (nCoarse) {
    legend.append(h("br"), h("span", { class: "coarse-legend", "data-coarse": "true" },
      t("arc.coarse_legend", { bound: COARSE_ARC_BOUND_ARCSEC })));
  }
  legend.hidden = !n;
}

function exchangeDoc(method, records, options = {}) {
  return {
    format: "starcal-observations/1",
    method,
    site: { ...state.session.site },
    options,
    sightings: records.map((r) => r.data),
  };
}

let liveBusy = false;
let liveAgain = false;

/** Run the live reduction in the background; a request made meanwhile runs once more after it. */
function scheduleLive() {
  if (liveBusy) {
    liveAgain = true;
    return;
  }
  liveBusy = true;
  (async () => {
    try {
      do {
        liveAgain = false;
        if (state.session?.method === "arc_length") await liveArc();
        else if (state.session) await liveEa();
      } while (liveAgain);
    } finally {
      liveBusy = false;
    }
  })();
}

async function liveArc() {
  if (!arcPairs().length) return;
  const used = rows.slice();
  const r = await api.call("POST", "/api/v1/reductions", exchangeDoc("arc_length", used));
  if (r.ok) arcReport = { ...r.data, n_sightings_used: used.length };
  else if (r.status >= 400) showProblems($("#observe-main"), r.problems);
  renderArcPairs();
}

// --- equal-altitude group --------------------------------------------------------------

function groupRows(g = state.ea.group) {
  return rows.filter((r) => r.data.group === g);
}

function starCounts(g) {
  const counts = new Map();
  for (const r of groupRows(g)) counts.set(r.data.target, (counts.get(r.data.target) || 0) + 1);
  return counts;
}

function nextPlanStar() {
  const counts = starCounts(state.ea.group);
  return byCrossing(state.plan).find((s) => !counts.has(s.target))?.target || "";
}

function renderEa() {
  const R = rules();
  const g = state.ea.group;
  const sel = $("#ea-group");
  sel.replaceChildren(...state.ea.groups.map((x) => h("option", { value: x }, x)));
  sel.value = g;
  if (!state.ea.star) state.ea.star = nextPlanStar();
  const star = state.ea.star;
  offerTarget(`${state.session.key}:ea:${g}:${star}`, star);
  const ps = planStar(star);
  $("#next-target").textContent = t("ea.current_star", { target: starName(star) || "…" });
  $("#next-where").textContent = ps ? `${t("observe.where", { az: fmt(ps.azimuth_deg, 1), el: fmt(state.plan.altitude_deg, 1) })} · ${ps.crossing_utc.slice(11, 19)} UTC` : "";
  const counts = starCounts(g);
  const nStar = counts.get(star) || 0;
  const gr = groupRows(g);
  const countStar = $("#ea-count-star");
  countStar.textContent = t("ea.counts_star", { n: nStar, min: R.perStarMin, max: R.perStarMax });
  countStar.dataset.n = String(nStar);
  const countGroup = $("#ea-count-group");
  countGroup.textContent = t("ea.counts_group", { n: gr.length, stars: counts.size, min_n: R.groupMin, min_s: R.starsMin, max_s: R.starsMax });
  countGroup.dataset.n = String(gr.length);
  countGroup.dataset.stars = String(counts.size);
  const warnings = [];
  if (nStar >= R.perStarMax) warnings.push(t("ea.warn_many", { target: star, n: nStar, max: R.perStarMax }));
  for (const [target, n] of counts) {
    if (target !== star && n < R.perStarMin) warnings.push(t("ea.warn_few", { target, n, min: R.perStarMin }));
  }
  if (counts.size > R.starsMax) warnings.push(t("ea.warn_stars", { n: counts.size, max: R.starsMax }));
  const left = groupLeftS();
  if (left !== null && left <= 0) warnings.push(t("ea.warn_over"));
  else if (left !== null && left < 10 * 60) warnings.push(t("ea.warn_time", { min: 10 }));
  const m0 = eaReport ? eaReport.unit_weight_rms_arcsec : null;
  if (m0 !== null && m0 !== undefined && m0 > R.m0Max) warnings.push(t("ea.warn_m0", { m0: fmt(m0, 2), limit: R.m0Max }));
  const quads = new Set([...counts.keys()].map((x) => planStar(x)?.quadrant).filter(Boolean));
  const missingQ = ["NE", "SE", "SW", "NW"].filter((q) => !quads.has(q));
  if (counts.size >= 4 && missingQ.length) warnings.push(t("ea.warn_quadrant", { q: missingQ.join(", ") }));
  $("#ea-warnings").replaceChildren(...warnings.map((w) => h("li", {}, w)));
  renderReadingCheck(state.plan, gr[gr.length - 1]);
  renderCrossings(state.plan, counts, star);
  const m0el = $("#ea-m0");
  if (eaReport && eaReport.group === g) {
    m0el.textContent = t("ea.m0", { m0: fmt(eaReport.unit_weight_rms_arcsec, 2), lat: formatDms(eaReport.latitude_deg, 1), lon: formatDms(eaReport.longitude_deg, 1) });
    m0el.dataset.m0 = String(eaReport.unit_weight_rms_arcsec);
    m0el.dataset.n = String(eaReport.n_sightings_used);
  } else {
    m0el.textContent = t("ea.m0_pending");
    delete m0el.dataset.m0;
  }
  table($("#ea-stars-table"), [t("plan.star"), t("plan.quadrant"), "n", t("arc.residual")],
    [...counts.entries()].map(([target, n]) => {
      const rep = eaReport?.group === g ? (eaReport.stars || []).find((s) => s.target === target) : null;
      return { cells: [target, planStar(target)?.quadrant || rep?.quadrant || "—", n, rep ? fmt(rep.mean_residual_arcsec, 2) : "—"], n };
    }), (r) => (r.n < R.perStarMin ? "flag" : ""));
}

function groupLeftS() {
  const gr = groupRows();
  if (!gr.length) return null;
  const first = Math.min(...gr.map((r) => Date.parse(r.data.utc)));
  return rules().groupMin_min * 60 - (clock.nowMs() - first) / 1000;
}

function tickCountdown() {
  if (!state.session || state.session.method !== "equal_altitude") return;
  const left = groupLeftS();
  const el = $("#ea-countdown");
  if (left === null) {
    el.textContent = t("ea.countdown_idle");
    el.classList.remove("over");
    return;
  }
  const s = Math.max(0, Math.floor(left));
  el.textContent = t("ea.countdown", { left: `${Math.floor(s / 60)}:${String(s % 60).padStart(2, "0")}` });
  el.classList.toggle("over", left < 10 * 60);
}

async function liveEa() {
  const g = state.ea.group;
  const gr = groupRows(g);
  if (new Set(gr.map((r) => r.data.target)).size < 3) return;
  const r = await api.call("POST", "/api/v1/reductions", exchangeDoc("equal_altitude", gr));
  if (r.ok) {
    const grp = (r.data.groups || [])[0] || {};
    eaReport = { group: g, n_sightings_used: gr.length, unit_weight_rms_arcsec: grp.unit_weight_rms_arcsec ?? r.data.unit_weight_rms_arcsec,
      latitude_deg: grp.latitude_deg ?? r.data.latitude_deg, longitude_deg: grp.longitude_deg ?? r.data.longitude_deg,
      stars: grp.stars || [], report: r.data };
  } else if (r.status >= 400) {
    showProblems($("#observe-main"), r.problems);
  }
  renderEa();
}

// --- shared entry ----------------------------------------------------------------------

function setFace(face) {
  for (const b of /** @type {NodeListOf<HTMLElement>} */ (document.querySelectorAll(".face"))) b.setAttribute("aria-pressed", String(b.dataset.face === face));
}

function face() {
  return /** @type {HTMLElement|null} */ (document.querySelector(".face[aria-pressed='true']"))?.dataset.face || "L";
}

function renderMark() {
  const el = $("#marked-utc");
  el.textContent = mark ? t("observe.marked", { utc: clock.isoUtc(mark.ms).replace("T", " ") }) : "";
  el.dataset.utc = mark ? clock.isoUtc(mark.ms) : "";
  $("#mark").classList.toggle("armed", Boolean(mark));
}

function renderSightings() {
  table($("#sightings-table"), ["#", t("observe.target"), "UTC", t("observe.azimuth"), t("observe.elevation"), t("observe.face"), t("ea.group"), "⇅"],
    [...allRows].reverse().slice(0, 40).map((r) => ({
      cells: [r.seq, r.data.target, r.data.utc.slice(11, 23), fmt(r.data.azimuth_deg, 4), fmt(r.data.elevation_deg, 4), r.data.face || "",
        r.data.group || "", r.synced ? "✓" : r.rejected ? rejectedCell(r) : "…"],
      r,
    })), (x) => (x.r.rejected ? "flag" : x.r.excluded ? "excluded" : ""));
}

function rejectedCell(r) {
  const btn = h("button", { type: "button", class: "discard", "data-client-id": r.client_id }, `✗ ${t("observe.discard_rejected")}`);
  btn.title = r.rejected.map(problemText).join("; ");
  btn.addEventListener("click", async () => {
    await outbox.discard(r.client_id);
    await refreshObserve();
    window.dispatchEvent(new CustomEvent("starcal:saved"));
  });
  return btn;
}

export async function refreshObserve() {
  try {
    await renderObserve();
  } finally {
    const view = $("#view-observe"); // counts finished renders: tests and tools wait for it to move
    view.dataset.renders = String(Number(view.dataset.renders || 0) + 1);
  }
}

async function renderObserve() {
  const s = state.session;
  $("#observe-none").hidden = Boolean(s);
  $("#observe-main").hidden = !s;
  if (!s) return;
  allRows = await outbox.listSightings(s.key);
  rows = allRows.filter((r) => !r.rejected && !r.excluded);
  const names = ["Polaris", ...(state.plan?.stars || []).map((x) => x.target)];
  $("#targets").replaceChildren(...names.map((n) => h("option", { value: n })));
  renderMark();
  if (s.method === "arc_length") {
    renderArcInstruction();
    renderArcPairs();
    tickTimer();
  } else {
    renderEa();
    tickCountdown();
  }
  renderSightings();
}

function saved() {
  document.body.dataset.saves = String(Number(document.body.dataset.saves || 0) + 1);
  window.dispatchEvent(new CustomEvent("starcal:saved"));
}

async function saveSighting() {
  try {
    await saveSightingInner();
  } finally {
    saved();
  }
}

async function saveSightingInner() {
  const box = $("#observe-main");
  clearProblems(box);
  const s = state.session;
  if (FROZEN.has(s.status)) {
    return showProblems(box, [{ field: null, message: t("loop.frozen", { id: s.id, status: statusText(s.status) }) }]);
  }
  const problems = [];
  const target = $("#obs-target").value.trim();
  if (!target) problems.push({ field: "target", message: t("errors.required") });
  const az = readValue($("#obs-az"), problems);
  const el = readValue($("#obs-el"), problems);
  if (!mark) problems.push({ field: null, message: t("observe.must_mark") });
  if (problems.length) return showProblems(box, problems);
  const data = {
    target, utc: clock.isoUtc(mark.ms), azimuth_deg: az, elevation_deg: el, face: face(),
    temperature_c: s.meteo.temperature_c, pressure_hpa: s.meteo.pressure_hpa, relative_humidity: s.meteo.relative_humidity,
  };
  if (s.method === "equal_altitude") data.group = state.ea.group;
  const rec = await outbox.addSighting(s.key, s.id, data);
  offeredValue = $("#obs-target").value; // used: the next offer may replace it
  rows.push(rec);
  allRows.push(rec);
  mark = null;
  secondMark = null;
  $("#remark-confirm").hidden = true;
  $("#obs-az").value = "";
  $("#obs-el").value = "";
  $("#mark").focus(); // ready for the next sighting
  if (s.method === "arc_length") {
    if (!isPolaris(target)) {
      const p = lastPolaris();
      const dt = p ? (Date.parse(data.utc) - Date.parse(p.data.utc)) / 1000 : null;
      lastPair = { lim: pairLimit(state.session, toleranceFor(target)), dt };
    } else {
      lastPair = null;
    }
    state.arc.step = (state.arc.step || 0) + 1;
  } else {
    state.ea.group_started[state.ea.group] ??= data.utc;
  }
  save();
  banner(t("observe.saved", { target, n: rows.length }));
  await refreshObserve();
  await syncNow();
  if (lastError?.rejected?.includes(rec.client_id)) {
    if (s.method === "arc_length") state.arc.step = Math.max(0, (state.arc.step || 0) - 1);
    save();
    await refreshObserve();
    $("#obs-target").value = target;
    showProblems(box, allRows.find((r) => r.client_id === rec.client_id)?.rejected || []);
    return;
  }
  allRows = await outbox.listSightings(s.key);
  renderSightings();
  if (s.method === "arc_length") checkWrongStar(s, allRows.find((r) => r.client_id === rec.client_id) || rec);
  if (s.method === "arc_length") scheduleLive(); // a Polaris sighting can bracket the last pair too
  if (s.method === "equal_altitude" && (starCounts(state.ea.group).get(target) || 0) >= rules().perStarMin) scheduleLive();
}

/** A second Mark within this many seconds of an unsaved one asks before replacing it. */
export const REMARK_ASK_S = 10;
let secondMark = null; // the instant of a second Mark waiting for the crew's answer

function takeMark(ms) {
  mark = { ms };
  secondMark = null;
  $("#remark-confirm").hidden = true;
  renderMark();
  tickTimer();
  const az = $("#obs-az");
  az.focus(); // the readings come next: Enter moves on (azimuth → elevation → save)
  az.select();
}

function onMark() {
  const ms = clock.nowMs(); // the instant of the touch, whatever the answer below
  if (mark && (ms - mark.ms) / 1000 < REMARK_ASK_S) {
    secondMark = ms;
    $("#remark-text").textContent = t("quick.remark", { s: ((ms - mark.ms) / 1000).toFixed(1) });
    $("#remark-confirm").hidden = false;
    $("#remark-keep").focus();
    return;
  }
  takeMark(ms);
}

export function initObserve() {
  $("#mark").addEventListener("click", onMark);
  $("#remark-replace").addEventListener("click", () => takeMark(secondMark));
  $("#remark-keep").addEventListener("click", () => {
    secondMark = null;
    $("#remark-confirm").hidden = true;
    $("#obs-az").focus();
  });
  $("#obs-az").addEventListener("keydown", (ev) => {
    if (ev.key !== "Enter") return;
    ev.preventDefault();
    $("#obs-el").focus();
    $("#obs-el").select();
  });
  $("#obs-el").addEventListener("keydown", (ev) => {
    if (ev.key !== "Enter") return;
    ev.preventDefault();
    saveSighting();
  });
  $("#obs-target").addEventListener("keydown", (ev) => {
    if (ev.key !== "Enter") return;
    ev.preventDefault();
    $("#mark").focus();
  });
  $("#discard-mark").addEventListener("click", () => {
    mark = null;
    secondMark = null;
    $("#remark-confirm").hidden = true;
    renderMark();
  });
  for (const b of /** @type {NodeListOf<HTMLElement>} */ (document.querySelectorAll(".face"))) b.addEventListener("click", () => setFace(b.dataset.face));
  $("#save-sighting").addEventListener("click", () => saveSighting());
  $("#skip-star").addEventListener("click", () => {
    const e = arcExpected();
    if (e.role === "star") state.arc.step = (state.arc.step || 0) + 2;
    save();
    refreshObserve();
  });
  $("#ea-next-star").addEventListener("click", async () => {
    const done = state.ea.star;
    state.ea.star = nextPlanStar();
    save();
    if (done) scheduleLive();
    refreshObserve();
  });
  $("#obs-target").addEventListener("change", () => {
    if (state.session?.method === "equal_altitude") {
      state.ea.star = $("#obs-target").value.trim();
      save();
      renderEa();
    }
  });
  $("#ea-group").addEventListener("change", () => {
    state.ea.group = $("#ea-group").value;
    state.ea.star = null;
    eaReport = null;
    save();
    refreshObserve();
  });
  $("#ea-new-group").addEventListener("click", () => {
    const next = String(state.ea.groups.length + 1);
    state.ea.groups.push(next);
    state.ea.group = next;
    state.ea.star = null;
    eaReport = null;
    save();
    refreshObserve();
  });
  setInterval(() => { tickTimer(); tickCountdown(); if (state.session?.method === "equal_altitude") tickCrossings(); }, 250);
  setInterval(() => {
    if (state.session?.method === "arc_length" && !$("#view-observe").hidden) renderWhereNow();
  }, 1000);
  window.addEventListener("online", () => scheduleLive());
}
