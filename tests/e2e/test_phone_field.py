"""The field app on a phone (390×844, touch), in English by day and in 简体中文 at night: issue 13's
points as a crew meets them on a phone — session start, its own plan and target list, a
sighting by Mark → azimuth → Enter → elevation → Enter, where to point now, the wrong-star
question, the compensated drift guard, Submit / returned with the comment / resubmit, the
phone's session list, the equal-altitude clock and countdowns, registered site and instrument
pickers offline; the one-row header with its ☰ menu (language, night mode, review, sign out),
and Mark, both readings and Save on the first screen, page at the top, for either method. Each
screen fits the width (nothing sideways), its controls are on screen and ≥ 44 px, and is kept
as test-output/phone/field-<topic>-<lang>-<day|night>.png (night: no pixel near white, measured
from the screenshot)."""

from __future__ import annotations

import uuid
from datetime import UTC, datetime, timedelta

import httpx
import pytest
from e2e_support import wait_js
from field_ui import (
    METEO,
    TRUE_SITE,
    Instrument,
    compute_plan,
    dms,
    enter_sighting,
    login,
    open_observe,
    register_site,
    reload_offline,
    saves,
)
from phone_ui import FIELD_SMALL, LOOKS, PHONE, fits, on_screen, phone, shoot
from test_field_ea_crossings import kinds, sight
from test_field_registry import options

pytestmark = pytest.mark.browser

COMMENT = "Polaris sightings too few: add one more pair, then submit again. 北极星照准次数不足。"


def _ready(page, look, test_output) -> None:
    """Signed in: the header is one row, language, night mode, review and sign-out folded behind
    its ☰ menu; night mode switched on there when the look asks for it."""
    assert page.is_hidden("#night")
    page.tap("#menu-toggle")
    page.wait_for_selector("#topbar.menu-open #night")
    assert page.get_attribute("#menu-toggle", "aria-expanded") == "true"
    if look.night:
        page.tap("#night")
        page.wait_for_selector("html.night body.night")
    fits(page, "menu")
    on_screen(page, "#menu-toggle", "#lang", "#night", "#review-link", "#logout")
    shoot(page, test_output, "field-menu", look, full_page=False)
    page.tap("#menu-toggle")  # a second touch folds it away
    page.wait_for_selector("#night", state="hidden")
    assert page.get_attribute("#menu-toggle", "aria-expanded") == "false"
    page.tap("#menu-toggle")  # and so does Escape
    page.wait_for_selector("#topbar.menu-open #lang")
    page.keyboard.press("Escape")
    page.wait_for_selector("#lang", state="hidden")


def _view(page, view: str) -> None:
    page.tap(f"#tabs button[data-view={view}]")
    page.wait_for_selector(f"#view-{view}:not([hidden])")


def _screen(page, test_output, topic: str, look, *controls: str) -> None:
    """The phone checks of one screen: fits, its controls reachable, touch targets, screenshot."""
    fits(page, topic)
    on_screen(page, *controls)
    assert page.evaluate(FIELD_SMALL) == [], topic
    page.evaluate("window.scrollTo(0, 0)")  # the page as it opens (the header at the top)
    shoot(page, test_output, f"field-{topic}", look)


#: header and tab texts cut short (an ellipsis or a clamped line): none may be, in either language
CLIPPED = """() => [...document.querySelectorAll("#topbar *, #tabs button")].filter((el) => {
  const r = el.getBoundingClientRect();
  if (r.width === 0 || r.height === 0 || !el.textContent.trim()) return false;
  if (getComputedStyle(el).clipPath !== "none") return false;  // visually hidden on purpose (the title)
  return el.scrollWidth > el.clientWidth + 1 || el.scrollHeight > el.clientHeight + 1;
}).map((el) => `${el.id || el.tagName}: ${el.textContent.trim()}`)"""


def _first_screen(page, *controls: str) -> None:
    """Scrolled to the top, ``controls`` lie wholly on the first screen: no scrolling to reach them;
    the header is one row and none of its texts (nor a tab's) is cut short."""
    page.evaluate("window.scrollTo(0, 0)")
    bottoms = page.evaluate(
        "(sels) => sels.map((s) => document.querySelector(s).getBoundingClientRect().bottom)", list(controls))
    header = page.evaluate("document.querySelector('#topbar').getBoundingClientRect().height")
    shown = dict(zip(controls, bottoms, strict=True))
    print("phone first screen, header", header, "px, bottoms (px):", shown)
    assert max(bottoms) <= PHONE["height"], shown
    assert header <= 60, f"the header is {header} px high: more than one row"
    assert page.evaluate(CLIPPED) == []


def _start(page, method: str) -> None:
    _view(page, "setup")
    page.select_option("#setup-method", method)
    page.fill("#setup-instrument-text", "TS-30 #4711")
    page.fill("#setup-lat", dms(TRUE_SITE.latitude_deg))
    page.fill("#setup-lon", f"{TRUE_SITE.longitude_deg:.6f}")
    page.fill("#setup-height", f"{TRUE_SITE.height_m:.0f}")
    page.tap("#setup-start")


def _submit(page) -> None:
    page.tap("#submit-session")
    page.wait_for_selector("#reduce-submit:not([hidden])")


@pytest.mark.parametrize("look", LOOKS)
def test_phone_arc_night_from_setup_to_resubmit(new_context, make_user, api_token, server_url, test_output,
                                                look):
    observer, password = make_user("observer")
    supervisor = make_user("supervisor")
    page = phone(new_context, look).new_page()
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    login(page, observer, password)
    _ready(page, look, test_output)
    _view(page, "setup")
    page.select_option("#setup-method", "arc_length")
    _screen(page, test_output, "setup", look, "#setup-method", "#setup-arc-mode", "#setup-lat",
            "#setup-start")

    # session start, its own plan and target list
    _start(page, "arc_length")
    page.wait_for_selector("#view-plan:not([hidden])")
    sid = int(page.evaluate("window.starcalField.state.session.id"))
    plan = compute_plan(page, **{"#plan-n": 6})
    assert plan["session_key"] == page.evaluate("window.starcalField.state.session.key")
    _screen(page, test_output, "plan", look, "#plan-compute", "#view-plan .scroll")

    # where to point now: the place at this instant, live, with Mark and both readings on screen
    open_observe(page)
    targets = page.evaluate("[...document.querySelectorAll('#targets option')].map(o => o.value)")
    assert {s["target"] for s in plan["sequence"]} <= set(targets)
    page.wait_for_selector("#next-where[data-mode=true]")
    utc = page.get_attribute("#next-where", "data-utc")
    wait_js(page, f"document.querySelector('#next-where').dataset.utc !== '{utc}'")
    _first_screen(page, "#next-target", "#next-where", "#pair-timer", "#mark", "#obs-az", "#obs-el",
                  "#save-sighting")
    _screen(page, test_output, "observe-point-now", look, "#next-target", "#next-where", "#pair-timer",
            "#mark", "#obs-az", "#obs-el", "#save-sighting")

    # a sighting in three touches: Mark → azimuth → Enter → elevation → Enter
    inst = Instrument(ia_arcsec=30.0 * 3600.0, ie_arcsec=0.0, noise_arcsec=1.0, seed=41)
    target = page.input_value("#obs-target")
    page.tap("#mark")
    assert page.evaluate("document.activeElement.id") == "obs-az"
    # marked: the time line under Mark pushes nothing needed off the first screen
    _first_screen(page, "#mark", "#marked-utc", "#obs-az", "#obs-el", "#save-sighting")
    az, el = inst.read(target, page.get_attribute("#marked-utc", "data-utc"))
    page.keyboard.type(f"{az:.6f}")
    page.keyboard.press("Enter")
    assert page.evaluate("document.activeElement.id") == "obs-el"
    page.keyboard.type(dms(el))
    before = saves(page)
    page.keyboard.press("Enter")
    wait_js(page, f"Number(document.body.dataset.saves || 0) > {before}")
    # after Polaris: the hint is the encoder reading to aim at
    page.wait_for_selector("#next-where[data-mode=encoder]")

    # wrong star, at once: named, one touch corrects it
    typed, actual = plan["sequence"][1]["target"], plan["sequence"][3]["target"]
    assert typed != actual
    enter_sighting(page, inst, target=typed, reading_of=actual)
    page.wait_for_selector("#wrong-star:not([hidden])")
    assert page.get_attribute("#wrong-star", "data-fits") == actual
    assert actual in page.inner_text("#wrong-star-text")
    _screen(page, test_output, "wrong-star", look, "#wrong-star-text", "#wrong-star-fix", "#wrong-star-keep")
    wait_js(page, "document.querySelector('#unsynced').dataset.count === '0'")
    page.tap("#wrong-star-fix")
    page.wait_for_selector("#wrong-star", state="hidden")

    # compensated mode: the pair timer holds the drift guard, not the classic tolerance
    enter_sighting(page, inst)  # Polaris
    page.wait_for_selector("#pair-timer[data-mode=compensated][data-limit='324']")
    assert "324" in page.inner_text("#pair-timer")
    _screen(page, test_output, "drift-guard", look, "#pair-timer", "#mark", "#save-sighting")
    enter_sighting(page, inst)
    wait_js(page, "document.querySelectorAll('#pairs-table tbody tr').length === 2")

    # Submit: the last check offers to reduce first
    wait_js(page, "document.querySelector('#unsynced').dataset.count === '0'")
    _view(page, "results")
    page.wait_for_selector("#submit-box:not([hidden])")
    _submit(page)
    _screen(page, test_output, "submit-check", look, "#submit-check", "#reduce-submit")
    page.tap("#reduce-submit")
    page.wait_for_selector("#session-status[data-status=submitted]")

    # returned by the supervisor: the phone's session list shows it with the comment
    sup_h = {"Authorization": f"Bearer {api_token(*supervisor)}"}
    r = httpx.post(f"{server_url}/api/v1/review/sessions/{sid}/decision",
                   json={"decision": "return", "comment": COMMENT}, headers=sup_h)
    assert r.status_code == 200, r.text
    _view(page, "sessions")
    row = page.locator(f"#sessions-table tr:has(button[data-session-id='{sid}'])")
    row.locator("[data-status=returned]").wait_for()
    assert COMMENT in row.inner_text()
    # the comment reads on the phone as it is: wrapped within the screen, no sideways scroll
    comment = row.locator("td", has_text=COMMENT[:20])
    box = comment.bounding_box()
    assert box["x"] >= 0 and box["x"] + box["width"] <= PHONE["width"], box
    assert page.eval_on_selector("#view-sessions .scroll", "e => e.scrollWidth <= e.clientWidth")
    _screen(page, test_output, "sessions-returned", look, "#sessions-refresh",
            f"#sessions-table button[data-session-id='{sid}']")
    row.locator("button.open-session").tap()
    page.wait_for_selector("#view-results:not([hidden]) #review-comment:not([hidden])")
    assert COMMENT in page.inner_text("#review-comment")
    _screen(page, test_output, "results-returned", look, "#review-comment", "#submit-session")

    # fix (one more pair) and submit again
    open_observe(page)
    for _ in range(2):
        enter_sighting(page, inst)
    wait_js(page, "document.querySelector('#unsynced').dataset.count === '0'")
    _view(page, "results")
    assert page.get_attribute("#session-status", "data-status") == "returned"
    _submit(page)
    page.tap("#reduce-submit")
    page.wait_for_selector("#session-status[data-status=submitted]")
    obs_h = {"Authorization": f"Bearer {api_token(observer, password)}"}
    body = httpx.get(f"{server_url}/api/v1/sessions/{sid}", headers=obs_h).json()
    assert body["status"] == "submitted" and body["n_sightings"] == 7
    _screen(page, test_output, "resubmitted", look, "#withdraw-session")
    assert errors == []


@pytest.mark.parametrize("look", LOOKS)
def test_phone_equal_altitude_clock_countdowns_and_reading_check(new_context, test_output, look):
    page = phone(new_context, look).new_page()
    login(page)
    _ready(page, look, test_output)
    _start(page, "equal_altitude")
    page.wait_for_selector("#view-plan:not([hidden])")
    # a plan that started half an hour ago: stars already crossed and stars still to come
    page.fill("#plan-start", (datetime.now(UTC) - timedelta(minutes=30)).strftime("%Y-%m-%dT%H:%M:%SZ"))
    page.fill("#plan-alt", "45")
    page.tap("#plan-compute")
    page.wait_for_selector("#plan-table tbody tr")
    page.wait_for_selector("#ea-timeline circle")
    plan = page.evaluate("window.starcalField.state.plan")
    _screen(page, test_output, "plan-equal-altitude", look, "#plan-timeline", "#view-plan .scroll")

    open_observe(page)
    page.wait_for_selector(f"#ea-crossings li >> nth={len(plan['stars']) - 1}")
    shown = page.get_attribute("#ea-utc", "data-ms")
    wait_js(page, f"document.querySelector('#ea-utc').dataset.ms !== '{shown}'")  # the clock runs
    rows = page.eval_on_selector_all("#ea-crossings li", "els => els.map((e) => e.dataset.target)")
    assert rows == [s["target"] for s in sorted(plan["stars"], key=lambda s: s["crossing_utc"])]
    crossed = page.eval_on_selector_all("#ea-crossings li.crossed", "els => els.map((e) => e.dataset.target)")
    assert crossed and page.locator("#ea-crossings li.upcoming").count() == 1
    _first_screen(page, "#next-target", "#next-where", "#ea-utc", "#ea-countdown", "#mark", "#obs-az",
                  "#obs-el", "#save-sighting")
    _screen(page, test_output, "equal-altitude-clock", look, "#ea-utc", "#ea-countdown", "#mark",
            "#save-sighting")

    # a reading far from the group's altitude is questioned at once
    past = next(s for s in plan["stars"] if s["target"] == crossed[-1])
    sight(page, past["target"], past["azimuth_deg"], 47.0)
    assert kinds(page) == ["altitude"]
    # the question above Mark: the next sighting's controls are still on the first screen
    _first_screen(page, "#ea-reading-check", "#ea-utc", "#mark", "#obs-az", "#obs-el", "#save-sighting")
    page.locator("#ea-crossings li.upcoming").scroll_into_view_if_needed()
    _screen(page, test_output, "equal-altitude-check", look, "#ea-reading-check", "#ea-crossings li.upcoming")


@pytest.fixture
def registered(api_client):
    """A registered site with a long name, a base point on it and an instrument."""
    tag = uuid.uuid4().hex[:6]
    return register_site(api_client, f"Xinglong Observatory northern pillar field {tag}", tag)


@pytest.mark.parametrize("look", LOOKS)
def test_phone_registered_pickers_offline_and_the_session_syncs_by_id(new_context, make_user, api_client,
                                                                      registered, test_output, look):
    site, bp, inst = registered
    ctx = phone(new_context, look)
    page = ctx.new_page()
    login(page, *make_user("observer"))
    _ready(page, look, test_output)
    page.wait_for_selector(f"#setup-site option[value='{site['id']}']", state="attached")
    # offline after one visit: the app and the kept lists open without the network
    reload_offline(ctx, page)
    if look.night:
        page.wait_for_selector("html.night body.night")  # kept across the reload
    page.select_option("#setup-method", "arc_length")
    page.select_option("#setup-site", str(site["id"]))
    assert page.get_attribute("#setup-lat", "readonly") is not None
    assert site["name"] in page.inner_text("#site-source")
    assert str(bp["id"]) in options(page, "#setup-base-point")
    page.select_option("#setup-base-point", str(bp["id"]))
    page.select_option("#setup-instrument", str(inst["id"]))
    page.fill("#meteo-t", f"{METEO.temperature_c:g}")
    _screen(page, test_output, "setup-registered-offline", look, "#net-status", "#setup-site",
            "#setup-base-point", "#setup-instrument", "#site-source", "#setup-start")

    # started offline; back online it is created with the registered ids
    page.tap("#setup-start")
    page.wait_for_selector("#view-observe:not([hidden])")
    assert page.evaluate("window.starcalField.state.session.id") is None
    _screen(page, test_output, "observe-offline", look, "#net-status", "#mark", "#save-sighting")
    ctx.set_offline(False)
    page.tap("#unsynced")
    wait_js(page, "window.starcalField.state.session.id !== null")
    new_id = page.evaluate("window.starcalField.state.session.id")
    stored = api_client.get(f"/api/v1/sessions/{new_id}").json()
    assert (stored["site_id"], stored["base_point_id"], stored["instrument_id"]) == (
        site["id"], bp["id"], inst["id"])
