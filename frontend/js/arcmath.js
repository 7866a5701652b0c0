// Provisional arc-length residuals computed on the tablet, offline (pure functions, no DOM).
//
// The server's compensated mode (backend/starcal/reductions/arc_length.py) takes the
// theoretical arc d between the two stars' topocentric unrefracted directions, each at its
// own instant, and the measured arc K between the two readings with refraction removed.
// The tablet does the same with what the arc-length plan carries:
//
// - theory: the plan's `ephemeris` (server: ERFA observed places with zero pressure, i.e. diurnal
//   aberration and polar motion included, every `step_s`), interpolated at each sighting's
//   instant by 4-point Lagrange on the unit vectors;
// - refraction: ERFA's model exactly as backend/starcal/astro/refraction.py applies it:
//   A, B from the algorithm of ERFA eraRefco (Green 1987 / Hohenkerk & Sinclair 1985 / Stone
//   1996; reimplemented here, not ERFA or SOFA code), removed atoiq-style:
//   E = E_obs − (A + B tan² z) tan z, tan z = max(cos E, 1e-6) / max(sin E, 0.05);
//   each sighting's own T/P/RH, 0.55 µm unless the sighting says otherwise, the standard
//   atmosphere of the site for what is missing (as the server does);
// - arcs: Vincenty's atan2 form (astro.spherical.arc_rad);
// - pairing: the server's `auto` rule on face-left readings in time order: a star between two
//   Polaris sightings no more than `bracketMaxS` (900 s) apart is paired with Polaris
//   interpolated linearly to its instant (both the readings and the theory), else with the
//   preceding Polaris, else with the following one;
// - residual = d − K − Δ with Δ the mean of d − K over the pairs computed here, as the
//   server's `residual_arcsec`; `d_minus_k_arcsec` is d − K.
//
// Face-right readings are left out (provisional values are face left only): the server
// combines L+R readings, which the tablet does not.

export const ARCSEC_PER_RAD = 206264.80624709636;
const TWO_PI = 2 * Math.PI;
const DEG = Math.PI / 180;
// ERFA atioq/atoiq clamps (backend/starcal/astro/refraction.py)
const CELMIN = 1e-6;
const SELMIN = 0.05;
export const DEFAULT_WAVELENGTH_UM = 0.55;
export const POLARIS_HIP = 11767;

const POLARIS = /^(polaris|hip\s*11767|α\s*umi|alpha\s*umi|alf\s*umi|1\s*umi|勾陈一)$/i;
export const isPolarisName = (target) => POLARIS.test(String(target ?? "").trim());

/** x mod m in [0, m) (numpy's np.mod for m > 0). */
function mod(x, m) {
  const r = x % m;
  return r < 0 ? r + m : r + 0;
}

/** Wrap to (−π, π] (astro.spherical.wrap_pi). */
export function wrapPi(a) {
  return Math.PI - mod(Math.PI - a, TWO_PI);
}

/** Refraction constants [A, B] (radians) of ERFA's model: the algorithm of eraRefco. */
export function refco(phpa, tc, rh, wl) {
  const optic = wl <= 100.0;
  const t = Math.min(Math.max(tc, -150.0), 200.0);
  const p = Math.min(Math.max(phpa, 0.0), 10000.0);
  const r = Math.min(Math.max(rh, 0.0), 1.0);
  const w = Math.min(Math.max(wl, 0.1), 1e6);
  let pw = 0.0;
  if (p > 0.0) {
    const ps = 10 ** ((0.7859 + 0.03477 * t) / (1.0 + 0.00412 * t)) * (1.0 + p * (4.5e-6 + 6e-10 * t * t));
    pw = (r * ps) / (1.0 - ((1.0 - r) * ps) / p);
  }
  const tk = t + 273.15;
  let gamma;
  if (optic) {
    const wlsq = w * w;
    gamma = ((77.53484e-6 + (4.39108e-7 + 3.666e-9 / wlsq) / wlsq) * p - 11.2684e-6 * pw) / tk;
  } else {
    gamma = (77.689e-6 * p - (6.3938e-6 - 0.375463 / tk) * pw) / tk;
  }
  let beta = 4.4474e-6 * tk;
  if (!optic) beta -= 0.0074 * pw * beta;
  return [gamma * (1.0 - beta), -gamma * (beta - gamma / 2.0)];
}

/** Refraction [rad] of an observed (refracted) elevation [rad]: (A + B tan² z) tan z (atoiq). */
export function refractionOfObserved(elObsRad, refa, refb) {
  const c = Math.max(Math.cos(elObsRad), CELMIN);
  const s = Math.max(Math.sin(elObsRad), SELMIN);
  const tz = c / s;
  return (refa + refb * tz * tz) * tz;
}

/** The meteo of one sighting, the site's standard atmosphere for what it lacks. */
export function meteoOf(sighting, refraction = {}) {
  const pick = (v, d) => (v === null || v === undefined || !Number.isFinite(Number(v)) ? d : Number(v));
  return {
    pressure_hpa: pick(sighting.pressure_hpa, refraction.standard_pressure_hpa ?? 1013.25),
    temperature_c: pick(sighting.temperature_c, refraction.standard_temperature_c ?? 15.0),
    relative_humidity: pick(sighting.relative_humidity, refraction.standard_relative_humidity ?? 0.5),
    wavelength_um: pick(sighting.wavelength_um, refraction.wavelength_um ?? DEFAULT_WAVELENGTH_UM),
  };
}

/** Observed elevation [rad] → unrefracted [rad] with meteo {pressure_hpa, temperature_c, ...}. */
export function unrefract(elObsRad, meteo) {
  const [a, b] = refco(meteo.pressure_hpa, meteo.temperature_c, meteo.relative_humidity ?? 0.5,
    meteo.wavelength_um ?? DEFAULT_WAVELENGTH_UM);
  return elObsRad - refractionOfObserved(elObsRad, a, b);
}

/** Great-circle arc [rad] between two directions: Vincenty's atan2 form (astro.spherical.arc_rad). */
export function arcRad(lon1, lat1, lon2, lat2) {
  const dlon = lon2 - lon1;
  const s1 = Math.sin(lat1), c1 = Math.cos(lat1);
  const s2 = Math.sin(lat2), c2 = Math.cos(lat2);
  const sd = Math.sin(dlon), cd = Math.cos(dlon);
  const num = Math.hypot(c2 * sd, c1 * s2 - s1 * c2 * cd);
  const den = s1 * s2 + c1 * c2 * cd;
  return Math.atan2(num, den);
}

/** Weighted mean of two nearby directions (azimuth wrapped), w the weight of the second. */
export function meanDirection(az1, el1, az2, el2, w) {
  return [mod(az1 + w * wrapPi(az2 - az1), TWO_PI), el1 + w * (el2 - el1)];
}

/** The track of `target` among `tracks` (rows {target, hip, name_zh?}): its name (exact, then any
 *  case), "HIP n", its Chinese name, or Polaris by any name; null when none is. */
export function matchTrack(tracks, target) {
  const rows = Array.isArray(tracks) ? tracks : [];
  const name = String(target ?? "").trim();
  if (!name) return null;
  if (isPolarisName(name)) return rows.find((x) => x.hip === POLARIS_HIP) || null;
  const exact = rows.find((x) => x.target === name);
  if (exact) return exact;
  const lower = name.toLowerCase();
  const anyCase = rows.find((x) => String(x.target).toLowerCase() === lower);
  if (anyCase) return anyCase;
  const hip = /^hip\s*(\d+)$/i.exec(name);
  if (hip) return rows.find((x) => x.hip === Number(hip[1])) || null;
  return rows.find((x) => x.name_zh && x.name_zh === name) || null;
}

/** The ephemeris track of a target among the plan's targets (see matchTrack). */
export function findTrack(ephemeris, target) {
  return matchTrack(ephemeris?.targets, target);
}

/** Bound [arcsec] on a pair's theoretical arc when the star's track is the plan's coarse
 *  bright-star table (ephemeris.bright: 600 s grid, nodes kept to 1e-3°) instead of a planned
 *  target's fine track, vs ERFA: measured max 2.39″ (rms 0.85″) over 4032 Polaris–star arcs,
 *  every table star of two plans (40° N, 33.9° S) at random instants, |Δt| ≤ 900 s
 *  (tests/frontend/arcmath.test.mjs), rounded up. A planned track errs by < 0.001″. */
export const COARSE_ARC_BOUND_ARCSEC = 3;

/** Where the theory of `target` comes from: {grid, track, coarse} with `grid` the object that
 *  carries start_unix_ms/step_s for directionAt — a planned target's fine track (coarse false),
 *  else the bright-star table's coarse one (coarse true) — or null when neither has it. */
export function findTheory(ephemeris, target) {
  const fine = findTrack(ephemeris, target);
  if (fine) return { grid: ephemeris, track: fine, coarse: false };
  const star = matchTrack(ephemeris?.bright?.stars, target);
  return star ? { grid: ephemeris.bright, track: star, coarse: true } : null;
}

/** Theoretical direction {az, el, coarse} [rad] of `target` at `tMs` (see findTheory), or null. */
export function theoryAt(ephemeris, target, tMs) {
  const src = findTheory(ephemeris, target);
  const dir = src ? directionAt(src.grid, src.track, tMs) : null;
  return dir ? { ...dir, coarse: src.coarse } : null;
}

const vectors = new WeakMap();

function unitVectors(track) {
  let v = vectors.get(track);
  if (!v) {
    const n = track.azimuth_deg.length;
    v = new Float64Array(3 * n);
    for (let i = 0; i < n; i++) {
      const az = track.azimuth_deg[i] * DEG, el = track.elevation_deg[i] * DEG;
      const ce = Math.cos(el);
      v[3 * i] = ce * Math.cos(az);
      v[3 * i + 1] = ce * Math.sin(az);
      v[3 * i + 2] = Math.sin(el);
    }
    vectors.set(track, v);
  }
  return v;
}

/** Theoretical direction {az, el} [rad] of `track` at `tMs` (ms since 1970), or null outside
 *  the grid: 4-point Lagrange interpolation of the unit vectors, then normalised. */
export function directionAt(ephemeris, track, tMs) {
  if (!ephemeris || !track || !Number.isFinite(tMs)) return null;
  const n = track.azimuth_deg.length;
  const x = (tMs - ephemeris.start_unix_ms) / 1000 / ephemeris.step_s;
  if (!(x >= 0 && x <= n - 1) || n < 4) return null;
  const j = Math.min(Math.max(Math.floor(x) - 1, 0), n - 4);
  const u = x - j;
  const w = [-(u - 1) * (u - 2) * (u - 3) / 6, u * (u - 2) * (u - 3) / 2, -u * (u - 1) * (u - 3) / 2, u * (u - 1) * (u - 2) / 6];
  const v = unitVectors(track);
  let px = 0, py = 0, pz = 0;
  for (let k = 0; k < 4; k++) {
    const i = 3 * (j + k);
    px += w[k] * v[i];
    py += w[k] * v[i + 1];
    pz += w[k] * v[i + 2];
  }
  return { az: mod(Math.atan2(py, px), TWO_PI), el: Math.atan2(pz, Math.hypot(px, py)) };
}

/**
 * Provisional pair residuals of an arc-length night.
 *
 * sightings: [{target, utc (ISO), azimuth_deg, elevation_deg (as read), face, temperature_c,
 *   pressure_hpa, relative_humidity, wavelength_um, client_id}] (any order).
 * Returns {pairs: [{star_client_id, star_index, polaris_indices, pairing, dt_s, measured_arc_rad,
 * theoretical_arc_rad, d_minus_k_arcsec, residual_arcsec, coarse}], delta_arcsec, sigma_arcsec,
 * n_pairs, n_coarse, coarse}.
 * A star the plan's targets lack is looked up in the bright-star table (findTheory): its pair is
 * `coarse` (theory good to COARSE_ARC_BOUND_ARCSEC, not 0.001″). Δ and σ are those of the fine
 * pairs only (`n_pairs` of them) — a coarse pair's error would sit in Δ and σ of an instrument
 * good to 1″ — and a coarse pair's residual is its d − K less that Δ; with no fine pair at all,
 * Δ and σ are the coarse pairs' (`coarse` true).
 * A pair whose star or Polaris lies outside the ephemeris (or in neither table) is left out.
 */
export function provisionalArc(sightings, ephemeris, { isRef = isPolarisName, bracketMaxS = 900 } = {}) {
  const empty = { pairs: [], delta_arcsec: null, sigma_arcsec: null, n_pairs: 0, n_coarse: 0, coarse: false };
  if (!ephemeris || !Array.isArray(ephemeris.targets)) return empty;
  const units = [];
  sightings.forEach((s, index) => {
    if ((s.face || "L") !== "L") return; // face left only (see the header)
    const ms = Date.parse(s.utc);
    if (!Number.isFinite(ms)) return;
    units.push({ s, index, ms, ref: Boolean(isRef(s.target)) });
  });
  units.sort((a, b) => a.ms - b.ms || a.index - b.index); // stable, as the server's argsort
  const t0 = units.length ? units[0].ms : 0;
  for (const u of units) {
    u.t = (u.ms - t0) / 1000;
    u.az = mod(Number(u.s.azimuth_deg) * DEG, TWO_PI);
    u.el = unrefract(Number(u.s.elevation_deg) * DEG, meteoOf(u.s, ephemeris.refraction));
    u.theory = theoryAt(ephemeris, u.s.target, u.ms);
  }
  const pairs = [];
  units.forEach((u, k) => {
    if (u.ref) return;
    let b = null, a = null;
    for (let i = k - 1; i >= 0; i--) if (units[i].ref) { b = units[i]; break; }
    for (let i = k + 1; i < units.length; i++) if (units[i].ref) { a = units[i]; break; }
    let kind, w = 0;
    if (b && a && !(a.t - b.t > bracketMaxS)) {
      kind = "bracketed";
      w = a.t === b.t ? 0.5 : (u.t - b.t) / (a.t - b.t);
    } else if (b) {
      kind = "preceding";
      a = b;
    } else if (a) {
      kind = "following";
      b = a;
    } else {
      return;
    }
    if (!u.theory || !b.theory || !a.theory) return;
    const [pa, pe] = meanDirection(b.az, b.el, a.az, a.el, w);
    const kRad = arcRad(pa, pe, u.az, u.el);
    const [ta, te] = meanDirection(b.theory.az, b.theory.el, a.theory.az, a.theory.el, w);
    const dRad = arcRad(ta, te, u.theory.az, u.theory.el);
    const tp = b.t + w * (a.t - b.t);
    pairs.push({
      star_client_id: u.s.client_id ?? null,
      star_index: u.index,
      polaris_indices: [...new Set([b.index, a.index])],
      pairing: kind,
      dt_s: u.t - tp,
      measured_arc_rad: kRad,
      theoretical_arc_rad: dRad,
      d_minus_k_arcsec: (dRad - kRad) * ARCSEC_PER_RAD,
      residual_arcsec: null,
      coarse: Boolean(u.theory.coarse || b.theory.coarse || a.theory.coarse),
    });
  });
  if (!pairs.length) return empty;
  const fine = pairs.filter((p) => !p.coarse);
  const basis = fine.length ? fine : pairs;
  const n = basis.length;
  const delta = basis.reduce((acc, p) => acc + p.d_minus_k_arcsec, 0) / n;
  for (const p of pairs) p.residual_arcsec = p.d_minus_k_arcsec - delta;
  const sigma = n > 1 ? Math.sqrt(basis.reduce((acc, p) => acc + p.residual_arcsec ** 2, 0) / (n - 1)) : null;
  return { pairs, delta_arcsec: delta, sigma_arcsec: sigma, n_pairs: n, n_coarse: pairs.length - fine.length,
    coarse: !fine.length };
}
