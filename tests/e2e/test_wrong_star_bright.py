"""Wrong star, at once — a bright star the plan does not hold: offline (after a reload from the
service worker), a reading made on a bright non-planned star (ERFA's place, through a circle
oriented 30° off north) is named as that star from the plan's bright-star table; one touch
changes the target on the tablet, and the pair at once shows a provisional residual from the
bright-star table, marked coarse (the star is not a planned target) and left out of the
provisional Δ; after the sync the server stores the sighting under that star's name, at the same
instant and reading, and its reduction of it is within the coarse bound of what the tablet showed."""

from __future__ import annotations

import numpy as np
import pytest
from astropy.time import Time, TimeDelta
from e2e_support import wait_js
from field_ui import (
    TRUE_SITE,
    Instrument,
    compute_plan,
    enter_sighting,
    login,
    open_observe,
    start_session,
    unsynced,
)
from playwright.sync_api import expect
from starcal.astro.places import observed_places
from starcal.astro.spherical import arc_rad
from starcal.astro.stars import default_catalog
from test_field_provisional import PROVISIONAL

pytestmark = pytest.mark.browser

COARSE_BOUND = "import('/js/arcmath.js').then((m) => m.COARSE_ARC_BOUND_ARCSEC)"
LOCAL_TARGETS = """async () => {
  const rows = await window.starcalField.outbox.listSightings(window.starcalField.state.session.key);
  return rows.map((r) => ({target: r.data.target, synced: r.synced, utc: r.data.utc}));
}"""


COARSE_FLAGS = """() => [...document.querySelectorAll('#pairs-table tbody tr .residual')].map(
  (el) => ({coarse: el.dataset.coarse ?? null}))"""


def bright_star_to_read(plan: dict) -> str:
    """The brightest star of the plan's bright table now between 20° and 70°, with no other
    table or planned star within 2° (ERFA places for the next ten minutes)."""
    table = plan["ephemeris"]["bright"]["stars"]
    hips = [s["hip"] for s in table] + [s["hip"] for s in plan["stars"]] + [plan["polaris"]["hip"]]
    cat = default_catalog()
    stars = cat.take(np.array([cat.index_of_hip(h) for h in hips]))
    now = Time.now()
    good = np.ones(len(table), dtype=bool)
    for dt_s in (0.0, 600.0):
        op = observed_places(stars, now + TimeDelta(np.full(len(hips), dt_s), format="sec"), TRUE_SITE)
        a, e = op.azimuth_rad, op.elevation_unrefracted_rad
        sep = np.degrees(arc_rad(a[:, None], e[:, None], a[None, :], e[None, :]))
        np.fill_diagonal(sep, 360.0)
        ok = (np.degrees(e) > 20.0) & (np.degrees(e) < 70.0) & (sep.min(axis=1) > 2.0)
        good &= ok[:len(table)]
    assert good.any(), "no isolated bright star in view: the table is empty or the sky is odd"
    return table[int(np.flatnonzero(good)[0])]["target"]  # the table is brightest first


def test_a_reading_of_a_bright_unplanned_star_is_named_and_changed_in_one_touch_offline(
        new_context, api_client, test_output):
    ctx = new_context()
    page = ctx.new_page()
    login(page)
    sid = start_session(page, "arc_length")
    plan = compute_plan(page, **{"#plan-n": 6})
    bright = bright_star_to_read(plan)
    planned = {s["target"] for s in plan["stars"]} | {"Polaris"}
    assert bright not in planned
    wait_js(page, "navigator.serviceWorker && navigator.serviceWorker.controller !== null")

    # offline from here, and the app reloaded from the service worker: the plan is the tablet's
    ctx.set_offline(True)
    page.reload()
    page.wait_for_selector("body[data-ready=true]")
    page.wait_for_selector("#net-status[data-online=false]")
    assert page.evaluate("window.starcalField.state.plan.ephemeris.bright.stars.length") == len(
        plan["ephemeris"]["bright"]["stars"])
    open_observe(page)
    inst = Instrument(ia_arcsec=30.0 * 3600.0, ie_arcsec=0.0, noise_arcsec=1.0, seed=13)
    enter_sighting(page, inst)  # Polaris orients the circle (30° off north)
    page.wait_for_selector("#next-target[data-role=star]")
    typed = plan["sequence"][1]["target"]
    assert page.is_hidden("#wrong-star")
    saved = enter_sighting(page, inst, target=typed, reading_of=bright)

    # named at once, from the bright table (not a planned star)
    page.wait_for_selector("#wrong-star:not([hidden])")
    assert page.get_attribute("#wrong-star", "data-fits") == bright
    assert page.get_attribute("#wrong-star", "data-fits-bright") == "true"
    text = page.inner_text("#wrong-star-text")
    assert typed in text and bright in text
    assert bright in page.inner_text("#wrong-star-fix")
    page.screenshot(path=str(test_output / "field-wrong-star-bright.png"))
    assert unsynced(page) == 2

    # one touch: the sighting still on the tablet takes the bright star's name (the box hides
    # once the outbox has been written)
    page.click("#wrong-star-fix")
    page.wait_for_selector("#wrong-star", state="hidden")
    local = page.evaluate(LOCAL_TARGETS)
    assert [r["target"] for r in local] == ["Polaris", bright]
    assert [r["utc"] for r in local][1] == saved["utc"]
    assert unsynced(page) == 2

    # the re-targeted pair's provisional residual, at once and offline, from the bright table
    bound = page.evaluate(COARSE_BOUND)
    page.wait_for_selector("#pairs-table .residual.provisional[data-coarse=true]")
    first = page.evaluate(PROVISIONAL)
    assert len(first) == 1 and first[0]["text"].startswith("≈*")
    assert f"±{bound}″" in first[0]["title"]
    expect(page.locator("#provisional-legend [data-coarse=true]")).to_contain_text(f"±{bound}″")
    # alone, it is the whole provisional summary, which says so
    assert page.get_attribute("#arc-summary", "data-coarse") == "true"
    # Polaris again (brackets it), then the typed planned star read right: a fine pair
    enter_sighting(page, inst)
    enter_sighting(page, inst, target=typed)
    assert page.is_hidden("#wrong-star")
    wait_js(page, "document.querySelectorAll("
                  "'#pairs-table .residual.provisional[data-provisional]').length === 2")
    offline = page.evaluate(PROVISIONAL)
    coarse = [r["coarse"] for r in page.evaluate(COARSE_FLAGS)]
    assert coarse == ["true", "false"]
    assert [r["pairing"] for r in offline] == ["bracketed", "preceding"]
    # Δ is the fine pair's alone: its residual is 0, the coarse one's is its d − K less that
    assert float(offline[1]["p"]) == pytest.approx(0.0, abs=1e-9)
    assert float(offline[0]["p"]) == pytest.approx(
        float(offline[0]["pdk"]) - float(offline[1]["pdk"]), abs=1e-9)
    assert page.get_attribute("#arc-summary", "data-coarse") == "false"
    assert "n = 1" in page.inner_text("#arc-summary")
    page.screenshot(path=str(test_output / "field-wrong-star-bright-provisional.png"), full_page=True)
    page.select_option("#lang", "zh-CN")  # the coarse mark in Chinese too
    expect(page.locator("#provisional-legend [data-coarse=true]")).to_contain_text(
        f"来自粗略亮星表（计划外的星）：±{bound}″")
    assert f"来自粗略亮星表（该星不在计划中）：±{bound}″" in page.evaluate(PROVISIONAL)[0]["title"]
    assert "1 对来自亮星表" in page.inner_text("#arc-summary")
    page.screenshot(path=str(test_output / "field-wrong-star-bright-provisional-zh.png"), full_page=True)
    page.select_option("#lang", "en")
    assert unsynced(page) == 4

    # back online: the server stores it once, under the right name, same instant and reading
    ctx.set_offline(False)
    page.wait_for_selector("#unsynced[data-count='0']", timeout=30_000)
    stored = api_client.get(f"/api/v1/sessions/{sid}/sightings").json()
    assert [s["target"] for s in stored] == ["Polaris", bright, "Polaris", typed]
    assert not any(s["excluded"] for s in stored)
    assert stored[1]["raw"]["utc"] == saved["utc"]
    assert stored[1]["azimuth_deg"] == pytest.approx(saved["azimuth_deg"], abs=1e-9)
    assert stored[1]["elevation_deg"] == pytest.approx(saved["elevation_deg"], abs=1e-9)

    # and its reduction (ERFA) of the same sightings: within the coarse bound of the tablet's
    wait_js(page, "document.querySelectorAll('#pairs-table .residual[data-value]').length === 2",
            timeout=30_000)
    online = page.evaluate(PROVISIONAL)
    assert [r["client_id"] for r in online] == [r["client_id"] for r in offline]
    dk_coarse = abs(float(offline[0]["pdk"]) - float(online[0]["dk"]))
    dk_fine = abs(float(offline[1]["pdk"]) - float(online[1]["dk"]))
    # the server's residual of the bright-star pair, on the tablet's basis (Δ of the fine pair)
    res_coarse = abs(float(offline[0]["p"]) - (float(online[0]["dk"]) - float(online[1]["dk"])))
    print(f"re-targeted bright star: tablet vs server d − K {dk_coarse:.2f}\" (coarse, bound {bound}\"), "
          f"residual {res_coarse:.2f}\"; planned star d − K {dk_fine:.3f}\"")
    assert dk_coarse <= bound and res_coarse <= bound
    assert dk_fine < 0.05
    page.screenshot(path=str(test_output / "field-wrong-star-bright-synced.png"), full_page=True)
