// "Wrong star, at once" (arc length): right after a star is saved, its reading is compared with
// where the typed target was at the marked instant (js/pointnow.js: the plan's ephemeris, the
// circle oriented by the last Polaris sighting; elevation directly). Far off, the tablet says
// so before the next sighting and names the star the reading fits — the nearest among the
// plan's stars and the plan's bright-star table (ephemeris.bright: every Hp ≤ 3.5 star in view
// that night, coarse tracks; stored with the plan, so this works offline); one touch corrects
// it: a sighting still on the tablet gets the new target, a stored one is excluded on the
// server with the reason and sent again under the right name (the server never edits a
// reading). The server's own rules stay the authority.

import { getLanguage, t } from "../i18n.js";
import * as api from "./api.js";
import "./aid_messages.js";
import { arcRad, directionAt, isPolarisName, matchTrack, meteoOf } from "./arcmath.js";
import * as outbox from "./outbox.js";
import { orientationDeg, pointNow, refract } from "./pointnow.js";
import { $ } from "./ui.js";

/** A reading further than this from the typed star's place is questioned (a field of view). */
export const WRONG_DEG = 0.5;
const DEG = Math.PI / 180;

function separationDeg(p, reading) {
  return arcRad(p.azimuth_deg * DEG, p.elevation_deg * DEG, reading.azimuth_deg * DEG, reading.elevation_deg * DEG) / DEG;
}

/** Where a bright-table star is at `tMs` as the encoder reads it ({azimuth_deg, elevation_deg}),
 *  or null outside its track: its coarse track's direction, refracted, plus the orientation. */
function brightPlace(ephemeris, star, tMs, orientDeg, meteo) {
  const dir = directionAt(ephemeris.bright, star, tMs);
  if (!dir) return null;
  const az = dir.az / DEG + orientDeg;
  return { azimuth_deg: ((az % 360) + 360) % 360, elevation_deg: refract(dir.el, meteoOf(meteo, ephemeris.refraction || {})) / DEG };
}

/** The place of `target` at `tMs` (encoder reading): a plan track, else a bright-table star. */
function placeOf(ephemeris, target, tMs, polaris, meteo) {
  const p = pointNow(ephemeris, target, tMs, { polaris, meteo });
  if (p) return p.mode === "encoder" ? p : null;
  const star = matchTrack(ephemeris.bright?.stars, target);
  const orient = orientationDeg(ephemeris, polaris);
  return star && orient !== null ? brightPlace(ephemeris, star, tMs, orient, meteo) : null;
}

/** {offDeg, fits: {target, offDeg, hip, bright, name_zh} | null} when `sighting` is far from its
 *  target (a planned star or a bright-table one), else null. `fits`: the nearest planned or
 *  bright-table star within WRONG_DEG of the reading. */
export function checkReading(ephemeris, sighting, polaris, meteo) {
  if (!ephemeris || !polaris || isPolarisName(sighting.target)) return null;
  const tMs = Date.parse(sighting.utc);
  const here = placeOf(ephemeris, sighting.target, tMs, polaris, meteo);
  if (!here) return null;
  const offDeg = separationDeg(here, sighting);
  if (offDeg <= WRONG_DEG) return null;
  let fits = null;
  const consider = (p, track, bright) => {
    if (!p) return;
    const d = separationDeg(p, sighting);
    if (d <= WRONG_DEG && (!fits || d < fits.offDeg)) {
      fits = { target: track.target, offDeg: d, hip: track.hip ?? null, bright, name_zh: track.name_zh || null };
    }
  };
  for (const track of ephemeris.targets || []) consider(pointNow(ephemeris, track.target, tMs, { polaris, meteo }), track, false);
  const orient = orientationDeg(ephemeris, polaris);
  if (orient !== null) {
    for (const star of ephemeris.bright?.stars || []) consider(brightPlace(ephemeris, star, tMs, orient, meteo), star, true);
  }
  return { offDeg, fits };
}

/** How the question names a fitting star: zh-CN shows a bright star's Chinese name first. */
function fitName(fits) {
  return getLanguage() === "zh-CN" && fits.name_zh ? `${fits.name_zh} (${fits.target})` : fits.target;
}

async function correct(session, record, target, reason) {
  if (!record.synced) return outbox.retarget(record.client_id, target);
  const stored = await api.call("GET", `/api/v1/sessions/${session.id}/sightings`);
  if (!stored.ok) return stored.problems;
  const row = stored.data.find((x) => x.client_id === record.client_id);
  if (row && !row.excluded) {
    const r = await api.call("PATCH", `/api/v1/sessions/${session.id}/sightings/${row.id}`, { excluded: true, reason });
    if (!r.ok) return r.status === 0 ? [{ field: null, message: "network" }] : r.problems;
  }
  await outbox.markExcluded(record.client_id, reason);
  const { client_id: _old, ...data } = record.data;
  await outbox.addSighting(session.key, session.id, { ...data, target });
  return [];
}

/** Show the question for `record` (or hide it); `done()` runs after a correction. */
export function showWrongStar(session, record, result, done) {
  const box = $("#wrong-star");
  box.hidden = !result;
  if (!result) return;
  const target = record.data.target;
  $("#wrong-star-text").textContent = result.fits
    ? t("wrong.fits", { target, off: result.offDeg.toFixed(1), other: fitName(result.fits), fit: (result.fits.offDeg * 60).toFixed(1) })
    : t("wrong.none", { target, off: result.offDeg.toFixed(1) });
  box.dataset.fits = result.fits?.target || "";
  box.dataset.fitsBright = result.fits?.bright ? "true" : "false";
  const fix = $("#wrong-star-fix");
  fix.hidden = !result.fits;
  fix.textContent = result.fits ? t("wrong.fix", { other: fitName(result.fits) }) : "";
  fix.onclick = async () => {
    fix.disabled = true;
    try {
      const other = result.fits.target;
      const problems = await correct(session, record, other, t("wrong.reason", { target, other }));
      box.hidden = !problems?.length;
      if (problems?.length) $("#wrong-star-text").textContent = problems.map((p) => (p.message === "network" ? t("errors.network") : p.message)).join(" · ");
      await done();
    } finally {
      fix.disabled = false;
    }
  };
  $("#wrong-star-keep").onclick = () => { box.hidden = true; };
}
