// frontend/js/arcmath.js: the provisional residual of a pair whose star is not a planned target
// falls back to the plan's coarse bright-star table (ephemeris.bright). The truth file carries
// ERFA arcs Polaris–bright star for every table star of two plans (40° N, 33.9° S), an ephemeris
// holding the same stars in both tables, and a night at 40° N with the server's reduction of it.
import assert from "node:assert/strict";
import { test } from "node:test";
import { truth } from "./env.mjs";
import {
  ARCSEC_PER_RAD, COARSE_ARC_BOUND_ARCSEC, arcRad, directionAt, findTheory, findTrack, matchTrack,
  provisionalArc, theoryAt,
} from "../../frontend/js/arcmath.js";

const T = truth();
const as = (rad) => rad * ARCSEC_PER_RAD;
const sep = (p, q) => as(arcRad(p.az, p.el, q.az, q.el));

test("a bright-table star's theoretical arc is within the bound of ERFA's (measured here)", () => {
  let worst = 0;
  for (const c of T.cases) {
    const err = c.arcs.map((a) => {
      const star = theoryAt(c.ephemeris, a.target, a.star_ms);
      const pol = theoryAt(c.ephemeris, "Polaris", a.polaris_ms);
      assert.ok(star && pol, `${a.target} at ${a.star_ms}`);
      assert.equal(star.coarse, true);
      assert.equal(pol.coarse, false);
      return Math.abs(as(arcRad(pol.az, pol.el, star.az, star.el) - a.arc_rad));
    });
    const max = Math.max(...err);
    const rms = Math.sqrt(err.reduce((s, e) => s + e * e, 0) / err.length);
    console.log(`${c.name}: ${c.ephemeris.bright.stars.length} bright stars, ${err.length} arcs: ` +
      `|d_coarse − d_ERFA| max ${max.toFixed(2)}″, rms ${rms.toFixed(2)}″`);
    worst = Math.max(worst, max);
  }
  assert.ok(worst <= COARSE_ARC_BOUND_ARCSEC, `${worst}″ > ${COARSE_ARC_BOUND_ARCSEC}″`);
  assert.equal(COARSE_ARC_BOUND_ARCSEC, Math.ceil(worst)); // the bound the tablet shows is the measured one, rounded up
});

test("a star in both tables: the fine track wins; without it the bright one is within the bound", () => {
  const both = T.both;
  const onlyPolaris = { ...both, targets: both.targets.filter((x) => x.hip === 11767) };
  const step = both.step_s * 1000;
  let worst = 0, n = 0;
  for (const star of both.bright.stars) {
    const fine = findTheory(both, star.target);
    assert.equal(fine.coarse, false);
    assert.equal(fine.track, findTrack(both, star.target));
    const coarse = findTheory(onlyPolaris, star.target);
    assert.equal(coarse.coarse, true);
    assert.equal(coarse.grid, both.bright);
    for (let k = 0; k < both.n_times - 1; k += 3) {
      const ms = both.start_unix_ms + k * step + 0.37 * step;
      const f = directionAt(both, fine.track, ms);
      const b = directionAt(both.bright, coarse.track, ms);
      const p = theoryAt(both, "Polaris", ms + 300_000);
      if (!p) continue;
      const d = Math.abs(as(arcRad(p.az, p.el, f.az, f.el) - arcRad(p.az, p.el, b.az, b.el)));
      assert.ok(sep(f, b) <= COARSE_ARC_BOUND_ARCSEC, `${star.target}: ${sep(f, b)}″`);
      worst = Math.max(worst, d);
      n += 1;
    }
  }
  console.log(`same stars, fine vs coarse track: ${n} arcs from Polaris, worst |Δd| ${worst.toFixed(2)}″`);
  assert.ok(n > 100 && worst <= COARSE_ARC_BOUND_ARCSEC);
});

test("bright-table names: the table's own (what the re-target writes), any case, HIP n, Chinese", () => {
  const eph = T.cases[0].ephemeris;
  const stars = eph.bright.stars;
  const zh = stars.find((s) => s.name_zh);
  for (const s of stars.slice(0, 20)) {
    assert.equal(findTrack(eph, s.target), null); // not a planned target
    assert.equal(matchTrack(stars, s.target), s);
    assert.equal(matchTrack(stars, ` ${s.target.toUpperCase()} `), s);
    assert.equal(matchTrack(stars, `HIP ${s.hip}`), s);
    assert.equal(findTheory(eph, s.target.toLowerCase()).track, s);
  }
  assert.equal(findTheory(eph, zh.name_zh).track, zh);
  assert.equal(findTheory(eph, "Polaris").coarse, false);
  for (const x of ["", "Nosuchstar", "HIP 1", null]) assert.equal(findTheory(eph, x), null);
  const noTable = { ...eph, bright: undefined };
  assert.equal(findTheory(noTable, stars[0].target), null);
});

test("a night with re-targeted bright stars: coarse pairs flagged, within the bound of the server's", () => {
  const { ephemeris, sightings, server, coarse_index: coarseIndex } = T.night;
  const out = provisionalArc(sightings, ephemeris);
  assert.equal(out.pairs.length, server.n_pairs);
  assert.deepEqual(out.pairs.filter((p) => p.coarse).map((p) => p.star_index), coarseIndex);
  const byStar = new Map(out.pairs.map((p) => [p.star_index, p]));
  const rows = server.pairs.map((r) => ({ r, mine: byStar.get(r.star_sightings[0]) }));
  const fine = rows.filter((x) => !x.mine.coarse);
  const coarse = rows.filter((x) => x.mine.coarse);
  assert.ok(fine.length >= 2 && coarse.length >= 2);
  const fineDk = Math.max(...fine.map((x) => Math.abs(x.mine.d_minus_k_arcsec - x.r.d_minus_k_arcsec)));
  const coarseDk = Math.max(...coarse.map((x) => Math.abs(x.mine.d_minus_k_arcsec - x.r.d_minus_k_arcsec)));
  assert.ok(fineDk < T.fine_tolerance_arcsec, `fine ${fineDk}″`);
  assert.ok(coarseDk <= COARSE_ARC_BOUND_ARCSEC, `coarse ${coarseDk}″`);
  // Δ and σ: the fine pairs' only; the server's fine pairs give the same
  const mean = (xs) => xs.reduce((s, x) => s + x, 0) / xs.length;
  const serverFineDelta = mean(fine.map((x) => x.r.d_minus_k_arcsec));
  assert.equal(out.n_pairs, fine.length);
  assert.equal(out.n_coarse, coarse.length);
  assert.equal(out.coarse, false);
  assert.ok(Math.abs(out.delta_arcsec - serverFineDelta) < T.fine_tolerance_arcsec);
  const serverFineSigma = Math.sqrt(fine.reduce((s, x) => s + (x.r.d_minus_k_arcsec - serverFineDelta) ** 2, 0) / (fine.length - 1));
  assert.ok(Math.abs(out.sigma_arcsec - serverFineSigma) < T.fine_tolerance_arcsec);
  // a coarse pair's residual: its d − K less that Δ, within the bound of the server's
  for (const x of coarse) {
    assert.ok(Math.abs(x.mine.residual_arcsec - (x.r.d_minus_k_arcsec - serverFineDelta)) <= COARSE_ARC_BOUND_ARCSEC);
  }
  const serverCoarseDelta = mean(coarse.map((x) => x.r.d_minus_k_arcsec));
  console.log(`night: ${fine.length} fine + ${coarse.length} coarse pairs; |Δ(d−K)| vs server fine ${fineDk.toFixed(3)}″, ` +
    `coarse ${coarseDk.toFixed(2)}″; Δ/σ fine ${out.delta_arcsec.toFixed(2)}/${out.sigma_arcsec.toFixed(2)}″, ` +
    `server (all ${server.n_pairs}) ${server.pointing_error_arcsec.toFixed(2)}/${server.sigma_arcsec.toFixed(2)}″, ` +
    `server fine ${serverFineDelta.toFixed(2)}/${serverFineSigma.toFixed(2)}″`);
  // with no fine pair at all (the planned stars' sightings left out), Δ and σ are the coarse
  // pairs' and say so
  const only = provisionalArc(sightings.filter((_s, i) => !fine.some((x) => x.r.star_sightings[0] === i)), ephemeris);
  assert.equal(only.coarse, true);
  assert.equal(only.n_pairs, coarse.length);
  assert.ok(only.pairs.every((p) => p.coarse));
  assert.ok(Math.abs(only.delta_arcsec - serverCoarseDelta) <= COARSE_ARC_BOUND_ARCSEC);
});
