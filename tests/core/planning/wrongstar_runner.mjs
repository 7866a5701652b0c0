// Runs frontend/js/wrongstar.js's checkReading on cases from stdin (JSON), answers to stdout.
// Used by tests/core/planning/test_wrongstar_js.py; run as
//   node --experimental-default-type=module wrongstar_runner.mjs
// (the app's modules are ES modules without a package.json: the flag makes node read them so).
//
// stdin: {module: "<path of wrongstar.js>", ephemeris, meteo, cases: [{sighting, polaris}]}
// stdout: [checkReading(...) for each case]

import { readFileSync } from "node:fs";
import { pathToFileURL } from "node:url";

const input = JSON.parse(readFileSync(0, "utf8"));
const m = await import(pathToFileURL(input.module).href);
const out = input.cases.map((c) => m.checkReading(input.ephemeris, c.sighting, c.polaris, input.meteo));
process.stdout.write(JSON.stringify(out));
