"""A sighting in three touches: at 1024×768 Mark, both readings and Save are on the screen
without scrolling; Mark → azimuth → Enter → elevation → Enter saves (DMS still accepted on a
decimal keypad); a second Mark soon after asks before replacing the first; the phone layout
has no sideways overflow; the screen is kept on while observing; the sign-in shows that it is
busy; the connection badge says when the server, not the network, is down."""

from __future__ import annotations

import pytest
from e2e_support import LANDSCAPE, wait_js
from field_ui import Instrument, compute_plan, dms, enter_sighting, login, open_observe, saves, start_session

pytestmark = pytest.mark.browser
PHONE = {"width": 390, "height": 844}

BOTTOMS = """() => Object.fromEntries(["#topbar", "#mark", "#obs-az", "#obs-el", "#save-sighting"].map(
  (s) => [s, document.querySelector(s).getBoundingClientRect().bottom]))"""

OVERFLOW = """() => ({width: document.documentElement.scrollWidth,
  wide: [...document.querySelectorAll("body *")].filter((el) => {
    const r = el.getBoundingClientRect();
    return r.width > 0 && r.right > window.innerWidth + 1 && !el.closest(".scroll");
  }).map((el) => el.id || el.className || el.tagName).slice(0, 8)})"""

FAKE_WAKE_LOCK = """
window.__wake = [];
Object.defineProperty(navigator, "wakeLock", { configurable: true, value: {
  request: async (type) => {
    window.__wake.push("request:" + type);
    const sentinel = new EventTarget();
    sentinel.release = async () => {
      window.__wake.push("release");
      sentinel.dispatchEvent(new Event("release"));
    };
    return sentinel;
  } } });
"""


def test_three_touches_on_a_landscape_tablet_without_scrolling(new_context, api_client, test_output):
    ctx = new_context(viewport=LANDSCAPE)
    ctx.add_init_script(FAKE_WAKE_LOCK)
    page = ctx.new_page()
    login(page)
    sid = start_session(page, "arc_length")
    compute_plan(page)
    open_observe(page)
    # the screen is kept on while observing, and let go elsewhere
    page.wait_for_selector("body[data-wake-lock=held]")
    page.click("#tabs button[data-view=plan]")
    page.wait_for_selector("body[data-wake-lock=released]")
    open_observe(page)
    page.wait_for_selector("body[data-wake-lock=held]")
    assert page.evaluate("window.__wake") == ["request:screen", "release", "request:screen"]

    inst = Instrument(seed=21)
    enter_sighting(page, inst)  # the save banner is up now, as on a real night
    wait_js(page, "document.querySelector('#obs-target').value.trim() !== ''")
    assert page.evaluate("window.scrollY") == 0
    bottoms = page.evaluate(BOTTOMS)
    print("landscape 1024x768 bottoms (px):", bottoms)
    assert bottoms["#topbar"] <= 60, "the header must be one row"
    assert max(bottoms.values()) <= LANDSCAPE["height"], bottoms
    page.screenshot(path=str(test_output / "field-observe-three-touches-landscape.png"))

    # Mark → the azimuth is focused → Enter → the elevation → Enter saves
    assert page.get_attribute("#obs-az", "inputmode") == "decimal"
    assert page.get_attribute("#obs-el", "inputmode") == "decimal"
    target = page.input_value("#obs-target")
    page.click("#mark")
    assert page.evaluate("document.activeElement.id") == "obs-az"
    utc = page.get_attribute("#marked-utc", "data-utc")
    az, el = inst.read(target, utc)
    page.keyboard.type(f"{az:.6f}")
    page.keyboard.press("Enter")
    assert page.evaluate("document.activeElement.id") == "obs-el"
    page.keyboard.type(dms(el))  # DMS still reads on the decimal keypad's field
    before = saves(page)
    page.keyboard.press("Enter")
    wait_js(page, f"Number(document.body.dataset.saves || 0) > {before}")
    page.wait_for_selector("#unsynced[data-count='0']")
    stored = api_client.get(f"/api/v1/sessions/{sid}/sightings").json()
    assert [s["raw"]["utc"] for s in stored][-1] == utc
    assert abs(stored[-1]["elevation_deg"] - el) < 0.5 / 3600 and abs(stored[-1]["azimuth_deg"] - az) < 1e-6

    # a second Mark within a few seconds asks first; keeping leaves the first instant
    page.click("#mark")
    first = page.get_attribute("#marked-utc", "data-utc")
    page.click("#mark")
    page.wait_for_selector("#remark-confirm:not([hidden])")
    page.click("#remark-keep")
    assert page.is_hidden("#remark-confirm")
    assert page.get_attribute("#marked-utc", "data-utc") == first
    page.click("#mark")
    page.wait_for_selector("#remark-confirm:not([hidden])")
    page.click("#remark-replace")
    second = page.get_attribute("#marked-utc", "data-utc")
    assert second > first and page.is_hidden("#remark-confirm")


def test_phone_layout_has_no_sideways_overflow(new_context, test_output):
    page = new_context(viewport=PHONE, is_mobile=True, has_touch=True).new_page()
    login(page)
    start_session(page, "arc_length")
    compute_plan(page)
    open_observe(page)
    enter_sighting(page, Instrument(seed=22))
    widths = {}
    for view in ("observe", "plan", "setup", "results", "sessions"):
        page.click(f"#tabs button[data-view={view}]")
        page.wait_for_selector(f"#view-{view}:not([hidden])")
        got = page.evaluate(OVERFLOW)
        widths[view] = got["width"]
        assert got["width"] <= PHONE["width"] and got["wide"] == [], (view, got)
        page.screenshot(path=str(test_output / f"field-phone-{view}.png"))
    print("phone 390x844 document widths (px):", widths)


def test_sign_in_is_busy_and_the_badge_tells_a_down_server_from_a_lost_network(new_context):
    ctx = new_context()
    page = ctx.new_page()
    page.goto("/")
    page.wait_for_selector("body[data-ready=true]")
    page.wait_for_selector("#net-status[data-state=online]")
    held = []
    page.route("**/api/v1/auth/token", lambda route: held.append(route))
    page.fill("#login-username", "admin")
    page.fill("#login-password", "e2e-admin-password-1")
    page.click("#login-submit")
    page.wait_for_selector("#login-submit[aria-busy=true]:disabled")
    assert page.inner_text("#login-submit") == "Signing in…"
    while not held:  # the held request reaches the handler as playwright's events are read
        page.evaluate("0")
    held[0].continue_()
    page.wait_for_selector("#view-setup:not([hidden])")
    assert page.get_attribute("#login-submit", "aria-busy") is None

    # the network is up but the server does not answer: not "online"
    page.route("**/api/v1/**", lambda route: route.abort())
    page.click("#unsynced")
    page.wait_for_selector("#net-status[data-state=server-down]")
    assert page.inner_text("#net-status") == "server unreachable"
    ctx.set_offline(True)
    page.wait_for_selector("#net-status[data-state=offline]")
    page.unroute("**/api/v1/**")
    ctx.set_offline(False)
    page.wait_for_selector("#net-status[data-state=online]")
