// frontend/js/pointnow.js against ERFA: the place to point at (refracted elevation with the
// session's meteo; encoder azimuth after a Polaris sighting) vs observed places computed in
// Python (starcal.astro.places.observed_places, ERFA atco13) at random instants of the plan.
import assert from "node:assert/strict";
import { test } from "node:test";
import { truth } from "./env.mjs";
import { orientationDeg, pointNow } from "../../frontend/js/pointnow.js";

const T = truth();
const wrap180 = (d) => ((d + 540) % 360) - 180;

test("true place now: azimuth and refracted elevation within 0.01″ of ERFA", () => {
  let worst = 0;
  for (const q of T.true_places) {
    const p = pointNow(T.ephemeris, q.target, q.ms, { meteo: q.meteo });
    assert.equal(p.mode, "true");
    const dAz = Math.abs(wrap180(p.azimuth_deg - q.azimuth_deg)) * 3600 * Math.cos(q.elevation_deg * Math.PI / 180);
    const dEl = Math.abs(p.elevation_deg - q.elevation_deg) * 3600;
    worst = Math.max(worst, dAz, dEl);
  }
  assert.ok(T.true_places.length >= 100);
  assert.ok(worst < T.tolerance_arcsec, `worst ${worst}″`);
});

test("after a Polaris sighting the azimuth is the encoder reading to aim at", () => {
  const pol = T.polaris_sighting;
  assert.ok(Math.abs(wrap180(orientationDeg(T.ephemeris, pol) - T.orientation_deg)) * 3600 < T.tolerance_arcsec);
  for (const q of T.encoder_places) {
    const p = pointNow(T.ephemeris, q.target, q.ms, { polaris: pol, meteo: q.meteo });
    assert.equal(p.mode, "encoder");
    const dAz = Math.abs(wrap180(p.azimuth_deg - q.azimuth_deg)) * 3600 * Math.cos(q.elevation_deg * Math.PI / 180);
    assert.ok(dAz < T.tolerance_arcsec, `${q.target}: ${dAz}″`);
  }
});

test("outside the ephemeris, or a star not in the plan: no place", () => {
  const first = T.ephemeris.start_unix_ms;
  assert.equal(pointNow(T.ephemeris, "Polaris", first - 1), null);
  assert.equal(pointNow(T.ephemeris, "Not-a-planned-star", first + 60_000), null);
  assert.equal(orientationDeg(T.ephemeris, { ...T.polaris_sighting, target: "Sirius" }), null);
});
