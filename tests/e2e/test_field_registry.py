"""Registered sites, base points and instruments picked on the tablet's session set-up: the
session is created with their ids (no inline site), the lists work offline from the kept copy,
and the review pages show the site by its name, in the session facts and in the Site filter."""

from __future__ import annotations

import uuid

import pytest
from e2e_support import wait_js
from field_ui import METEO, TRUE_SITE, login, register_site, reload_offline
from review_seed import sign_in

pytestmark = pytest.mark.browser


@pytest.fixture
def register(api_client):
    """A site, a base point on it, a base point elsewhere and an instrument, uniquely named."""
    tag = uuid.uuid4().hex[:6]
    site, bp, inst = register_site(api_client, f"Xinglong {tag}", tag)
    other = api_client.post("/api/v1/sites", json={
        "name": f"Elsewhere {tag}", "latitude_deg": 30.5, "longitude_deg": 114.3}).json()
    far = api_client.post("/api/v1/base-points", json={
        "name": f"Pillar Z {tag}", "site_id": other["id"], "latitude_deg": 30.5,
        "longitude_deg": 114.3}).json()
    for row in (other, far):
        assert "id" in row, row
    return {"site": site, "bp": bp, "far": far, "inst": inst}


def options(page, sel: str) -> list[str]:
    return page.eval_on_selector_all(f"{sel} option", "els => els.map((e) => e.value)")


def test_session_from_a_registered_site_is_named_on_the_review_pages(new_context, make_user, api_client,
                                                                     register, test_output):
    user = make_user("observer")
    ctx = new_context()
    page = ctx.new_page()
    login(page, *user)
    site, bp, far, inst = register["site"], register["bp"], register["far"], register["inst"]
    page.wait_for_selector(f"#setup-site option[value='{site['id']}']", state="attached")

    # offline after one visit: the kept lists fill the pickers
    reload_offline(ctx, page)
    assert str(site["id"]) in options(page, "#setup-site")
    assert str(inst["id"]) in options(page, "#setup-instrument")
    ctx.set_offline(False)
    page.wait_for_selector("#net-status[data-online=true]")

    # picking the site fills and locks its coordinates; only its base points are offered
    page.select_option("#setup-method", "arc_length")
    page.select_option("#setup-site", str(site["id"]))
    assert page.input_value("#setup-lat") == "40°00′00.00″"
    assert page.input_value("#setup-lon") == "116°18′00.00″"
    assert page.get_attribute("#setup-lat", "readonly") is not None
    assert site["name"] in page.inner_text("#site-source")
    bps = options(page, "#setup-base-point")
    assert str(bp["id"]) in bps and str(far["id"]) not in bps
    page.select_option("#setup-base-point", str(bp["id"]))
    page.select_option("#setup-instrument", str(inst["id"]))
    page.screenshot(path=str(test_output / "field-setup-registered-site.png"), full_page=True)
    page.fill("#meteo-t", f"{METEO.temperature_c:g}")
    page.click("#setup-start")
    page.wait_for_selector("#view-plan:not([hidden])")
    sid = int(page.evaluate("window.starcalField.state.session.id"))
    stored = api_client.get(f"/api/v1/sessions/{sid}").json()
    ids = (stored["site_id"], stored["base_point_id"], stored["instrument_id"])
    assert ids == (site["id"], bp["id"], inst["id"])
    assert stored["site"] is None  # by its id, not an "(inline)" copy
    assert page.evaluate("window.starcalField.state.session.site.latitude_deg") == TRUE_SITE.latitude_deg

    # "not registered" unlocks the coordinates again
    page.click("#tabs button[data-view=setup]")
    page.select_option("#setup-site", "")
    assert page.get_attribute("#setup-lat", "readonly") is None
    assert page.inner_text("#site-source") == ""

    # a typed-site session, then the registered one opened again from the Sessions list: it
    # plans with the registered site's coordinates (the server sends only its id)
    page.click("#setup-start")
    page.wait_for_selector("#view-plan:not([hidden])")
    assert page.evaluate("window.starcalField.state.session.id") != sid
    page.click("#tabs button[data-view=sessions]")
    page.click(f".open-session[data-session-id='{sid}']")
    wait_js(page, f"window.starcalField.state.session.id === {sid}")
    got = page.evaluate("window.starcalField.state.session.site")
    assert (got["latitude_deg"], got["longitude_deg"], got["height_m"]) == (
        TRUE_SITE.latitude_deg, TRUE_SITE.longitude_deg, TRUE_SITE.height_m)

    # the review pages name the site: the session facts and the dashboard's Site filter
    sign_in(page, f"/review/session.html?id={sid}", user)
    assert site["name"] in page.inner_text("#fact-site")
    sign_in(page, "/review/", user)
    names = page.eval_on_selector_all("#site_id option", "els => els.map((e) => e.textContent)")
    assert site["name"] in names
