// "Where to point, now" for the arc-length sequence (pure functions, no DOM): the target's
// place at this instant from the plan's ephemeris (js/arcmath.js interpolation), refracted
// with the session's meteo, and — once Polaris has been sighted — as the encoder reading to
// aim at: the azimuth reading minus Polaris's true azimuth at that sighting is the circle's
// orientation, added to the target's true azimuth now. The elevation is the refracted one
// (the instrument's elevation index error is what the night measures; it is not known yet).

import { directionAt, findTrack, isPolarisName, meteoOf, refco, refractionOfObserved, wrapPi } from "./arcmath.js";

const DEG = Math.PI / 180;

/** Observed (refracted) elevation [rad] of an unrefracted one: the fixed point of
 *  E_obs = E + R(E_obs), three rounds (< 1e-6″ above 5°). */
export function refract(elRad, meteo) {
  const [a, b] = refco(meteo.pressure_hpa, meteo.temperature_c, meteo.relative_humidity ?? 0.5, meteo.wavelength_um ?? 0.55);
  let obs = elRad;
  for (let i = 0; i < 3; i++) obs = elRad + refractionOfObserved(obs, a, b);
  return obs;
}

/** The circle's orientation [deg] from a Polaris sighting (reading − true azimuth), or null. */
export function orientationDeg(ephemeris, polarisSighting) {
  if (!polarisSighting || !isPolarisName(polarisSighting.target)) return null;
  const track = findTrack(ephemeris, "Polaris");
  const dir = directionAt(ephemeris, track, Date.parse(polarisSighting.utc));
  if (!dir) return null;
  return wrapPi(polarisSighting.azimuth_deg * DEG - dir.az) / DEG;
}

/**
 * Where to point at `tMs` for `target`: {azimuth_deg, elevation_deg, mode} with mode
 * "encoder" (the reading to aim at, from the last Polaris sighting) or "true" (true azimuth:
 * no usable Polaris sighting yet), or null outside the ephemeris / target not in it.
 */
export function pointNow(ephemeris, target, tMs, { polaris = null, meteo = {} } = {}) {
  const track = findTrack(ephemeris, target);
  const dir = directionAt(ephemeris, track, tMs);
  if (!dir) return null;
  const m = meteoOf(meteo, ephemeris.refraction || {});
  const el = refract(dir.el, m) / DEG;
  const orient = orientationDeg(ephemeris, polaris);
  const az = dir.az / DEG + (orient ?? 0);
  return { azimuth_deg: ((az % 360) + 360) % 360, elevation_deg: el, mode: orient === null ? "true" : "encoder" };
}
