"""The arc-length pair timer in compensated mode (the tablet's, since every sighting carries UTC)
holds the Polaris → star gap against the drift guard (options.max_gap_s, default 324 s, the
server's gap warning), not the pair's classic untimed tolerance; classic sessions keep it."""

from __future__ import annotations

import pytest
from e2e_support import wait_js
from field_ui import (
    Instrument,
    compute_plan,
    enter_sighting,
    login,
    open_observe,
    set_session_options,
    start_session,
)
from playwright.sync_api import expect

pytestmark = pytest.mark.browser


def aim_at(page, target: str) -> None:
    page.fill("#obs-target", target)
    page.dispatch_event("#obs-target", "change")


def test_compensated_timer_holds_the_drift_guard_and_classic_the_tolerance(new_context, api_client,
                                                                           test_output):
    page = new_context().new_page()
    login(page)
    sid = start_session(page, "arc_length")
    plan = compute_plan(page)
    open_observe(page)
    instrument = Instrument(seed=31)
    shortest = min(plan["stars"], key=lambda s: s["tolerance_1as_s"])
    tol = shortest["tolerance_1as_s"]
    timer = page.locator("#pair-timer")

    # default: past the star's classic tolerance the compensated timer stays calm
    enter_sighting(page, instrument)  # Polaris
    aim_at(page, shortest["target"])
    wait_js(page, f"Number(document.querySelector('#pair-timer').dataset.s) > {tol}",
            timeout=(tol + 20) * 1000)
    assert (timer.get_attribute("data-mode"), timer.get_attribute("data-limit")) == ("compensated", "324")
    assert "drift guard 324 s" in timer.inner_text()
    assert "over" not in (timer.get_attribute("class") or "")
    enter_sighting(page, instrument)
    assert timer.inner_text().startswith("Within the drift guard")
    expect(page.locator("#pairs-table tbody tr")).to_have_count(1)
    expect(page.locator("#pairs-table tbody tr.flag")).to_have_count(0)

    # a session's own options.max_gap_s: over it the timer turns red and the pair is flagged
    set_session_options(page, api_client, sid, {"max_gap_s": 2})
    open_observe(page)
    enter_sighting(page, instrument)  # Polaris
    aim_at(page, shortest["target"])
    page.wait_for_selector("#pair-timer.over")
    assert "drift guard 2 s" in timer.inner_text()
    enter_sighting(page, instrument)
    assert timer.inner_text().startswith("! Polaris was read")
    assert "more than the drift guard of 2 s" in timer.inner_text()
    expect(page.locator("#pairs-table tbody tr.flag")).to_have_count(2)  # both pairs exceed 2 s
    page.screenshot(path=str(test_output / "field-arc-drift-guard.png"), full_page=True)
    page.select_option("#lang", "zh-CN")
    wait_js(page, "document.querySelector('#pair-timer').textContent.includes('漂移限 2 秒')")
    page.select_option("#lang", "en")

    # classic mode: the pair's untimed tolerance, as before
    set_session_options(page, api_client, sid, {"mode": "classic"})
    open_observe(page)
    enter_sighting(page, instrument)  # Polaris
    aim_at(page, shortest["target"])
    page.wait_for_selector("#pair-timer.over", timeout=(tol + 20) * 1000)
    assert (timer.get_attribute("data-mode"), timer.get_attribute("data-limit")) == ("classic", str(tol))
    assert f"tolerance {tol} s" in timer.inner_text()
