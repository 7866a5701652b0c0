"""Equal altitude against the clock, on a tablet whose own clock runs 2 min fast: the live UTC
is the server-corrected instant, the plan's stars are listed in crossing order with a countdown
to each crossing (read against the planner's crossing_utc), and a reading far from the group's
altitude or marked long before its star's crossing is questioned at once (English and 简体中文)."""

from __future__ import annotations

import time
from datetime import UTC, datetime, timedelta

import pytest
from e2e_support import wait_js
from field_ui import login, open_observe, saves, start_session
from test_field_clock_angles import SKEWED_CLOCK

pytestmark = pytest.mark.browser
ALTITUDE = 45.0
EARLY_S = 300  # js/crossings.js

BOARD = """() => {
  const utc = document.querySelector('#ea-utc');
  return {shown_ms: Number(utc.dataset.ms), text: utc.textContent,
          rows: [...document.querySelectorAll('#ea-crossings li')].map((li) => ({
            target: li.dataset.target, crossing_ms: Number(li.dataset.crossingMs),
            left_s: Number(li.dataset.leftS), text: li.querySelector('.left').textContent,
            next: li.classList.contains('upcoming'), crossed: li.classList.contains('crossed')}))};
}"""


def mmss(s: int) -> str:
    return f"{s // 60}:{s % 60:02d}"


def sight(page, target: str, az: float, el: float) -> None:
    page.fill("#obs-target", target)
    page.dispatch_event("#obs-target", "change")
    page.click("#mark")
    page.fill("#obs-az", f"{az:.4f}")
    page.fill("#obs-el", f"{el:.4f}")
    before = saves(page)
    page.click("#save-sighting")
    wait_js(page, f"Number(document.body.dataset.saves || 0) > {before}")


def kinds(page) -> list[str]:
    return page.eval_on_selector_all("#ea-reading-check li", "els => els.map((e) => e.dataset.kind)")


def test_live_utc_crossing_countdowns_and_reading_checks(new_context, test_output):
    ctx = new_context()
    ctx.add_init_script(SKEWED_CLOCK)
    page = ctx.new_page()
    login(page)
    wait_js(page, "JSON.parse(localStorage.getItem('starcal.clock') || 'null') !== null")
    start_session(page, "equal_altitude")
    # a plan that started half an hour ago: stars already crossed and stars still to come
    start = (datetime.now(UTC) - timedelta(minutes=30)).strftime("%Y-%m-%dT%H:%M:%SZ")
    page.fill("#plan-start", start)
    page.fill("#plan-alt", f"{ALTITUDE:g}")
    page.click("#plan-compute")
    page.wait_for_selector("#plan-table tbody tr")
    plan = page.evaluate("window.starcalField.state.plan")
    open_observe(page)
    page.wait_for_selector(f"#ea-crossings li >> nth={len(plan['stars']) - 1}")

    before = time.time()
    board = page.evaluate(BOARD)
    after = time.time()
    shown = board["shown_ms"]
    # the clock is the corrected instant (the device runs 127 s fast), drawn as UTC
    assert before - 2 <= shown / 1000 <= after + 1, (before, shown, after)
    assert board["text"] == f"UTC {datetime.fromtimestamp(shown / 1000, UTC).strftime('%H:%M:%S')}"
    # stars in crossing order, each countdown from the planner's crossing_utc at the shown instant
    crossings = sorted(plan["stars"], key=lambda s: s["crossing_utc"])
    assert [r["target"] for r in board["rows"]] == [s["target"] for s in crossings]
    for row, star in zip(board["rows"], crossings, strict=True):
        crossing_ms = datetime.fromisoformat(star["crossing_utc"].replace("Z", "+00:00")).timestamp() * 1000
        assert row["crossing_ms"] == pytest.approx(crossing_ms, abs=0.5)
        left = (int(crossing_ms) - int(shown)) // 1000
        assert row["left_s"] == left, (row, left)
        assert row["text"] == (f"crosses in {mmss(left)}" if left >= 0 else f"crossed {mmss(-left)} ago")
        assert row["crossed"] == (left < 0)
    ahead = [r for r in board["rows"] if r["left_s"] > EARLY_S + 60]
    crossed = [r for r in board["rows"] if r["crossed"]]
    assert ahead and crossed, board["rows"]  # the plan spans the present
    assert [r["next"] for r in board["rows"]].count(True) == 1
    assert next(r for r in board["rows"] if r["next"])["left_s"] >= 0
    # and it runs
    first_ahead = ahead[0]["target"]
    wait_js(page, f"Number(document.querySelector('#ea-crossings li[data-target=\"{first_ahead}\"]')"
                  f".dataset.leftS) < {ahead[0]['left_s']}")

    by_target = {s["target"]: s for s in plan["stars"]}
    past = by_target[crossed[-1]["target"]]
    early = by_target[ahead[-1]["target"]]
    # at the group's altitude, after its crossing: nothing to question
    sight(page, past["target"], past["azimuth_deg"], ALTITUDE + 0.01)
    assert kinds(page) == []
    # long before its crossing: questioned, with the crossing instant
    sight(page, early["target"], early["azimuth_deg"], ALTITUDE - 0.02)
    assert kinds(page) == ["early"]
    assert early["crossing_utc"][11:19] in page.inner_text("#ea-reading-check")
    # far from the group's altitude
    sight(page, past["target"], past["azimuth_deg"], ALTITUDE + 2.0)
    assert kinds(page) == ["altitude"]
    assert "2.00°" in page.inner_text("#ea-reading-check")
    page.screenshot(path=str(test_output / "field-ea-crossings.png"), full_page=True)
    # in 简体中文
    page.select_option("#lang", "zh-CN")
    wait_js(page, "document.querySelector('#ea-reading-check').textContent.includes('本组高度')")
    wait_js(page, "[...document.querySelectorAll('#ea-crossings .left')]"
                  ".every((e) => /通过/.test(e.textContent))")
