// The plan view: asks the server's planner (POST /api/v1/planner) and keeps the answer (stars,
// their places and tolerances: the catalog subset the night needs) for offline use.

import { getLanguage, t } from "../i18n.js";
import * as api from "./api.js";
import * as clock from "./clock.js";
import { setPlan, state } from "./state.js";
import { $, banner, clearProblems, fmt, h, showProblems, table } from "./ui.js";

const SVG = "http://www.w3.org/2000/svg";
const QUAD_COLOR = { NE: "#4aa3ff", SE: "#3cc37a", SW: "#ffb020", NW: "#ff5a9a" };

/** A star's name as the crew reads it: in Chinese (with the catalog name) when the UI is zh-CN. */
export function starName(target) {
  if (!target) return target;
  const p = state.plan;
  const s = p && ((p.polaris && p.polaris.target === target && p.polaris) || (p.stars || []).find((x) => x.target === target));
  return getLanguage() === "zh-CN" && s?.name_zh ? `${s.name_zh} (${target})` : target;
}

function num(id) {
  const v = $(id).value.trim();
  return v === "" ? undefined : Number(v.replace(",", "."));
}

function body() {
  const s = state.session;
  const b = {
    method: s.method,
    latitude_deg: s.site.latitude_deg,
    longitude_deg: s.site.longitude_deg,
    height_m: s.site.height_m,
    start_utc: $("#plan-start").value.trim() || clock.isoUtc(clock.nowMs()),
    window_s: (num("#plan-window") ?? 60) * 60,
  };
  const n = num("#plan-n");
  const mag = num("#plan-mag");
  if (n !== undefined) b.n_stars = n;
  if (mag !== undefined) b.max_mag = mag;
  if (s.method === "arc_length") {
    b.min_elevation_deg = num("#plan-min-el");
    b.max_elevation_deg = num("#plan-max-el");
    b.far_from_polaris = $("#plan-far").checked;
  } else {
    b.altitude_deg = num("#plan-alt");
    b.temperature_c = s.meteo.temperature_c;
    b.pressure_hpa = s.meteo.pressure_hpa;
    b.relative_humidity = s.meteo.relative_humidity;
  }
  for (const k of Object.keys(b)) if (b[k] === undefined || Number.isNaN(b[k])) delete b[k];
  return b;
}

export function initPlan() {
  $("#plan-now").addEventListener("click", () => {
    $("#plan-start").value = clock.isoUtc(clock.nowMs()).replace(/\.\d+Z$/, "Z");
  });
  $("#plan-form").addEventListener("submit", async (ev) => {
    ev.preventDefault();
    const form = $("#plan-form");
    clearProblems(form);
    if (!state.session) return showProblems(form, [{ field: null, message: t("observe.no_session") }]);
    // GET with query parameters: the service worker caches the plan by its URL
    const r = await api.call("GET", `/api/v1/planner?${new URLSearchParams(/** @type {Record<string, any>} */ (body()))}`);
    if (!r.ok) {
      if (r.status === 0) banner(t("common.offline_needed"));
      return showProblems(form, r.problems);
    }
    state.arc.step = 0;
    setPlan({ ...r.data, fetched_ms: Date.now(), session_key: state.session.key });
    refreshPlan();
  });
}

export function refreshPlan() {
  const plan = state.plan;
  const status = $("#plan-status");
  if (!plan) {
    status.textContent = t("plan.none");
    $("#plan-table").replaceChildren();
    $("#plan-timeline").replaceChildren();
    return;
  }
  status.textContent = [t("plan.cached", { when: new Date(plan.fetched_ms).toISOString().slice(0, 19).replace("T", " ") }),
    ...(plan.notes || [])].join(" · ");
  if (plan.method === "arc_length") renderArc(plan);
  else renderEa(plan);
}

function renderArc(plan) {
  $("#plan-timeline").replaceChildren(h("p", { class: "note" },
    t("plan.polaris", { az: fmt(plan.polaris.azimuth_deg, 1), el: fmt(plan.polaris.elevation_deg, 1) })));
  table($("#plan-table"),
    ["#", t("plan.star"), t("plan.mag"), t("plan.az"), t("plan.el"), t("plan.arc"), t("plan.tol1"), t("plan.tol05")],
    plan.stars.map((s, i) => ({
      s,
      cells: [i + 1, starName(s.target), fmt(s.mag, 1), fmt(s.azimuth_deg, 1), fmt(s.elevation_deg, 1), fmt(s.arc_from_polaris_deg, 1),
        s.long_tolerance ? h("span", {}, `${s.tolerance_1as_s}${s.tolerance_capped ? "+" : ""} `, h("span", { class: "tag" }, t("plan.long")))
          : String(s.tolerance_1as_s),
        String(s.tolerance_05as_s)],
    })),
    (r) => (r.s.long_tolerance ? "long" : ""));
}

function renderEa(plan) {
  const counts = Object.entries(plan.quadrant_counts || {}).map(([q, n]) => `${q} ${n}`).join(", ");
  $("#plan-timeline").replaceChildren(h("p", { class: "note" }, `${t("plan.timeline")} · ${t("plan.quadrants", { counts })}`), timeline(plan));
  table($("#plan-table"),
    ["#", t("plan.star"), t("plan.mag"), t("plan.crossing"), t("plan.az"), t("plan.quadrant"), t("plan.rate")],
    plan.stars.map((s, i) => ({
      cells: [i + 1, starName(s.target), fmt(s.mag, 1), s.crossing_utc.slice(11, 19), fmt(s.azimuth_deg, 1), s.quadrant,
        `${fmt(s.elevation_rate_deg_min, 3)} (${s.rising ? t("plan.rising") : t("plan.setting")})`],
    })));
}

/** SVG timeline: one lane per quadrant, a dot at each crossing, the azimuth written by it. */
function timeline(plan) {
  const W = 720, H = 190, L = 40, R = 10, lane = 38;
  const svg = document.createElementNS(SVG, "svg");
  svg.setAttribute("viewBox", `0 0 ${W} ${H}`);
  svg.setAttribute("id", "ea-timeline");
  const x = (sec) => L + (W - L - R) * (sec / plan.window_s);
  const add = (tag, attrs, text) => {
    const el = document.createElementNS(SVG, tag);
    for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, v);
    if (text !== undefined) el.textContent = text;
    svg.append(el);
    return el;
  };
  ["NE", "SE", "SW", "NW"].forEach((q, i) => {
    add("text", { x: 4, y: 22 + i * lane + 4 }, q);
    add("line", { x1: L, x2: W - R, y1: 22 + i * lane, y2: 22 + i * lane, class: "axis", "stroke-dasharray": "2 4" });
  });
  for (let m = 0; m <= plan.window_s / 60; m += 10) {
    add("line", { x1: x(m * 60), x2: x(m * 60), y1: 8, y2: H - 20, class: "axis", "stroke-width": 0.5 });
    add("text", { x: x(m * 60) - 8, y: H - 6 }, `${m}′`);
  }
  for (const s of plan.stars) {
    const i = ["NE", "SE", "SW", "NW"].indexOf(s.quadrant);
    const cy = 22 + i * lane;
    add("circle", { cx: x(s.crossing_offset_s), cy, r: 6, fill: QUAD_COLOR[s.quadrant], "data-target": s.target });
    add("text", { x: x(s.crossing_offset_s) - 10, y: cy - 9 }, `${Math.round(s.azimuth_deg)}°`);
  }
  return svg;
}
