"""The review and administration pages on a phone (390×844, touch), in English by day and in
简体中文 at night (each page's own switch): the dashboard and an instrument's history, session
pages with their plotly charts (sized to the screen, the toolbar off the titles), the printable
report, every admin section with its form open, and the review pages offline after one visit.
Each page fits the width (nothing sideways), every control and link is ≥ 44 px, and it is kept
as test-output/phone/<topic>-<lang>-<day|night>.png (night: no pixel near white)."""

from __future__ import annotations

import pytest
from admin_ui import ADMIN, go, open_admin
from e2e_support import wait_js
from phone_ui import LOOKS, PAGE_SMALL, fits, on_screen, phone, shoot
from review_seed import seeded_once, sign_in
from test_admin_layout import SECTIONS

pytestmark = pytest.mark.browser

#: each plotly chart: within the screen, and its toolbar (when drawn) clear of its title
CHARTS = """() => [...document.querySelectorAll('.js-plotly-plot')].map((div) => {
  const r = div.getBoundingClientRect();
  const bar = div.querySelector('.modebar');
  const title = div.querySelector('.gtitle');
  const b = bar && bar.getBoundingClientRect(), t = title && title.getBoundingClientRect();
  const overlap = !!(b && t && b.width > 0 && t.width > 0 && b.left < t.right && t.left < b.right
                     && b.top < t.bottom && t.top < b.bottom);
  return {id: div.id, left: r.left, right: r.right, overlap};
})"""


@pytest.fixture
def seeded(server_url, api_client, make_user, api_token):
    return seeded_once(server_url, api_client, make_user, api_token)


def _page(page, test_output, topic: str, look, *controls: str) -> None:
    fits(page, topic)
    on_screen(page, *controls)
    assert page.evaluate(PAGE_SMALL) == [], topic
    charts = page.evaluate(CHARTS)
    inner = page.evaluate("window.innerWidth")
    assert all(c["left"] >= 0 and c["right"] <= inner for c in charts), (topic, charts)
    assert not any(c["overlap"] for c in charts), (topic, charts)
    page.evaluate("window.scrollTo(0, 0)")
    shoot(page, test_output, topic, look)


@pytest.mark.parametrize("look", LOOKS)
def test_phone_review_dashboard_session_report_and_offline(new_context, seeded, test_output, look):
    ctx = phone(new_context, look)
    page = ctx.new_page()
    sign_in(page, "/review/index.html", seeded.supervisor)
    if look.night:
        page.tap("#night-toggle")
        page.wait_for_selector("html.night #night-toggle[aria-pressed='true']")
    _page(page, test_output, "review-dashboard", look, "#night-toggle", "#expiry-table",
          f"#pick-instrument button[data-id='{seeded.instrument_id}']")
    page.tap(f"#pick-instrument button[data-id='{seeded.instrument_id}']")
    page.wait_for_selector("body[data-ready='1'] #verdict")
    page.wait_for_selector(".js-plotly-plot")
    _page(page, test_output, "review-history", look, "#verdict",
          f"#chart-pointing-{seeded.instrument_id}-arc_delta")

    # session pages: the arc night (charts, sightings, audit) and an equal-altitude calibration
    sign_in(page, f"/review/session.html?id={seeded.arc_sessions[0]}", seeded.supervisor)
    page.wait_for_selector(".js-plotly-plot")
    page.wait_for_selector("#audit-table")
    assert page.locator("#sightings-table tr.excluded").count() == 1
    _page(page, test_output, "review-session-arc", look, "#chart-arc-az", "#export-json", "#res-delta")
    sign_in(page, f"/review/session.html?id={seeded.ea_sessions[0]}", seeded.supervisor)
    page.wait_for_selector("#chart-ea-stars .main-svg")
    _page(page, test_output, "review-session-equal-altitude", look, "#chart-ea-stars", "#checks-table")
    # a session waiting for review (one no test decides): the decision form, within reach
    sign_in(page, f"/review/session.html?id={seeded.pending_sessions[1]}", seeded.supervisor)
    page.wait_for_selector(".js-plotly-plot")
    page.wait_for_selector("#decision #approve:enabled")
    _page(page, test_output, "review-session-pending", look, "#decision", "#approve")

    sign_in(page, f"/review/report.html?session={seeded.ea_sessions[2]}", seeded.supervisor)
    page.wait_for_selector("#chart-ea-stars .main-svg")
    _page(page, test_output, "review-report", look)

    # offline after one visit: the session page opens from the service worker, charts and all
    wait_js(page, "navigator.serviceWorker.controller !== null")
    wait_js(page, "caches.match('/vendor/plotly-basic.min.js').then(Boolean)")
    sign_in(page, f"/review/session.html?id={seeded.arc_sessions[0]}", seeded.supervisor)
    ctx.set_offline(True)
    page.reload()
    page.wait_for_selector("body[data-ready='1']")
    page.wait_for_selector(".js-plotly-plot")
    _page(page, test_output, "review-session-offline", look, "#chart-arc-az")
    ctx.set_offline(False)


@pytest.mark.parametrize("look", LOOKS)
def test_phone_admin_every_section_with_its_form_open(new_context, api_client, test_output, look):
    api_client.post("/api/v1/sites", json={"name": f"Phone site {look}", "latitude_deg": 40.0,
                                           "longitude_deg": 116.3, "notes": "a long note " * 8})
    page = phone(new_context, look).new_page()
    open_admin(page, "instruments", ADMIN)
    if look.night:  # the field app's and review pages' switch, kept in localStorage
        page.evaluate("localStorage.setItem('starcal.night', '1')")
        page.reload()
        page.wait_for_selector("html.night body[data-ready='1']")
    expected_lang = "zh-CN" if look.lang == "zh-CN" else "en"
    assert page.evaluate("document.documentElement.lang") == expected_lang
    for section, key in SECTIONS:
        go(page, section)
        page.tap(f"#new-{key}")
        page.wait_for_selector(f"#form-{key}")
        _page(page, test_output, f"admin-{section}", look, f"#admin-nav a[data-section='{section}']",
              f"#save-{key}")
