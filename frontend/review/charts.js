// Plotly figure builders: pure functions from report / history JSON to {data, layout}.
// Every builder returns a fixed set of traces so the tests can count traces and points.
import { plotlyLocale } from "../enums.js";
import { isPolarisName } from "../js/arcmath.js";
import { t } from "./common.js";

const FLAG = { color: "#c0392b", symbol: "x", size: 10 };
const USED = { color: "#1f77b4", size: 8 };
const BASE_LAYOUT = { margin: { l: 60, r: 20, t: 40, b: 50 }, hovermode: "closest", showlegend: true,
  legend: { orientation: "h", y: -0.25 } };

function layout(title, xTitle, yTitle, extra = {}) {
  return { ...BASE_LAYOUT, title: { text: title }, xaxis: { title: { text: xTitle } },
    yaxis: { title: { text: yTitle }, zeroline: true }, ...extra };
}

/** A sky plot on cartesian axes (plotly's basic bundle has no polar traces): zenith at the
 *  centre, north up, east right (azimuth clockwise), the radius 90° − elevation; rings at
 *  elevation 60°, 30°, 0° and the N/E/S/W spokes are layout shapes, so the traces are the data.
 *  @param {number} azDeg @param {number} elDeg @returns {[number, number]} */
export function skyXY(azDeg, elDeg) {
  const r = 90 - elDeg;
  const a = (azDeg * Math.PI) / 180;
  return [r * Math.sin(a), r * Math.cos(a)];
}

/** Sky-plot fields of a scatter trace for rows with azimuth_deg / elevation_deg. */
function skyPoints(rows) {
  const xy = rows.map((r) => skyXY(r.azimuth_deg, r.elevation_deg));
  return { x: xy.map((p) => p[0]), y: xy.map((p) => p[1]),
    customdata: rows.map((r) => [r.azimuth_deg, r.elevation_deg]),
    hovertemplate: "A %{customdata[0]:.2f}° E %{customdata[1]:.2f}°<br>%{text}<extra></extra>" };
}

function skyLayout(title) {
  const ring = (r) => ({ type: "circle", xref: "x", yref: "y", x0: -r, y0: -r, x1: r, y1: r,
    line: { color: "#bbb", width: 1 }, layer: "below" });
  const spoke = (a) => ({ type: "line", xref: "x", yref: "y", x0: 0, y0: 0, x1: 90 * Math.sin(a), y1: 90 * Math.cos(a),
    line: { color: "#ddd", width: 1 }, layer: "below" });
  const label = (text, x, y) => ({ text, x, y, xref: "x", yref: "y", showarrow: false, font: { color: "#666" } });
  const axis = { range: [-100, 100], visible: false, fixedrange: true };
  return { ...BASE_LAYOUT, title: { text: title },
    xaxis: { ...axis, scaleanchor: "y", scaleratio: 1 }, yaxis: axis,
    shapes: [ring(30), ring(60), ring(90), ...[0, 90, 180, 270].map((d) => spoke((d * Math.PI) / 180))],
    annotations: [label("N", 0, 96), label("E", 96, 0), label("S", 0, -96), label("W", -96, 0),
      label("60°", 3, 33), label("30°", 3, 63), label("0°", 3, 93)] };
}

/** Group labels are names ("1", "A"), not numbers. */
function categoryX(lay) {
  return { ...lay, xaxis: { ...lay.xaxis, type: "category" } };
}

function num(v) {
  return typeof v === "number" && Number.isFinite(v) ? v : null;
}

/** Star azimuth/elevation of an arc-length pair: from the pair, else from its star sighting. */
export function pairGeometry(pair, sightings = []) {
  const az = num(pair.star_azimuth_deg ?? pair.azimuth_deg);
  const elv = num(pair.star_elevation_deg ?? pair.elevation_deg);
  if (az !== null && elv !== null) return { az, el: elv };
  // star_sightings: positions in the session document, i.e. in the session's sightings by id
  const idx = Array.isArray(pair.star_sightings) ? pair.star_sightings[0] : pair.star_index;
  let s = Number.isInteger(idx) ? sightings[idx] : undefined;
  if (!s) {
    const when = pair.star_utc ? Date.parse(pair.star_utc) : NaN;
    s = sightings.find((x) => x.target === pair.target && Date.parse(x.utc) === when)
      || sightings.find((x) => x.target === pair.target && !isPolarisName(x.target));
  }
  return { az: s ? num(s.azimuth_deg) : null, el: s ? num(s.elevation_deg) : null };
}

/** A pair is flagged when rejected, excluded or out of its time tolerance. */
export function pairFlag(pair) {
  if (pair.rejected || pair.excluded) return pair.reason || pair.rejected_reason || t("review.rejected");
  if (pair.within_tolerance === false) return "out of tolerance";
  return null;
}

function split(items, flagFn) {
  const used = [], flagged = [];
  items.forEach((it) => (flagFn(it) ? flagged : used).push(it));
  return [used, flagged];
}

function twoTraces(used, flagged, xOf, yOf, textOf) {
  return [
    { type: "scatter", mode: "markers", name: t("review.used"), marker: USED,
      x: used.map(xOf), y: used.map(yOf), text: used.map(textOf) },
    { type: "scatter", mode: "markers", name: t("review.flagged"), marker: FLAG,
      x: flagged.map(xOf), y: flagged.map(yOf), text: flagged.map(textOf) },
  ];
}

/** Arc-length: residual per pair against star azimuth, elevation and time (3 figures × 2 traces). */
export function arcLengthFigures(report, sightings = []) {
  const pairs = (report.pairs || []).map((p) => ({ ...p, ...pairGeometry(p, sightings) }));
  const [used, flagged] = split(pairs, pairFlag);
  const text = (p) => `${p.target}: ${p.residual_arcsec?.toFixed(2)}″${pairFlag(p) ? ` (${pairFlag(p)})` : ""}`;
  const delta = num(report.pointing_error_arcsec);
  const shapes = delta === null ? [] : [{ type: "line", xref: "paper", x0: 0, x1: 1, y0: delta, y1: delta,
    line: { dash: "dash", color: "#2ca02c" } }];
  const y = (p) => p.residual_arcsec;
  return {
    az: { data: twoTraces(used, flagged, (p) => p.az, y, text),
      layout: layout(t("review.residual_vs_az"), t("review.azimuth"), t("review.residual"), { shapes }) },
    el: { data: twoTraces(used, flagged, (p) => p.el, y, text),
      layout: layout(t("review.residual_vs_el"), t("review.elevation"), t("review.residual"), { shapes }) },
    time: { data: twoTraces(used, flagged, (p) => p.star_utc, y, text),
      layout: layout(t("review.residual_vs_time"), t("review.utc"), t("review.residual"), { shapes }) },
  };
}

/** Per-sighting rows of a time-angle report. */
export function timeAngleRows(report) {
  return report.sightings || report.residuals || report.points || [];
}

/** Time-angle: ΔA·cosE and ΔE against azimuth and elevation (2 traces each) and a compass (2 traces). */
export function timeAngleFigures(report) {
  const rows = timeAngleRows(report);
  const ok = rows.filter((r) => !(r.rejected || r.excluded));
  const bad = rows.filter((r) => r.rejected || r.excluded);
  const pair = (xKey, title, xTitle) => ({
    data: [
      { type: "scatter", mode: "markers", name: "ΔA·cosE", marker: { color: "#1f77b4", size: 8 },
        x: ok.map((r) => r[xKey]), y: ok.map((r) => r.daz_cos_el_arcsec) },
      { type: "scatter", mode: "markers", name: "ΔE", marker: { color: "#ff7f0e", size: 8, symbol: "diamond" },
        x: ok.map((r) => r[xKey]), y: ok.map((r) => r.del_arcsec) },
    ],
    layout: layout(title, xTitle, "″"),
  });
  const mag = (r) => Math.hypot(r.daz_cos_el_arcsec || 0, r.del_arcsec || 0);
  const compass = {
    data: [
      { type: "scatter", mode: "markers", name: t("review.used"), ...skyPoints(ok),
        text: ok.map((r) => `${r.target || ""} |Δ| = ${mag(r).toFixed(2)}″`),
        marker: { size: ok.map((r) => 6 + Math.min(20, 2 * mag(r))), color: ok.map(mag), colorscale: "Viridis",
          showscale: true, colorbar: { title: { text: "″" } } } },
      { type: "scatter", mode: "markers", name: t("review.flagged"), marker: FLAG, ...skyPoints(bad),
        text: bad.map((r) => r.reason || "") },
    ],
    layout: skyLayout(t("review.compass")),
  };
  return { az: pair("azimuth_deg", t("review.ta_vs_az"), t("review.azimuth")),
    el: pair("elevation_deg", t("review.ta_vs_el"), t("review.elevation")), compass };
}

const QUADRANTS = ["NE", "SE", "SW", "NW"];

export function quadrantOf(azDeg) {
  const a = ((azDeg % 360) + 360) % 360;
  return QUADRANTS[Math.floor(a / 90)];
}

function groupStars(g) {
  return g.stars || g.per_star || g.star_residuals || [];
}

function groupLabel(g, i) {
  return String(g.group ?? g.name ?? i + 1);
}

/** Equal altitude: per-star residuals (1 trace per group), quadrant coverage (4 traces: NE/SE/SW/NW),
 * and each group's deviation from the point mean in λ (s) and φ (″) (2 traces), as in table 5. */
export function equalAltitudeFigures(report) {
  const groups = report.groups || [];
  const perStar = {
    data: groups.map((g, i) => {
      const stars = groupStars(g);
      return { type: "bar", name: `${t("review.group")} ${groupLabel(g, i)}`,
        x: stars.map((s) => s.target), y: stars.map((s) => s.mean_residual_arcsec ?? s.residual_arcsec) };
    }),
    layout: layout(t("review.per_star"), t("review.target"), t("review.residual"), { barmode: "group" }),
  };
  const counts = groups.map((g) => {
    const q = g.quadrants || g.stars_per_quadrant;
    if (q && typeof q === "object") return q;
    const c = { NE: 0, SE: 0, SW: 0, NW: 0 };
    groupStars(g).forEach((s) => { if (num(s.azimuth_deg) !== null) c[quadrantOf(s.azimuth_deg)] += 1; });
    return c;
  });
  const quads = {
    data: QUADRANTS.map((q) => ({ type: "bar", name: q, x: groups.map(groupLabel), y: counts.map((c) => c[q] ?? 0) })),
    layout: categoryX(layout(t("review.quadrants"), t("review.group"), t("review.n_stars"), { barmode: "stack" })),
  };
  const dev = groupDeviations(report);
  const lim = (report.point && report.point.difference_limits) || report.difference_limits || {};
  const shapes = [];
  for (const k of ["k2", "k3"]) {
    const v = num(lim[k] && lim[k].longitude_s);
    if (v !== null) {
      for (const s of [v, -v]) {
        shapes.push({ type: "line", xref: "paper", x0: 0, x1: 1, y0: s, y1: s, yref: "y",
          line: { dash: k === "k3" ? "dot" : "dash", color: "#888" } });
      }
    }
  }
  const groupDev = {
    data: [
      { type: "bar", name: "v λ (s)", x: dev.map((d) => d.group), y: dev.map((d) => d.dlon_s), yaxis: "y" },
      { type: "scatter", mode: "markers", name: "v φ (″)", x: dev.map((d) => d.group), y: dev.map((d) => d.dlat_arcsec),
        yaxis: "y2", marker: { color: "#d62728", size: 9 } },
    ],
    layout: categoryX(layout(t("review.group_dev"), t("review.group"), "v λ (s)", { shapes,
      margin: { ...BASE_LAYOUT.margin, r: 60 },
      yaxis2: { title: { text: "v φ (″)" }, overlaying: "y", side: "right" } })),
  };
  return { perStar, quads, groupDev };
}

/** Each group's deviation from the point mean: from the report when given, else computed. */
export function groupDeviations(report) {
  const groups = report.groups || [];
  const given = (report.point && report.point.deviations) || report.deviations;
  if (Array.isArray(given) && given.length) {
    return given.map((d, i) => ({ group: String(d.group ?? i + 1), dlon_s: num(d.longitude_s),
      dlat_arcsec: num(d.latitude_arcsec), within_k2: d.within_k2, within_k3: d.within_k3 }));
  }
  const lat = num(report.latitude_deg), lon = num(report.longitude_deg);
  return groups.map((g, i) => ({ group: groupLabel(g, i),
    dlon_s: lon === null || num(g.longitude_deg) === null ? null : (g.longitude_deg - lon) * 240,
    dlat_arcsec: lat === null || num(g.latitude_deg) === null ? null : (g.latitude_deg - lat) * 3600 }));
}

/** Control chart: values with σ error bars, mean, mean ± 2σ and mean ± 3σ (4 traces).
 * @param {Record<string, any>[]} points @param {any} limits
 * @param {{x?: string, y?: string, sigma?: string, title?: string, yTitle?: string, name?: string,
 *          text?: (p: Record<string, any>) => string}} [options] */
export function controlChart(points, limits, { x = "at", y, sigma, title, yTitle, name, text } = {}) {
  const xs = points.map((p) => p[x]);
  const span = xs.length ? [xs[0], xs[xs.length - 1]] : [];
  const band = (k) => {
    if (!limits || limits.sigma == null || !span.length) return { x: [], y: [] };
    const lo = limits[`lower_${k}sigma`], hi = limits[`upper_${k}sigma`];
    return { x: [span[0], span[1], null, span[0], span[1]], y: [hi, hi, null, lo, lo] };
  };
  const mean = limits && limits.mean != null && span.length
    ? { x: span, y: [limits.mean, limits.mean] } : { x: [], y: [] };
  const colour = points.map((p) => ({ out: "#c0392b", warning: "#e67e22" }[p.control] || "#1f77b4"));
  return {
    data: [
      { type: "scatter", mode: "lines+markers", name: name || yTitle, x: xs, y: points.map((p) => p[y]),
        text: points.map(text || ((p) => `#${p.session_id}`)), customdata: points.map((p) => p.session_id),
        error_y: sigma ? { type: "data", array: points.map((p) => p[sigma] ?? 0), visible: true, thickness: 1 } : undefined,
        marker: { color: colour, size: 8 }, line: { color: "#9ab" } },
      { type: "scatter", mode: "lines", name: t("review.control_mean"), ...mean, line: { color: "#2ca02c" } },
      { type: "scatter", mode: "lines", name: t("review.control_2s"), ...band(2), line: { color: "#e67e22", dash: "dash" } },
      { type: "scatter", mode: "lines", name: t("review.control_3s"), ...band(3), line: { color: "#c0392b", dash: "dot" } },
    ],
    layout: { ...layout(title, t("review.date"), yTitle), ...singleDayRange(xs) },
  };
}

const DAY_MS = 86400000;

/** A lone point gets a month-wide date axis instead of plotly's millisecond zoom. */
function singleDayRange(xs) {
  if (xs.length !== 1) return {};
  const t0 = Date.parse(xs[0]);
  return { xaxis: { type: "date", title: { text: t("review.date") },
    range: [new Date(t0 - 15 * DAY_MS).toISOString(), new Date(t0 + 15 * DAY_MS).toISOString()] } };
}

/** Adjacent-calibration changes against the grade's change band (±limit): 2 traces. */
export function changeChart(changes, title) {
  const xs = changes.map((c) => c.after_at);
  const lim = changes.length ? changes[changes.length - 1].limit_s : null;
  const span = xs.length ? [xs[0], xs[xs.length - 1]] : [];
  return {
    data: [
      { type: "bar", name: t("review.change"), x: xs, y: changes.map((c) => c.change_s), width: changes.map(() => 4 * DAY_MS),
        marker: { color: changes.map((c) => (c.passed ? "#1f77b4" : "#c0392b")) } },
      { type: "scatter", mode: "lines", name: `${t("review.band")} ±${lim ?? ""} s`,
        x: lim == null ? [] : [span[0], span[1], null, span[0], span[1]],
        y: lim == null ? [] : [lim, lim, null, -lim, -lim], line: { color: "#c0392b", dash: "dash" } },
    ],
    layout: { ...layout(title, t("review.date"), t("review.change")), ...singleDayRange(xs) },
  };
}

/** Narrower than this (CSS px), a chart's toolbar would sit over a centred title (a phone). */
const NARROW_PX = 600;
/** Below the toolbar's row at the top right (its buttons are 44 px touch targets, review.css). */
const TOOLBAR_PX = 56;
const TITLE_PX = 14;

/** A title broken into lines (plotly's <br>) of at most ``width`` px at TITLE_PX: at spaces,
 *  or anywhere in text without them (简体中文). @param {string} text @param {number} width */
export function wrapTitle(text, width) {
  const perLine = Math.max(8, Math.floor(width / (TITLE_PX * 0.62)));
  const wide = (ch) => (/[\u2e80-\u9fff\uff00-\uffef]/.test(ch) ? 1.65 : 1);
  const len = (str) => [...str].reduce((n, ch) => n + wide(ch), 0);
  const lines = [];
  let line = "";
  for (const word of text.split(/(?<= )/)) {
    if (line && len(line + word) > perLine) { lines.push(line.trimEnd()); line = ""; }
    for (const ch of word) {
      if (len(line + ch) > perLine && ch !== " ") { lines.push(line.trimEnd()); line = ""; }
      line += ch;
    }
  }
  if (line.trim()) lines.push(line.trimEnd());
  return lines.join("<br>");
}

/** On a narrow chart the title goes below the toolbar's row, left, wrapped to the width,
 *  instead of under the toolbar. @param {HTMLElement} div @param {any} lay @param {boolean} staticPlot */
function titleClearOfToolbar(div, lay, staticPlot) {
  const text = lay.title?.text;
  if (staticPlot || !text || div.clientWidth >= NARROW_PX) return lay;
  const wrapped = wrapTitle(text, div.clientWidth - 16);
  const lines = wrapped.split("<br>").length;
  const margin = lay.margin || {};
  const below = TOOLBAR_PX + (lines - 1) * 12; // plotly lifts a title's first lines as it grows
  return { ...lay, margin: { ...margin, t: below + lines * (TITLE_PX + 6) + 8 },
    title: { ...lay.title, text: wrapped, x: 0, xref: "container", xanchor: "left", y: 1, yref: "container",
      yanchor: "top", pad: { t: below, l: 8 }, font: { size: TITLE_PX } } };
}

/** Draw a figure into a div (Plotly from /vendor/plotly-basic.min.js). */
export async function draw(div, fig, { staticPlot = false } = {}) {
  const Plotly = window.Plotly;
  await Plotly.newPlot(div, fig.data, titleClearOfToolbar(div, fig.layout, staticPlot),
    { responsive: !staticPlot, staticPlot, displaylogo: false, ...plotlyLocale() });
  return div;
}

/** Pointing model: residuals on the sky before and after the fit (compass, 2 traces), marker
 * size by |residual|, plus the formal-error bars of the terms (1 trace). */
export function pointingModelFigures(fit) {
  const mag = (r) => Math.hypot(r.daz_cos_el_arcsec || 0, r.del_arcsec || 0);
  const trace = (rows, name, color) => ({ type: "scatter", mode: "markers", name, ...skyPoints(rows),
    text: rows.map((r) => `${r.label || ""} |Δ| = ${mag(r).toFixed(2)}″`),
    marker: { size: rows.map((r) => 5 + Math.min(22, 1.5 * mag(r))), color, opacity: 0.7 } });
  const before = fit.residuals_before || [];
  const after = fit.residuals || [];
  const sky = {
    data: [trace(before, `${t("review.pm_before")} (${(fit.sky_rms_before_arcsec ?? NaN).toFixed(2)}″ rms)`, "#c0392b"),
      trace(after, `${t("review.pm_after")} (${(fit.sky_rms_arcsec ?? NaN).toFixed(2)}″ rms)`, "#1f77b4")],
    layout: skyLayout(t("review.pm_sky")),
  };
  const names = Object.keys(fit.terms || {});
  const terms = {
    data: [{ type: "bar", name: t("review.pm_terms"), x: names, y: names.map((k) => fit.terms[k]),
      error_y: { type: "data", array: names.map((k) => (fit.errors || {})[k] ?? 0), visible: true } }],
    layout: categoryX(layout(t("review.pm_terms"), "", "″")),
  };
  return { sky, terms };
}
