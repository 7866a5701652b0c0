"""The tablet itself: 简体中文 with no untranslated text, portrait and landscape layouts with large
touch targets and night mode (screenshots under test-output/), server 4xx next to its field."""

from __future__ import annotations

import pytest
from e2e_support import LANDSCAPE, PORTRAIT, wait_js
from field_ui import Instrument, compute_plan, enter_sighting, login, open_observe, start_session, unsynced

pytestmark = pytest.mark.browser

UNTRANSLATED_ON_SCREEN = """() => {
  const en = window.starcalI18n.messages("en"), zh = window.starcalI18n.messages("zh-CN");
  const bad = [];
  for (const el of document.querySelectorAll("[data-i18n]")) {
    const k = el.dataset.i18n;
    if (!(k in zh)) bad.push(`missing ${k}`);
    else if (en[k] !== zh[k] && el.textContent === en[k]) bad.push(`english ${k}`);
  }
  for (const el of document.querySelectorAll("[data-i18n-placeholder]")) {
    const k = el.dataset.i18nPlaceholder;
    if (en[k] !== zh[k] && el.placeholder === en[k]) bad.push(`english placeholder ${k}`);
  }
  return bad;
}"""

SMALL_TARGETS = """() => {
  const small = [];
  const sel = "main button, main input:not([type=checkbox]), main select, #tabs button";
  for (const el of document.querySelectorAll(sel)) {
    const r = el.getBoundingClientRect();
    if (r.width === 0 || r.height === 0) continue;  // not on this view
    if (r.height < 44) small.push(`${el.id || el.textContent.trim()}: ${r.height}px`);
  }
  return small;
}"""


def test_zh_cn_renders_every_view_with_no_untranslated_keys(new_context, test_output):
    page = new_context(locale="zh-CN").new_page()
    page.goto("/")
    page.wait_for_selector("body[data-ready=true]")
    assert page.evaluate("document.documentElement.lang") == "zh-CN"
    assert page.input_value("#lang") == "zh-CN"
    assert page.inner_text("#login-submit") == "登录"
    login(page)
    start_session(page, "equal_altitude")
    compute_plan(page)
    seen = []
    for view in ("plan", "observe", "results", "setup", "observe"):
        page.click(f"#tabs button[data-view={view}]")
        page.wait_for_selector(f"#view-{view}:not([hidden])")
        assert page.evaluate(UNTRANSLATED_ON_SCREEN) == [], view
        seen.append(page.inner_text("#tabs"))
    assert "观测" in seen[0] and "计划" in seen[0]
    assert "本组" in page.inner_text("#ea-status")
    page.screenshot(path=str(test_output / "field-zh-CN-observe-portrait.png"), full_page=True)
    assert page.evaluate("window.starcalI18n.untranslatedKeys('zh-CN')") == []
    assert page.evaluate("window.starcalI18n.missingKeys()") == []
    # switching the language at run time re-renders in English, and back
    page.select_option("#lang", "en")
    assert page.inner_text("#tabs button[data-view=observe]") == "Observe"
    page.select_option("#lang", "zh-CN")
    assert page.inner_text("#tabs button[data-view=observe]") == "观测"


@pytest.mark.parametrize("orientation", ["portrait", "landscape"])
def test_tablet_layout_touch_targets_night_mode_and_screenshots(new_context, test_output, orientation):
    viewport = PORTRAIT if orientation == "portrait" else LANDSCAPE
    page = new_context(viewport=viewport).new_page()
    login(page)
    start_session(page, "arc_length")
    compute_plan(page)
    page.screenshot(path=str(test_output / f"field-plan-{orientation}.png"))
    open_observe(page)
    enter_sighting(page, Instrument(seed=3))
    page.click("#mark")
    for view in ("plan", "observe"):
        page.click(f"#tabs button[data-view={view}]")
        assert page.evaluate("document.documentElement.scrollWidth <= window.innerWidth + 1"), view
        assert page.evaluate(SMALL_TARGETS) == [], view
    mark = page.locator("#mark").bounding_box()
    assert mark["height"] >= 100 and mark["width"] >= 300
    instruction = page.locator(".instruction").bounding_box()
    entry = page.locator(".entry").bounding_box()
    if orientation == "landscape":
        assert entry["x"] > instruction["x"] + instruction["width"] - 1  # side by side
    else:
        assert entry["y"] >= instruction["y"] + instruction["height"] - 1  # stacked
    page.screenshot(path=str(test_output / f"field-observe-{orientation}.png"))

    page.click("#night")
    bg = page.evaluate("getComputedStyle(document.body).backgroundColor")
    fg = page.evaluate("getComputedStyle(document.querySelector('#next-target')).color")
    r, g, b = (int(x) for x in fg[fg.index("(") + 1:fg.index(")")].split(",")[:3])
    assert bg == "rgb(0, 0, 0)" and r > 100 and g < 60 and b < 60  # dim red on black
    page.screenshot(path=str(test_output / f"field-observe-{orientation}-night.png"))
    for name in ("plan", "observe"):
        assert (test_output / f"field-{name}-{orientation}.png").stat().st_size > 10_000


def test_site_from_geolocation_meteo_edits_and_4xx_next_to_their_field(new_context, api_client):
    page = new_context(geolocation={"latitude": 43.825, "longitude": 125.3125, "accuracy": 30},
                       permissions=["geolocation"]).new_page()
    login(page)
    # the site comes from the tablet's position (shown in DMS), and stays editable
    page.click("#setup-locate")
    wait_js(page, "document.querySelector('#setup-lat').value !== ''")
    assert page.input_value("#setup-lat") == "43°49′30.0″"
    assert page.input_value("#setup-lon") == "125°18′45.0″"
    assert page.is_checked("#setup-approx")
    # a typed value the tablet cannot read is refused before sending
    page.fill("#setup-lat", "40 75 00")
    page.click("#setup-start")
    assert page.locator("[data-problem-for='site.latitude_deg']").count() == 1
    start_session(page, "arc_length")
    # the planner's 422 names window_s: the message sits by that input
    page.fill("#plan-window", "1000")
    page.click("#plan-compute")
    slot = page.locator("[data-problem-for=window_s]")
    slot.wait_for()
    assert "less than or equal" in slot.inner_text()
    page.fill("#plan-window", "60")
    compute_plan(page)
    # an unknown star: the server's message with its suggestion, next to the target
    open_observe(page)
    enter_sighting(page, Instrument(seed=4), target="Polarix", reading_of="Polaris")
    slot = page.locator("[data-problem-for=target]")
    slot.wait_for()
    assert "Polaris" in slot.inner_text()
    assert unsynced(page) == 1  # kept on the tablet, not lost
    page.click("#sightings-table button.discard")
    page.wait_for_selector("#unsynced[data-count='0']")
    # meteo edited during the night applies to the next sightings (and to the session)
    page.click("#tabs button[data-view=setup]")
    page.fill("#meteo-t", "-4.5")
    page.fill("#meteo-p", "1021")
    page.click("#meteo-update")
    open_observe(page)
    enter_sighting(page, Instrument(seed=4), target="Polaris")
    session_id = page.evaluate("window.starcalField.state.session.id")
    stored = api_client.get(f"/api/v1/sessions/{session_id}/sightings").json()
    got = [(s["target"], s["temperature_c"], s["pressure_hpa"]) for s in stored]
    assert got == [("Polaris", -4.5, 1021.0)]
    session = api_client.get(f"/api/v1/sessions/{session_id}").json()
    assert (session["temperature_c"], session["pressure_hpa"]) == (-4.5, 1021.0)
