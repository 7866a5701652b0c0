// The tablet's own state between visits (localStorage; the sightings live in the IndexedDB
// outbox): the current session, its plan, the guided-sequence position.
//
// Each session has its own plan: `plans` keeps the plan of every recent session by its tablet
// key, and `plan` is always the current session's (or null). A new session, or another
// session opened from the list, never shows the plan or targets of the one before.

const KEY = "starcal.field";
// Plans kept for the most recent sessions. An arc-length plan carries its bright-star table:
// ≈ 80–90 kB of JSON for a 1 h window (79 k characters at 40° N, 2026-12-14), ≈ 200 kB for the
// planner's longest window (6 h); measured by tests/e2e/test_field_plan_budget.py. Six kept plans plus the current one stay within
// PLANS_BUDGET_CHARS, well under Chromium's 5 M characters of localStorage per origin (the
// token, registers and session list share it); setPlan drops the oldest beyond the budget.
const KEEP_PLANS = 6;
const PLANS_BUDGET_CHARS = 2_000_000;

const DEFAULT = { session: null, plan: null, plans: {}, arc: { step: 0 }, ea: { group: "1", groups: ["1"], star: null, group_started: {} } };

export function load() {
  try {
    const s = JSON.parse(localStorage.getItem(KEY));
    const out = s ? { ...structuredClone(DEFAULT), ...s } : structuredClone(DEFAULT);
    // a plan made for another session (kept by an older version of the app) is not this one's
    if (out.plan && out.session && out.plan.session_key && out.plan.session_key !== out.session.key) out.plan = null;
    return out;
  } catch (_e) {
    return structuredClone(DEFAULT);
  }
}

export const state = load();

export function save() {
  localStorage.setItem(KEY, JSON.stringify(state));
}

/** The current session's new plan (kept with the session's tablet key). */
export function setPlan(plan) {
  state.plan = plan;
  if (state.session) {
    const plans = { ...(state.plans || {}), [state.session.key]: plan };
    const keys = Object.keys(plans).sort((a, b) => (plans[b].fetched_ms || 0) - (plans[a].fetched_ms || 0));
    const kept = [];
    let chars = JSON.stringify(plan).length; // state.plan is stored besides its copy in plans
    for (const k of keys.slice(0, KEEP_PLANS)) {
      chars += JSON.stringify(plans[k]).length;
      if (chars > PLANS_BUDGET_CHARS && k !== state.session.key) break;
      kept.push(k);
    }
    state.plans = Object.fromEntries(kept.map((k) => [k, plans[k]]));
  }
  save();
}

/** Make ``session`` the current one: its own plan (if the tablet made one), a fresh sequence. */
export function resetSession(session) {
  state.session = session;
  state.plan = (session && state.plans?.[session.key]) || null;
  state.arc = { step: 0 };
  state.ea = { group: "1", groups: ["1"], star: null, group_started: {} };
  save();
}
