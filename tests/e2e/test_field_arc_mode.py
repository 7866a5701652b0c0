"""The tablet's arc-length mode control (set-up): classic or compensated, kept in the session's
options (also for a session started offline), shown in both languages, and the server's
reduction of the session is made in the chosen mode (equal to a fresh reduction of the same
sightings with that mode, and different from the other mode's)."""

from __future__ import annotations

import math

import pytest
from e2e_support import wait_js
from field_ui import TRUE_SITE, Instrument, compute_plan, enter_sighting, login, open_observe, start_session
from playwright.sync_api import expect

pytestmark = pytest.mark.browser


def _fresh(api_client, stored: list[dict], mode: str) -> dict:
    doc = {"format": "starcal-observations/1", "method": "arc_length",
           "site": {"latitude_deg": TRUE_SITE.latitude_deg, "longitude_deg": TRUE_SITE.longitude_deg,
                    "height_m": TRUE_SITE.height_m, "approximate": True},
           "options": {"mode": mode}, "sightings": [row["raw"] for row in stored]}
    r = api_client.post("/api/v1/reductions", json=doc)
    assert r.status_code == 200, r.text
    return r.json()


def test_classic_mode_chosen_on_the_tablet_is_the_reductions_mode(new_context, api_client, test_output):
    page = new_context().new_page()
    login(page)
    page.click("#tabs button[data-view=setup]")
    page.select_option("#setup-method", "arc_length")
    mode = page.locator("#setup-arc-mode")
    expect(mode).to_be_visible()
    assert mode.input_value() == "compensated"  # the default, as the server's
    page.select_option("#setup-method", "equal_altitude")
    expect(mode).to_be_hidden()  # an arc-length choice only
    page.select_option("#setup-method", "arc_length")
    page.select_option("#setup-arc-mode", "classic")
    page.screenshot(path=str(test_output / "field-setup-arc-mode.png"), full_page=True)
    sid = start_session(page, "arc_length")
    assert api_client.get(f"/api/v1/sessions/{sid}").json()["options"]["mode"] == "classic"
    page.click("#tabs button[data-view=setup]")
    expect(page.locator("#current-session")).to_contain_text("classic")
    page.select_option("#lang", "zh-CN")
    expect(page.locator("#current-session")).to_contain_text("经典模式")
    classic_zh = page.locator("#setup-arc-mode option[value=classic]")
    expect(classic_zh).to_have_text("经典模式：各星容许时间内的不计时配对")
    page.select_option("#lang", "en")

    page.click("#tabs button[data-view=plan]")
    compute_plan(page)
    open_observe(page)
    instrument = Instrument(ia_arcsec=40.0, ie_arcsec=0.0, noise_arcsec=1.0, seed=41)
    for _ in range(5):  # P S P S P, each star within its classic tolerance of a Polaris reading
        enter_sighting(page, instrument, face="L")
    page.wait_for_selector("#unsynced[data-count='0']", timeout=30_000)
    page.click("#tabs button[data-view=results]")
    page.click("#reduce")
    page.wait_for_selector("#result-delta")
    report = api_client.get(f"/api/v1/sessions/{sid}/reductions").json()[-1]["report"]
    assert report["mode"] == "classic"
    stored = api_client.get(f"/api/v1/sessions/{sid}/sightings").json()
    classic, compensated = _fresh(api_client, stored, "classic"), _fresh(api_client, stored, "compensated")
    assert classic["mode"] == "classic" and compensated["mode"] == "compensated"
    assert math.isclose(report["pointing_error_arcsec"], classic["pointing_error_arcsec"], abs_tol=1e-9)
    other = compensated["pointing_error_arcsec"]
    assert not math.isclose(report["pointing_error_arcsec"], other, abs_tol=1e-6)
    shown = float(page.get_attribute("#result-delta", "data-value"))
    assert math.isclose(shown, classic["pointing_error_arcsec"], abs_tol=1e-9)


def test_mode_of_a_session_started_offline_reaches_the_server(new_context, api_client):
    ctx = new_context()
    page = ctx.new_page()
    login(page)
    ctx.set_offline(True)
    page.wait_for_selector("#net-status[data-online=false]")
    page.select_option("#setup-method", "arc_length")
    page.select_option("#setup-arc-mode", "classic")
    page.fill("#setup-lat", "40 00 00")
    page.fill("#setup-lon", "116.3")
    page.fill("#setup-height", "50")
    page.click("#setup-start")
    page.wait_for_selector("#view-observe:not([hidden])")
    assert page.evaluate("window.starcalField.state.session.options") == {"mode": "classic"}
    instrument = Instrument(seed=42)
    enter_sighting(page, instrument)
    enter_sighting(page, instrument, target="Kochab")
    enter_sighting(page, instrument)
    ctx.set_offline(False)
    page.wait_for_selector("#unsynced[data-count='0']", timeout=30_000)
    wait_js(page, "window.starcalField.state.session.id !== null")
    sid = page.evaluate("window.starcalField.state.session.id")
    assert api_client.get(f"/api/v1/sessions/{sid}").json()["options"]["mode"] == "classic"
    r = api_client.post(f"/api/v1/sessions/{sid}/reduce", json={"options": {}})
    assert r.status_code in (200, 201), r.text
    assert r.json()["report"]["mode"] == "classic"
