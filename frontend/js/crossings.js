// Equal altitude against the clock: the live UTC (device clock + the measured server offset,
// js/clock.js), the plan's stars in crossing order with a countdown to each crossing of the
// group's altitude, and the check of a saved reading (far from the group's altitude, or taken
// long before its star's crossing). The crossing instants are the planner's (crossing_utc).

import { t } from "../i18n.js";
import * as clock from "./clock.js";
import { starName } from "./plan.js";
import { $, fmt, h } from "./ui.js";
import "./crossing_messages.js";

/** A reading this far (degrees) from the group's altitude is questioned. */
export const FAR_FROM_ALTITUDE_DEG = 0.5;
/** A reading marked this long (s) before its star's crossing is questioned. */
export const EARLY_S = 300;

/** The plan's stars sorted by crossing instant, each with crossing_ms. */
export function byCrossing(plan) {
  if (plan?.method !== "equal_altitude") return [];
  return plan.stars.map((s) => ({ ...s, crossing_ms: Date.parse(s.crossing_utc) }))
    .sort((a, b) => a.crossing_ms - b.crossing_ms);
}

function mmss(s) {
  const a = Math.abs(s);
  const hh = Math.floor(a / 3600);
  const mm = Math.floor((a % 3600) / 60);
  const ss = String(a % 60).padStart(2, "0");
  return hh ? `${hh}:${String(mm).padStart(2, "0")}:${ss}` : `${mm}:${ss}`;
}

/** Whole seconds from nowMs to the crossing (negative once crossed). */
export function secondsTo(crossingMs, nowMs) {
  return Math.floor((crossingMs - nowMs) / 1000);
}

/** Draw the list (stars in crossing order, the current one and the counts marked). */
export function renderCrossings(plan, counts, current) {
  const list = $("#ea-crossings");
  const stars = byCrossing(plan);
  list.replaceChildren(...stars.map((s) => h("li", {
    "data-target": s.target, "data-crossing-ms": String(s.crossing_ms),
    class: s.target === current ? "current" : null,
  }, h("span", { class: "who" }, `${starName(s.target)} · ${s.quadrant} · Az ${fmt(s.azimuth_deg, 1)}° · ${s.crossing_utc.slice(11, 19)}`),
  " ", h("span", { class: "left" }), " ", h("span", { class: "count" }, counts.get(s.target) ? `n = ${counts.get(s.target)}` : ""))));
  tickCrossings();
}

/** Every tick: the UTC clock and each star's countdown, from one instant. */
export function tickCrossings() {
  const utc = $("#ea-utc");
  const now = clock.nowMs();
  utc.dataset.ms = String(now);
  utc.textContent = t("cross.utc", { utc: clock.isoUtc(now).slice(11, 19) });
  let next = null;
  for (const li of $("#ea-crossings").children) {
    const left = secondsTo(Number(li.dataset.crossingMs), now);
    li.dataset.leftS = String(left);
    li.classList.toggle("crossed", left < 0);
    if (left >= 0 && next === null) next = li;
    li.querySelector(".left").textContent = left >= 0 ? t("cross.in", { left: mmss(left) }) : t("cross.ago", { ago: mmss(-left) });
  }
  for (const li of $("#ea-crossings").children) li.classList.toggle("upcoming", li === next);
}

/** Questions about one saved reading: [{kind, text}] (empty when it looks right). */
export function checkReading(plan, data) {
  if (plan?.method !== "equal_altitude") return [];
  const out = [];
  const off = data.elevation_deg - plan.altitude_deg;
  if (Math.abs(off) > FAR_FROM_ALTITUDE_DEG) {
    out.push({ kind: "altitude", text: t("cross.far", { el: fmt(data.elevation_deg, 2), alt: fmt(plan.altitude_deg, 2), off: fmt(off, 2) }) });
  }
  const star = byCrossing(plan).find((s) => s.target === data.target);
  const before = star ? (star.crossing_ms - Date.parse(data.utc)) / 1000 : null;
  if (before !== null && before > EARLY_S) {
    out.push({ kind: "early", text: t("cross.early", { target: starName(data.target), min: fmt(before / 60, 1), utc: star.crossing_utc.slice(11, 19) }) });
  }
  return out;
}

/** Show the questions about the group's last saved reading. */
export function renderReadingCheck(plan, lastRow) {
  const box = $("#ea-reading-check");
  const found = lastRow ? checkReading(plan, lastRow.data) : [];
  box.replaceChildren(...found.map((q) => h("li", { "data-kind": q.kind }, q.text)));
}
