"""The loop between crew and supervisor on the tablet: a session started offline keeps the
tablet's start time; each session has its own plan; Submit makes a last check (unreduced →
"reduce, then submit"); a submitted session is frozen on the tablet too; the supervisor
returns it with a comment, the tablet lists it as returned with the comment, the crew adds a
sighting and submits again; withdrawing makes it a draft."""

from __future__ import annotations

import httpx
import pytest
from e2e_support import LANDSCAPE, wait_js
from field_ui import Instrument, compute_plan, enter_sighting, login, open_observe

pytestmark = pytest.mark.browser

COMMENT = "Polaris sightings too few: add one more pair, then submit again."


def _start(page, method: str) -> None:
    page.click("#tabs button[data-view=setup]")
    page.select_option("#setup-method", method)
    page.fill("#setup-lat", "40 00 00")
    page.fill("#setup-lon", "116.3")
    page.fill("#setup-height", "50")
    page.click("#setup-start")


def _status(page) -> str:
    page.click("#tabs button[data-view=results]")
    page.wait_for_selector("#submit-box:not([hidden])")
    return page.get_attribute("#session-status", "data-status")


@pytest.mark.both_engines
def test_submit_return_fix_resubmit_with_own_plans_and_offline_start(new_context, make_user, api_token,
                                                                     server_url, server, test_output):
    observer, password = make_user("observer")
    supervisor = make_user("supervisor")
    ctx = new_context(viewport=LANDSCAPE)
    page = ctx.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    login(page, observer, password)

    # a session started while the server cannot be reached keeps the tablet's instant
    ctx.set_offline(True)
    _start(page, "arc_length")
    page.wait_for_selector("#view-observe:not([hidden])")
    started = page.evaluate("window.starcalField.state.session.started_at")
    assert started and page.evaluate("window.starcalField.state.session.id") is None
    ctx.set_offline(False)
    page.click("#unsynced")
    wait_js(page, "window.starcalField.state.session.id !== null")
    sid = page.evaluate("window.starcalField.state.session.id")
    obs_h = {"Authorization": f"Bearer {api_token(observer, password)}"}
    stored = httpx.get(f"{server_url}/api/v1/sessions/{sid}", headers=obs_h).json()
    assert stored["started_at"].replace("+00:00", "Z")[:23] == started[:23]

    page.click("#tabs button[data-view=plan]")
    arc_plan = compute_plan(page, **{"#plan-n": 6, "#plan-mag": 4.5})
    arc_key = page.evaluate("window.starcalField.state.session.key")
    assert arc_plan["session_key"] == arc_key
    open_observe(page)
    inst = Instrument(seed=11)
    for _ in range(3):  # Polaris, star 1, Polaris
        enter_sighting(page, inst)

    # Submit: the last check finds no reduction of these sightings and offers one
    assert _status(page) == "draft"
    page.click("#submit-session")
    page.wait_for_selector("#reduce-submit:not([hidden])")
    assert "not been reduced" in page.inner_text("#submit-check")
    page.click("#reduce-submit")
    page.wait_for_selector("#session-status[data-status=submitted]")
    assert page.is_hidden("#submit-session") and page.is_visible("#withdraw-session")
    assert httpx.get(f"{server_url}/api/v1/sessions/{sid}", headers=obs_h).json()["status"] == "submitted"
    # frozen on the tablet too: a sighting is refused at once, with what to do
    open_observe(page)
    page.click("#mark")
    page.fill("#obs-az", "1.5")
    page.fill("#obs-el", "40.2")
    page.click("#save-sighting")
    wait_js(page, "document.querySelector('.field-error[data-for=observe]').textContent.includes('Withdraw')")
    page.click("#discard-mark")

    # a new session of another method never shows the previous session's plan or targets
    _start(page, "equal_altitude")
    page.wait_for_selector("#view-plan:not([hidden])")
    assert page.evaluate("window.starcalField.state.plan") is None
    assert page.locator("#plan-table tr").count() == 0
    open_observe(page)
    assert page.evaluate("[...document.querySelectorAll('#targets option')].map(o => o.value)") == ["Polaris"]

    # the supervisor returns the arc session with a comment
    sup_h = {"Authorization": f"Bearer {api_token(*supervisor)}"}
    r = httpx.post(f"{server_url}/api/v1/review/sessions/{sid}/decision",
                   json={"decision": "return", "comment": COMMENT}, headers=sup_h)
    assert r.status_code == 200, r.text

    # the tablet lists its sessions with their status and the comment
    page.click("#tabs button[data-view=sessions]")
    row = page.locator(f"#sessions-table tr:has(button[data-session-id='{sid}'])")
    row.locator("[data-status=returned]").wait_for()
    assert COMMENT in row.inner_text()
    page.screenshot(path=str(test_output / "field-sessions-returned.png"))
    row.locator("button.open-session").click()
    page.wait_for_selector("#view-results:not([hidden]) #review-comment:not([hidden])")
    assert COMMENT in page.inner_text("#review-comment")
    # its own plan comes back with it
    assert page.evaluate("window.starcalField.state.plan.session_key") == arc_key

    # fix (one more pair) and submit again
    open_observe(page)
    assert page.get_attribute("#next-target", "data-role") == "star"  # the sequence goes on
    for _ in range(2):
        enter_sighting(page, inst)
    assert _status(page) == "returned"
    page.click("#submit-session")
    page.wait_for_selector("#reduce-submit:not([hidden])")
    page.click("#reduce-submit")
    page.wait_for_selector("#session-status[data-status=submitted]")
    body = httpx.get(f"{server_url}/api/v1/sessions/{sid}", headers=obs_h).json()
    assert body["status"] == "submitted" and body["n_sightings"] == 5
    assert server.scalar("SELECT review_comment FROM sessions WHERE id = :sid", sid=sid) == COMMENT

    # withdraw to change it: a draft again
    page.click("#withdraw-session")
    page.wait_for_selector("#session-status[data-status=draft]")
    assert httpx.get(f"{server_url}/api/v1/sessions/{sid}", headers=obs_h).json()["status"] == "draft"
    assert errors == []
