// frontend/js/pairguard.js: the arc-length pair timer's limit is the server's (the truth file
// carries backend/starcal/reductions/arc_length.py MAX_GAP_S and the classic tolerances the
// planner gives), the verdict says "over" exactly when the gap exceeds it.
import assert from "node:assert/strict";
import { test } from "node:test";
import { truth } from "./env.mjs";
import { MAX_GAP_S, arcMode, pairLimit, pairVerdict } from "../../frontend/js/pairguard.js";

const T = truth();

test("the drift guard default is the server's MAX_GAP_S", () => {
  assert.equal(MAX_GAP_S, T.max_gap_s);
});

test("the mode and limit follow the session's options, as the server reads them", () => {
  for (const c of T.cases) {
    const session = { options: c.options };
    assert.equal(arcMode(session), c.mode);
    assert.deepEqual(pairLimit(session, c.tolerance_s), { mode: c.mode, limit_s: c.limit_s });
    const v = pairVerdict(pairLimit(session, c.tolerance_s), c.dt_s);
    assert.equal(v.startsWith("! "), c.over, `${JSON.stringify(c)} → ${v}`);
  }
});
