// frontend/js/angles.js against astropy's Angle (the truth file): DMS strings typed the ways a
// crew types them, and the DMS text the tablet shows.
import assert from "node:assert/strict";
import { test } from "node:test";
import { truth } from "./env.mjs";
import { formatDms, parseAngle } from "../../frontend/js/angles.js";

const T = truth();

test("typed DMS and decimal strings parse to astropy's degrees (< 1e-9 deg)", () => {
  assert.ok(T.parse.length >= 500);
  for (const [text, deg] of T.parse) {
    const got = parseAngle(text);
    assert.ok(got !== null, `not parsed: ${text}`);
    assert.ok(Math.abs(got - deg) < 1e-9, `${text}: ${got} != ${deg}`);
  }
});

test("what is not an angle is refused (null)", () => {
  for (const text of T.refused) assert.equal(parseAngle(text), null, text);
});

test("formatDms gives astropy's rounded DMS and parses back within 0.05″", () => {
  assert.ok(T.format.length >= 500);
  for (const [deg, text] of T.format) {
    assert.equal(formatDms(deg, 1), text, `${deg}`);
    assert.ok(Math.abs(parseAngle(formatDms(deg, 1)) - deg) * 3600 <= 0.05 + 1e-9);
  }
});
