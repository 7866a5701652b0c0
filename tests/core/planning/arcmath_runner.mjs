// Runs frontend/js/arcmath.js on cases from stdin (JSON) and writes the answers (JSON) to stdout.
// Used by tests/core/planning/test_arcmath_js.py: node --input-type is not needed, the module is loaded
// from its source as a data: URL (it imports nothing), so no package.json "type" is required.
//
// stdin: {module: "<path of arcmath.js>", refraction: [[el_obs_rad, p, t, rh, wl], ...],
//         refco: [[p, t, rh, wl], ...], arcs: [[lon1, lat1, lon2, lat2], ...],
//         directions: {ephemeris, queries: [[target, unix_ms], ...]},
//         nights: [{ephemeris, sightings, bracket_max_s}]}

import { readFileSync } from "node:fs";

const input = JSON.parse(readFileSync(0, "utf8"));
const source = readFileSync(input.module, "utf8");
const m = await import(`data:text/javascript;base64,${Buffer.from(source).toString("base64")}`);

const out = {
  refco: (input.refco || []).map(([p, t, rh, wl]) => m.refco(p, t, rh, wl)),
  refraction: (input.refraction || []).map(([e, p, t, rh, wl]) =>
    m.unrefract(e, { pressure_hpa: p, temperature_c: t, relative_humidity: rh, wavelength_um: wl })),
  arcs: (input.arcs || []).map(([a, b, c, d]) => m.arcRad(a, b, c, d)),
  directions: [],
  nights: [],
};
if (input.directions) {
  const eph = input.directions.ephemeris;
  out.directions = input.directions.queries.map(([target, ms]) => {
    const d = m.directionAt(eph, m.findTrack(eph, target), ms);
    return d ? [d.az, d.el] : null;
  });
}
out.nights = (input.nights || []).map((n) => m.provisionalArc(n.sightings, n.ephemeris, { bracketMaxS: n.bracket_max_s ?? 900 }));
process.stdout.write(JSON.stringify(out));
