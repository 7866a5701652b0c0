// frontend/js/state.js keeps the plans of recent sessions within its own budget
// (KEEP_PLANS, PLANS_BUDGET_CHARS) and frontend/js/ui.js names a problem's field by its label.
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { test } from "node:test";
import "./env.mjs";

const src = readFileSync(new URL("../../frontend/js/state.js", import.meta.url), "utf8");
const KEEP = Number(/^const KEEP_PLANS = ([\d_]+);/m.exec(src)[1].replace(/_/g, ""));
const BUDGET = Number(/^const PLANS_BUDGET_CHARS = ([\d_]+);/m.exec(src)[1].replace(/_/g, ""));
const { resetSession, setPlan, state } = await import("../../frontend/js/state.js");

const plan = (chars, ms) => ({ stars: [], pad: "x".repeat(chars), fetched_ms: ms });

test("at most KEEP_PLANS plans, the newest first; a plan of ~80 kB each keeps them all", () => {
  for (let i = 0; i < KEEP + 3; i++) {
    resetSession({ key: `k${i}` });
    setPlan(plan(80_000, 1000 + i));
  }
  const kept = Object.keys(state.plans);
  assert.equal(kept.length, KEEP);
  assert.deepEqual(kept, Array.from({ length: KEEP }, (_, j) => `k${KEEP + 2 - j}`));
  assert.ok(localStorage.getItem("starcal.field").length <= BUDGET + 10_000);
});

test("plans too large for the budget: the oldest are dropped, the current one kept", () => {
  const big = Math.floor(BUDGET / 3);
  for (let i = 0; i < KEEP; i++) {
    resetSession({ key: `b${i}` });
    setPlan(plan(big, 5000 + i));
  }
  assert.ok("b5" in state.plans && state.plan === state.plans.b5);
  assert.ok(Object.keys(state.plans).length < KEEP);
  assert.ok(localStorage.getItem("starcal.field").length <= BUDGET + 10_000, localStorage.getItem("starcal.field").length);
});

test("a problem's field path in words (en, zh-CN)", async () => {
  globalThis.navigator = /** @type {any} */ ({ language: "en", languages: ["en"] });
  const i18n = await import("../../frontend/i18n.js");
  const { fieldLabel, problemText } = await import("../../frontend/js/ui.js");
  i18n.setLanguage("en", { persist: false });
  assert.equal(fieldLabel("sightings[3].elevation_deg"), "sighting 4 · Elevation");
  assert.equal(fieldLabel("site.latitude_deg"), "Latitude");
  assert.equal(fieldLabel("something_new"), "something_new");
  assert.equal(problemText({ field: "target", message: "unknown" }), "Target: unknown");
  i18n.setLanguage("zh-CN", { persist: false });
  assert.equal(fieldLabel("sightings[3].elevation_deg"), "第 4 条观测 · 高度角");
  assert.equal(fieldLabel("window_s"), "时段");
});
