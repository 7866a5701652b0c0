"""Where to point, now (arc length): the hint is the target's place at this instant, updated
live — the true azimuth before Polaris is sighted, then the encoder reading to aim at from the
orientation the Polaris sighting gives — checked against the instrument's own reading of the
target at the hint's instant (an encoder 100° off true north, no noise)."""

from __future__ import annotations

import pytest
from e2e_support import wait_js
from field_ui import Instrument, compute_plan, enter_sighting, login, open_observe, start_session

pytestmark = pytest.mark.browser
TOL_DEG = 0.01  # 36″: far below a telescope's field of view; the mid-window hint was 4–9° off


def _hint(page) -> dict:
    return page.evaluate("""() => { const d = document.querySelector('#next-where').dataset;
      return {mode: d.mode, az: Number(d.az), el: Number(d.el), utc: d.utc}; }""")


def _daz(a: float, b: float) -> float:
    return abs((a - b + 180.0) % 360.0 - 180.0)


def test_hint_is_the_place_now_and_the_encoder_reading_after_polaris(new_context):
    page = new_context().new_page()
    login(page)
    start_session(page, "arc_length")
    compute_plan(page)
    open_observe(page)
    page.wait_for_selector("#next-where[data-mode=true]")
    truth = Instrument(ia_arcsec=0.0, ie_arcsec=0.0, noise_arcsec=0.0)
    h = _hint(page)
    az, el = truth.read("Polaris", h["utc"])
    assert _daz(h["az"], az) < TOL_DEG and abs(h["el"] - el) < TOL_DEG, (h, az, el)
    # updated live
    wait_js(page, f"document.querySelector('#next-where').dataset.utc !== '{h['utc']}'")

    encoder = Instrument(ia_arcsec=100.0 * 3600.0, ie_arcsec=0.0, noise_arcsec=0.0)
    enter_sighting(page, encoder)  # Polaris, read on a circle 100° off
    page.wait_for_selector("#next-target[data-role=star]")
    page.wait_for_selector("#next-where[data-mode=encoder]")
    star = page.get_attribute("#next-target", "data-target")
    h = _hint(page)
    az, el = encoder.read(star, h["utc"])
    print(f"hint for {star}: az {h['az']:.4f}° el {h['el']:.4f}°; read then: az {az:.4f}° el {el:.4f}°")
    assert _daz(h["az"], az) < TOL_DEG and abs(h["el"] - el) < TOL_DEG, (h, az, el)
    assert "Az reading" in page.inner_text("#next-where")
