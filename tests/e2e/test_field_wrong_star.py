"""Wrong star, at once (arc length): a star reading that fits another planned star is
questioned right after it is saved, naming that star; one touch corrects it — the stored
sighting is excluded on the server with the reason and sent again under the right name, at the
same instant and reading — and the tablet's own results leave the wrong one out."""

from __future__ import annotations

import pytest
from e2e_support import wait_js
from field_ui import Instrument, compute_plan, enter_sighting, login, open_observe, start_session, unsynced

pytestmark = pytest.mark.browser


def test_a_reading_of_another_star_is_named_and_corrected_in_one_touch(new_context, api_client, test_output):
    page = new_context().new_page()
    login(page)
    sid = start_session(page, "arc_length")
    plan = compute_plan(page, **{"#plan-n": 6})
    open_observe(page)
    inst = Instrument(ia_arcsec=30.0 * 3600.0, ie_arcsec=0.0, noise_arcsec=1.0, seed=41)
    enter_sighting(page, inst)  # Polaris orients the circle (30° off north)
    page.wait_for_selector("#next-target[data-role=star]")
    typed, actual = plan["sequence"][1]["target"], plan["sequence"][3]["target"]
    assert typed != actual
    # nothing is asked before a star reading
    assert page.is_hidden("#wrong-star")
    saved = enter_sighting(page, inst, target=typed, reading_of=actual)
    page.wait_for_selector("#wrong-star:not([hidden])")
    assert page.get_attribute("#wrong-star", "data-fits") == actual
    assert typed in page.inner_text("#wrong-star-text") and actual in page.inner_text("#wrong-star-text")
    page.screenshot(path=str(test_output / "field-wrong-star.png"))
    wait_js(page, "document.querySelector('#unsynced').dataset.count === '0'")
    page.click("#wrong-star-fix")
    page.wait_for_selector("#wrong-star", state="hidden")
    wait_js(page, "document.querySelector('#unsynced').dataset.count === '0'")
    assert unsynced(page) == 0
    stored = api_client.get(f"/api/v1/sessions/{sid}/sightings").json()
    assert [s["target"] for s in stored] == ["Polaris", typed, actual]
    assert stored[1]["excluded"] and actual in stored[1]["exclusion_reason"] and not stored[2]["excluded"]
    assert stored[2]["raw"]["utc"] == saved["utc"] == stored[1]["raw"]["utc"]
    assert stored[2]["azimuth_deg"] == stored[1]["azimuth_deg"]
    # the tablet leaves the wrong one out of its own pairs, as the server does
    assert page.locator("#pairs-table tbody tr").count() == 1
    assert page.locator("#sightings-table tr.excluded").count() == 1

    # a right reading after it raises no question
    enter_sighting(page, inst)  # Polaris
    enter_sighting(page, inst, target=plan["sequence"][3]["target"])
    assert page.is_hidden("#wrong-star")
