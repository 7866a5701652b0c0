// frontend/js/crossings.js on a real equal-altitude plan (the truth file: the server's planner,
// and each reading's expected questions computed in Python from the plan's numbers).
import assert from "node:assert/strict";
import { test } from "node:test";
import { truth } from "./env.mjs";
import { EARLY_S, FAR_FROM_ALTITUDE_DEG, byCrossing, checkReading, secondsTo } from "../../frontend/js/crossings.js";

const T = truth();

test("the thresholds are the ones the truth was computed with", () => {
  assert.equal(FAR_FROM_ALTITUDE_DEG, T.far_deg);
  assert.equal(EARLY_S, T.early_s);
});

test("stars come in the crossing order of the planner", () => {
  const got = byCrossing(T.plan);
  assert.deepEqual(got.map((s) => s.target), T.order);
  assert.deepEqual(got.map((s) => s.crossing_ms), T.crossing_ms);
  assert.deepEqual(byCrossing({ method: "arc_length", stars: [] }), []);
});

test("countdowns are whole seconds to the crossing", () => {
  for (const [crossing, now, left] of T.countdowns) assert.equal(secondsTo(crossing, now), left);
});

test("a reading is questioned exactly when far from the altitude or early", () => {
  assert.ok(T.readings.length >= 40);
  for (const r of T.readings) {
    const kinds = checkReading(T.plan, r.data).map((q) => q.kind);
    assert.deepEqual(kinds, r.kinds, JSON.stringify(r.data));
  }
});
