// "Wrong star, at once" (arc length): right after a star is saved, its reading is compared with
// where the typed target was at the marked instant (js/pointnow.js: the plan's ephemeris, the
// circle oriented by the last Polaris sighting; elevation directly). Far off, the tablet says
// so before the next sighting and names the plan's star the reading fits; one touch corrects
// it: a sighting still on the tablet gets the new target, a stored one is excluded on the
// server with the reason and sent again under the right name (the server never edits a
// reading). The server's own rules stay the authority.

import { t } from "../i18n.js";
import * as api from "./api.js";
import "./aid_messages.js";
import { arcRad, isPolarisName } from "./arcmath.js";
import * as outbox from "./outbox.js";
import { pointNow } from "./pointnow.js";
import { $ } from "./ui.js";

/** A reading further than this from the typed star's place is questioned (a field of view). */
export const WRONG_DEG = 0.5;
const DEG = Math.PI / 180;

function separationDeg(p, reading) {
  return arcRad(p.azimuth_deg * DEG, p.elevation_deg * DEG, reading.azimuth_deg * DEG, reading.elevation_deg * DEG) / DEG;
}

/** {offDeg, fits: {target, offDeg} | null} when `sighting` is far from its target, else null. */
export function checkReading(ephemeris, sighting, polaris, meteo) {
  if (!ephemeris || !polaris || isPolarisName(sighting.target)) return null;
  const tMs = Date.parse(sighting.utc);
  const here = pointNow(ephemeris, sighting.target, tMs, { polaris, meteo });
  if (!here || here.mode !== "encoder") return null;
  const offDeg = separationDeg(here, sighting);
  if (offDeg <= WRONG_DEG) return null;
  let fits = null;
  for (const track of ephemeris.targets || []) {
    const p = pointNow(ephemeris, track.target, tMs, { polaris, meteo });
    if (!p) continue;
    const d = separationDeg(p, sighting);
    if (d <= WRONG_DEG && (!fits || d < fits.offDeg)) fits = { target: track.target, offDeg: d };
  }
  return { offDeg, fits };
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
    ? t("wrong.fits", { target, off: result.offDeg.toFixed(1), other: result.fits.target, fit: (result.fits.offDeg * 60).toFixed(1) })
    : t("wrong.none", { target, off: result.offDeg.toFixed(1) });
  box.dataset.fits = result.fits?.target || "";
  const fix = $("#wrong-star-fix");
  fix.hidden = !result.fits;
  fix.textContent = result.fits ? t("wrong.fix", { other: result.fits.target }) : "";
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
