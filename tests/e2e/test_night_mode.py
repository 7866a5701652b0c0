"""Night mode measured from screenshots: on every view of the field app (with a checked native
checkbox, a focus ring, the equal-altitude timeline) and on the review pages opened from its
Review link (plotly charts included), no pixel is near white and green and blue stay dim.
The same pages by day are measured too, so the check is known to see bright pixels."""

from __future__ import annotations

import pytest
from e2e_support import LANDSCAPE
from field_ui import Instrument, compute_plan, enter_sighting, login, open_observe, start_session
from png_pixels import brightness
from review_seed import seeded_once, sign_in

pytestmark = pytest.mark.browser
MAX_GREEN_BLUE = 40  # of 255
MAX_RED = 200


def _check(page, path, night: bool = True):
    page.screenshot(path=str(path), full_page=True)
    b = brightness(path)
    print(f"{path.name}: {b}")
    if night:
        assert b.near_white == 0, f"{path.name}: {b}"
        assert b.max_green <= MAX_GREEN_BLUE and b.max_blue <= MAX_GREEN_BLUE, f"{path.name}: {b}"
        assert b.max_red <= MAX_RED, f"{path.name}: {b}"
    return b


def test_night_mode_leaks_no_light_on_field_and_review_pages(new_context, server_url, api_client, make_user,
                                                             api_token, test_output):
    seeded = seeded_once(server_url, api_client, make_user, api_token)
    page = new_context(viewport=LANDSCAPE).new_page()
    login(page)
    # by day the same check sees white and blue (so it can fail)
    day = _check(page, test_output / "field-day-setup.png", night=False)
    assert day.max_blue > 200 and day.near_white > 0
    page.click("#night")
    page.wait_for_selector("html.night body.night")
    _check(page, test_output / "night-field-setup.png")  # native checkbox (checked) included
    start_session(page, "equal_altitude")
    compute_plan(page)
    page.wait_for_selector("#ea-timeline circle")
    _check(page, test_output / "night-field-plan-timeline.png")
    open_observe(page)
    enter_sighting(page, Instrument(seed=31))
    page.focus("#obs-target")
    page.keyboard.press("Tab")  # a keyboard focus ring on the next control
    _check(page, test_output / "night-field-observe-focus.png")
    for view in ("results", "sessions"):
        page.click(f"#tabs button[data-view={view}]")
        page.wait_for_selector(f"#view-{view}:not([hidden])")
        _check(page, test_output / f"night-field-{view}.png")

    # the Review link opens the review pages dark, charts and all
    page.click("#review-link")
    page.wait_for_selector("html.night")
    sign_in(page, "/review/index.html", seeded.supervisor)
    page.click(f"#pick-instrument button[data-id='{seeded.instrument_id}']")
    page.wait_for_selector("body[data-ready='1'] #verdict")
    page.wait_for_selector(".js-plotly-plot")
    _check(page, test_output / "night-review-history.png")
    sign_in(page, f"/review/session.html?id={seeded.arc_sessions[0]}", seeded.supervisor)
    page.wait_for_selector(".js-plotly-plot")
    _check(page, test_output / "night-review-session.png")


def test_review_pages_have_their_own_night_switch(new_context, server_url, api_client, make_user, api_token,
                                                  test_output):
    """A reviewer who never opened the field app turns night on from the review page itself: the
    dashboard, the session page (plotly charts, audit table) and the report go dark and stay dark
    across pages and a reload; turned off, the same pages are bright again (the check can fail)."""
    seeded = seeded_once(server_url, api_client, make_user, api_token)
    page = new_context(viewport=LANDSCAPE).new_page()
    sign_in(page, "/review/index.html", seeded.supervisor)
    page.click(f"#pick-instrument button[data-id='{seeded.instrument_id}']")
    page.wait_for_selector(".js-plotly-plot")
    day = _check(page, test_output / "review-day-history.png", night=False)
    assert day.near_white > 0 and day.max_blue > 200
    assert page.get_attribute("#night-toggle", "aria-pressed") == "false"
    page.click("#night-toggle")
    page.wait_for_selector("html.night #night-toggle[aria-pressed='true']")
    _check(page, test_output / "night-review-switch-history.png")
    sid = seeded.arc_sessions[0]
    sign_in(page, f"/review/session.html?id={sid}", seeded.supervisor)
    page.wait_for_selector("html.night #night-toggle[aria-pressed='true']")
    page.wait_for_selector(".js-plotly-plot")
    page.wait_for_selector("#audit-table")
    _check(page, test_output / "night-review-switch-session.png")
    sign_in(page, f"/review/report.html?session={sid}", seeded.supervisor)
    page.reload()
    page.wait_for_selector("body[data-ready='1']")
    page.wait_for_selector("html.night #night-toggle[aria-pressed='true']")
    _check(page, test_output / "night-review-switch-report.png")
    page.click("#night-toggle")
    page.wait_for_selector("html:not(.night) #night-toggle[aria-pressed='false']")
    report_day = _check(page, test_output / "review-day-report.png", night=False)
    assert report_day.near_white > 0
