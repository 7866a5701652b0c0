"""Administration pages on a tablet (1024×768) and a phone (390×844): every section, its form
open, fits the width (nothing sideways), every control is at least 44 px high; night mode leaks
no light (measured from a screenshot as in test_night_mode.py); the review pages' header links
here, in the page's language; after one visit the service worker opens the page offline."""

from __future__ import annotations

import pytest
from admin_ui import ADMIN, PHONE, SMALL, go, no_sideways_overflow, open_admin
from e2e_support import LANDSCAPE, wait_js
from png_pixels import brightness

pytestmark = pytest.mark.browser

#: the section (address hash) and the register key of its "New" button
SECTIONS = [("instruments", "instruments"), ("sites", "sites"), ("base-points", "base_points"),
            ("campaigns", "campaigns"), ("users", "users"), ("keys", "keys"), ("catalogs", "catalogs"),
            ("eop", "eop")]
#: test_night_mode.py's limits (of 255)
MAX_GREEN_BLUE = 40
MAX_RED = 200


@pytest.mark.parametrize("device", ["tablet", "phone"])
def test_every_section_fits_the_screen_with_its_form_open(new_context, api_client, device, test_output):
    # one record in each register, so the tables are drawn too
    api_client.post("/api/v1/sites", json={"name": f"Layout site {device}", "latitude_deg": 40.0,
                                           "longitude_deg": 116.3, "notes": "a long note " * 8})
    page = new_context(viewport=LANDSCAPE if device == "tablet" else PHONE).new_page()
    open_admin(page, "instruments", ADMIN)
    for section, key in SECTIONS:
        go(page, section)
        page.click(f"#new-{key}")
        page.wait_for_selector(f"#form-{key}")
        width, viewport = no_sideways_overflow(page)
        assert width <= viewport, f"{section} on the {device}: {width} px wide in {viewport} px"
        assert page.evaluate(SMALL) == [], section
        page.screenshot(path=str(test_output / f"admin-{section}-{device}.png"), full_page=True)


def test_night_mode_leaks_no_light_on_the_admin_pages(new_context, test_output):
    page = new_context(viewport=LANDSCAPE).new_page()
    open_admin(page, "sites", ADMIN)
    page.click("#new-sites")
    page.check("#f-sites-approximate")
    page.fill("#f-sites-latitude_deg", "95")
    page.click("#save-sites")  # a red field error and its focus ring
    page.wait_for_selector("#form-sites[data-state='invalid']")
    day_path = test_output / "admin-day-sites.png"
    page.screenshot(path=str(day_path), full_page=True)
    day = brightness(day_path)
    assert day.near_white > 0 and day.max_blue > 200, str(day)  # the check sees a light page

    page.evaluate("localStorage.setItem('starcal.night', '1')")  # the field app's switch
    page.reload()
    page.wait_for_selector("body[data-ready='1'] #new-sites")
    assert page.evaluate("document.documentElement.classList.contains('night')")
    page.click("#new-sites")
    page.check("#f-sites-approximate")
    page.fill("#f-sites-latitude_deg", "95")
    page.click("#save-sites")
    page.wait_for_selector("#form-sites[data-state='invalid']")
    path = test_output / "night-admin-sites.png"
    page.screenshot(path=str(path), full_page=True)
    night = brightness(path)
    print(f"{path.name}: {night}")
    assert night.near_white == 0, str(night)
    assert night.max_green <= MAX_GREEN_BLUE and night.max_blue <= MAX_GREEN_BLUE, str(night)
    assert night.max_red <= MAX_RED, str(night)


def test_the_review_header_links_here_and_the_page_opens_offline(new_context, test_output):
    ctx = new_context(viewport=LANDSCAPE, locale="zh-CN")
    page = ctx.new_page()
    open_admin(page, "keys", ADMIN)  # signs in; the page registers the service worker
    page.goto("/review/index.html")
    page.wait_for_selector("body[data-ready='1']")
    wait_js(page, "document.getElementById('admin-link').textContent === '系统管理'")
    page.click("#admin-link")
    page.wait_for_selector("body.admin[data-ready='1']")
    assert page.inner_text("header.bar h1") == "系统管理"
    wait_js(page, "navigator.serviceWorker.controller !== null")
    wait_js(page, "caches.match('/admin/forms.js').then(Boolean)")
    ctx.set_offline(True)
    page.reload()
    page.wait_for_selector("body.admin[data-ready='1']")
    assert page.inner_text("header.bar h1") == "系统管理"
    assert "此操作需要服务器" in page.inner_text("#main")
    page.screenshot(path=str(test_output / "admin-offline-zh-CN.png"))
    ctx.set_offline(False)
