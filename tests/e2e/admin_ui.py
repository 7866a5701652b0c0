"""Driving the administration pages (/admin/) in the browser tests (test_admin_*.py)."""

from __future__ import annotations

from e2e_support import ADMIN_PASSWORD, wait_js
from review_seed import sign_in

ADMIN = ("admin", ADMIN_PASSWORD)
PHONE = {"width": 390, "height": 844}
#: the visible controls (buttons, fields, links) under 44 px high, as "id or text: height"
SMALL = """[...document.querySelectorAll("button, select, input, textarea, a[href]")]
  .filter((e) => { const r = e.getBoundingClientRect();
                   return r.width > 0 && r.height > 0 && r.height < 44; })
  .map((e) => `${e.id || e.textContent.trim().slice(0, 30)}: ${e.getBoundingClientRect().height}px`)"""


def open_admin(page, section: str, user: tuple[str, str] = ADMIN, lang: str | None = None) -> None:
    """Open /admin/ at ``section`` (signing in on its form when asked) and wait until drawn."""
    query = f"?lang={lang}" if lang else ""
    sign_in(page, f"/admin/index.html{query}#{section}", user)
    wait_js(page, f"document.getElementById('admin-section')?.dataset.section === '{section}'"
                  " && document.body.dataset.ready === '1'")


def go(page, section: str) -> None:
    page.click(f"#admin-nav a[data-section='{section}']")
    wait_js(page, f"document.getElementById('admin-section').dataset.section === '{section}'"
                  " && document.body.dataset.ready === '1'")


def field_id(key: str, name: str) -> str:
    return f"#f-{key}-{name.replace('.', '-')}"


def fill(page, key: str, values: dict) -> None:
    """Type ``values`` into the open form of register ``key`` (selects by value, boxes checked)."""
    for name, value in values.items():
        sel = field_id(key, name)
        tag = page.eval_on_selector(sel, "n => n.tagName + ':' + (n.type || '')")
        if tag == "INPUT:checkbox":
            page.set_checked(sel, bool(value))
        elif tag.startswith("SELECT"):
            page.select_option(sel, str(value))
        else:
            page.fill(sel, str(value))


def submit(page, key: str) -> int:
    """Press Save/Create and wait for the register to redraw with its "created/saved" line; the
    record's id."""
    page.click(f"#save-{key}")
    wait_js(page, f"!document.getElementById('form-{key}') && "
                  f"document.querySelector('#status-{key}[data-id]') !== null")
    return int(page.get_attribute(f"#status-{key}", "data-id"))


def create(page, key: str, values: dict) -> int:
    page.click(f"#new-{key}")
    page.wait_for_selector(f"#form-{key}")
    fill(page, key, values)
    return submit(page, key)


def no_sideways_overflow(page) -> tuple[int, int]:
    """(document scroll width, viewport width): equal when nothing sticks out sideways."""
    return page.evaluate("[document.documentElement.scrollWidth, window.innerWidth]")
