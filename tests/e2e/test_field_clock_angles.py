"""The Mark instant on a tablet whose clock is wrong, and angle entry (DMS and decimal)."""

from __future__ import annotations

import time
from datetime import datetime

import pytest
from e2e_support import wait_js
from field_ui import login, open_observe

pytestmark = pytest.mark.browser

SKEW_MS = 127_345.0  # the tablet's clock runs 2 min 7.345 s fast

SKEWED_CLOCK = f"""
(() => {{
  const now = performance.now.bind(performance);
  performance.now = () => now() + {SKEW_MS};
  const dateNow = Date.now;
  Date.now = () => dateNow() + {SKEW_MS};
}})();
"""


def test_mark_takes_the_server_corrected_instant_on_a_skewed_tablet(new_context):
    ctx = new_context()
    ctx.add_init_script(SKEWED_CLOCK)
    page = ctx.new_page()
    login(page)
    wait_js(page, "JSON.parse(localStorage.getItem('starcal.clock') || 'null') !== null")
    state = page.evaluate("JSON.parse(localStorage.getItem('starcal.clock'))")
    assert abs(state["offset_ms"] + SKEW_MS) < 250, state  # measured against GET /api/v1/time
    page.evaluate("localStorage.setItem('starcal.field', JSON.stringify({session: {key: 'k', id: 0, "
                  "method: 'arc_length', site: {}, meteo: {}}, arc: {step: 0}}))")
    page.reload()
    page.wait_for_selector("body[data-ready=true]")
    open_observe(page)
    before = time.time()
    page.click("#mark")
    after = time.time()
    utc = page.get_attribute("#marked-utc", "data-utc")
    assert len(utc) == len("2026-12-14T00:00:00.000Z")  # milliseconds
    marked = datetime.fromisoformat(utc.replace("Z", "+00:00")).timestamp()
    assert before - 0.3 <= marked <= after + 0.3, (before, marked, after)
    # the marked instant is kept with the offset of the measurement, not the tablet's own clock
    assert abs(marked - (before + SKEW_MS / 1000)) > 100


ANGLES = {
    "40 01 23.4": 40 + 1 / 60 + 23.4 / 3600,
    "40°01′23.4″": 40 + 1 / 60 + 23.4 / 3600,
    "40°01'23.4\"": 40 + 1 / 60 + 23.4 / 3600,
    "40:01:23.4": 40 + 1 / 60 + 23.4 / 3600,
    "40d01m23.4s": 40 + 1 / 60 + 23.4 / 3600,
    "-0 30 00": -0.5,
    "116 18 40 E": 116 + 18 / 60 + 40 / 3600,
    "33 52 S": -(33 + 52 / 60),
    "71 03 W": -(71 + 3 / 60),
    "71 03 w": -(71 + 3 / 60),
    "S 33 52": -(33 + 52 / 60),
    "40.0232": 40.0232,
    "-12,5": -12.5,
    "359 59 59.99": 359 + 59 / 60 + 59.99 / 3600,
    "12°": 12.0,
}
NOT_ANGLES = ["", "abc", "40 61 00", "40 30 60", "40.5 30", "1 2 3 4", "40 30.5 10", "--5"]


def test_angle_entry_accepts_dms_and_decimal_and_refuses_the_rest(page):
    page.goto("/")
    page.wait_for_selector("body[data-ready=true]")
    texts = list(ANGLES) + NOT_ANGLES
    got = page.evaluate("(texts) => import('/js/angles.js').then((m) => texts.map((x) => m.parseAngle(x)))",
                        texts)
    for text, value in zip(texts, got, strict=True):
        if text in ANGLES:
            assert value == pytest.approx(ANGLES[text], abs=1e-12), text
        else:
            assert value is None, text
    shown = page.evaluate("import('/js/angles.js').then((m) => [m.formatDms(40.0232, 1), "
                          "m.formatDms(-0.5, 1)])")
    assert shown == ["40°01′23.5″", "-0°30′00.0″"]
