"""The phone (390×844, touch) checks of the browser tests (test_phone_*.py): a context like a real
phone's, the page fits the width, controls are on screen and large enough to touch, and a
screenshot under test-output/phone/<topic>-<lang>-<day|night>.png, measured for stray light
in night mode as test_night_mode.py does.

The checks themselves are the ones the tablet tests use (imported, not copied)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pytest
from admin_ui import PHONE
from png_pixels import brightness
from test_field_tablet import SMALL_TARGETS as FIELD_SMALL
from test_night_mode import MAX_GREEN_BLUE, MAX_RED
from test_review_offline_downloads import SMALL as PAGE_SMALL

__all__ = ["FIELD_SMALL", "PAGE_SMALL", "PHONE", "Look", "LOOKS", "fits", "on_screen", "phone", "shoot"]

#: elements poking past the screen's right edge, other than those inside a box that scrolls (or
#: clips) sideways: test_field_quick_sighting.py's OVERFLOW, for any scrolling box, not only ".scroll"
WIDE = """() => [...document.querySelectorAll("body *")].filter((el) => {
  const r = el.getBoundingClientRect();
  if (!(r.width > 0 && r.right > window.innerWidth + 1)) return false;
  for (let a = el.parentElement; a && a !== document.body; a = a.parentElement) {
    if (["auto", "scroll", "hidden"].includes(getComputedStyle(a).overflowX)) return false;
  }
  return true;
}).map((el) => el.id || el.className || el.tagName).slice(0, 8)"""

#: a touch target's least height (px) where issue 13 asks for one
TOUCH_PX = 44


@dataclass(frozen=True)
class Look:
    """A language and a time of day to look at a page in."""

    lang: str  # "en" or "zh-CN": the browser's locale, as a crew's phone would have it
    night: bool

    @property
    def name(self) -> str:
        return f"{self.lang}-{'night' if self.night else 'day'}"

    def __str__(self) -> str:
        return self.name


#: English by day and 简体中文 at night: every phone test runs both
LOOKS = [pytest.param(Look("en", False), id="en-day"), pytest.param(Look("zh-CN", True), id="zh-CN-night")]


def phone(new_context, look: Look, **kw):
    """A browser context like a phone's: 390×844, touch, mobile viewport, the look's locale."""
    return new_context(viewport=PHONE, locale=look.lang, has_touch=True, is_mobile=True, **kw)


def fits(page, what: str) -> None:
    """Nothing sticks out sideways: the document is no wider than the screen (and no element
    pokes past it outside a scrolling box)."""
    width, inner = page.evaluate("[document.scrollingElement.scrollWidth, window.innerWidth]")
    # a mobile browser zooms a page that is too wide out to its width: the screen then reports
    # more CSS pixels than the phone has
    assert inner == PHONE["width"], f"{what}: zoomed out to {inner} px by content {width} px wide"
    assert width <= inner, f"{what}: {width} px wide on a {inner} px screen"
    wide = page.evaluate(WIDE)
    assert wide == [], f"{what}: past the right edge: {wide}"


def on_screen(page, *selectors: str) -> None:
    """Each selector is visible and lies within the screen's width (reachable by a thumb;
    scrolled into view first, as a crew would)."""
    for sel in selectors:
        loc = page.locator(sel)
        loc.scroll_into_view_if_needed()
        assert loc.is_visible(), f"{sel} is not visible"
        box = loc.bounding_box()
        assert box and box["x"] >= 0 and box["x"] + box["width"] <= PHONE["width"] + 1, f"{sel}: {box}"
        if page.eval_on_selector(sel, "e => e.matches('button, a[href], input, select')"):
            assert box["height"] >= TOUCH_PX, f"{sel}: {box['height']} px high"


def shoot(page, out: Path, topic: str, look: Look, full_page: bool = True) -> Path:
    """Screenshot to test-output/phone/<topic>-<look>.png; at night no pixel may be near white
    and green and blue stay dim (test_night_mode.py's limits)."""
    folder = out / "phone"
    folder.mkdir(exist_ok=True)
    path = folder / f"{topic}-{look.name}.png"
    page.screenshot(path=str(path), full_page=full_page)
    b = brightness(path)
    print(f"phone/{path.name}: {b}")
    if look.night:
        assert b.near_white == 0, f"{path.name}: {b}"
        assert b.max_green <= MAX_GREEN_BLUE and b.max_blue <= MAX_GREEN_BLUE, f"{path.name}: {b}"
        assert b.max_red <= MAX_RED, f"{path.name}: {b}"
    else:  # by day the same measure sees white: it can fail
        assert b.near_white > 0, f"{path.name}: {b}"
    return path
