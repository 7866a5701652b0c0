"""The plans the tablet keeps in localStorage (frontend/js/state.js: KEEP_PLANS recent sessions'
plans plus the current one) fit the budget the code sets itself (PLANS_BUDGET_CHARS), measured
on real arc-length plans from the server's planner (the bright-star table travels with each
plan) for a 1 h window and for the longest window the planner takes (6 h)."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

pytestmark = pytest.mark.browser

STATE_JS = (Path(__file__).resolve().parents[2] / "frontend" / "js" / "state.js").read_text()


def _const(name: str) -> int:
    m = re.search(rf"^const {name} = ([\d_]+);", STATE_JS, re.M)
    assert m, f"state.js has no const {name}"
    return int(m.group(1).replace("_", ""))


def _plan_chars(api_client, window_s: int) -> int:
    r = api_client.get("/api/v1/planner", params={
        "method": "arc_length", "latitude_deg": 40.0, "longitude_deg": 116.3,
        "height_m": 50.0, "start_utc": "2026-12-14T13:00:00Z", "window_s": window_s})
    assert r.status_code == 200, r.text
    plan = r.json()
    assert plan["stars"]
    # as state.js stores it: the answer plus fetched_ms and session_key, JSON text
    text = json.dumps({**plan, "fetched_ms": 1.7e12, "session_key": "k-0123456789abcdef"},
                      ensure_ascii=False, separators=(",", ":"))
    print(f"window {window_s} s: {len(text)} characters, {len(text.encode())} bytes UTF-8")
    return len(text)


def test_kept_plans_fit_the_localstorage_budget(api_client):
    keep, budget = _const("KEEP_PLANS"), _const("PLANS_BUDGET_CHARS")
    hour, longest = _plan_chars(api_client, 3600), _plan_chars(api_client, 6 * 3600)
    print(f"arc-length plan: 1 h {hour / 1000:.1f} k chars, 6 h {longest / 1000:.1f} k chars; "
          f"{keep} kept + current = {(keep + 1) * longest / 1000:.0f} k of {budget / 1000:.0f} k")
    assert 60_000 < hour < 120_000, hour  # the comment in state.js says ≈ 80 k characters for 1 h
    assert (keep + 1) * longest <= budget  # every kept plan and the current one, at the longest window
    assert budget <= 2_500_000  # half of Chromium's 5 M-character localStorage per origin
