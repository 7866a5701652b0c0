"""Approve / return in Chromium: a supervisor approves a submitted session with a comment, an
observer cannot (the buttons are disabled and the server answers 403), and once approved the
session is immutable (409) with the decision in the audit trail on the page."""

from __future__ import annotations

import httpx
import pytest
from review_seed import seeded_once, sign_in


@pytest.fixture
def seeded(server_url, api_client, make_user, api_token):
    return seeded_once(server_url, api_client, make_user, api_token)


DESK = {"width": 1280, "height": 1000}


def _h(api_token, user):
    return {"Authorization": f"Bearer {api_token(*user)}"}


def test_observer_cannot_approve(new_context, seeded, server_url, api_token, test_output):
    sid = seeded.pending_sessions[1]
    page = new_context(viewport=DESK).new_page()
    sign_in(page, f"/review/session.html?id={sid}", seeded.observer)
    assert page.locator("#status").inner_text() == "submitted"
    assert page.locator("#approve").is_disabled() and page.locator("#return").is_disabled()
    assert page.locator("#supervisor-only").is_visible()
    page.screenshot(path=str(test_output / "review-approval-observer.png"), full_page=True)
    # the server refuses the observer too, whatever the page shows
    h = _h(api_token, seeded.observer)
    r = httpx.post(f"{server_url}/api/v1/review/sessions/{sid}/decision",
                   json={"decision": "approve", "comment": "mine is fine"}, headers=h)
    assert r.status_code == 403, r.text
    r = httpx.patch(f"{server_url}/api/v1/sessions/{sid}", json={"status": "approved"}, headers=h)
    assert r.status_code == 403, r.text
    assert httpx.get(f"{server_url}/api/v1/sessions/{sid}", headers=h).json()["status"] == "submitted"


@pytest.mark.both_engines
def test_supervisor_approves_with_comment(new_context, seeded, server, server_url, api_token, test_output):
    sid = seeded.pending_sessions[0]
    h = _h(api_token, seeded.supervisor)
    r = httpx.post(f"{server_url}/api/v1/review/sessions/{sid}/decision",
                   json={"decision": "approve", "comment": "   "}, headers=h)
    assert r.status_code == 422 and r.json()["detail"][0]["field"].endswith("comment")
    page = new_context(viewport=DESK).new_page()
    sign_in(page, f"/review/session.html?id={sid}", seeded.supervisor)
    assert page.locator("#approve").is_enabled()
    page.click("#approve")  # no comment yet: the page asks for one and sends nothing
    assert page.locator("#decision-msg").inner_text() == "A comment is required."
    assert page.locator("#status").inner_text() == "submitted"
    comment = "Residuals within the instrument's history; approved."
    page.fill("#comment", comment)
    page.click("#approve")
    page.wait_for_selector("#immutable")
    assert page.locator("#status").inner_text() == "approved"
    assert comment in page.locator("#reviewed").inner_text()
    audit = page.locator("#audit-table").inner_text()
    assert "status → approved" in audit and comment in audit and seeded.supervisor[0] in audit
    page.screenshot(path=str(test_output / "review-approval-supervisor.png"), full_page=True)
    # approved results are immutable: no second decision, no edit, no new reduction
    r = httpx.post(f"{server_url}/api/v1/review/sessions/{sid}/decision",
                   json={"decision": "return", "comment": "changed my mind"}, headers=h)
    assert r.status_code == 409, r.text
    r = httpx.patch(f"{server_url}/api/v1/sessions/{sid}", json={"title": "edited"}, headers=h)
    assert r.status_code == 409, r.text
    r = httpx.post(f"{server_url}/api/v1/sessions/{sid}/reduce", json={"options": {}}, headers=h, timeout=60)
    assert r.status_code == 409, r.text
    # the observer sees the approval and its audit entry too
    page2 = new_context(viewport=DESK).new_page()
    sign_in(page2, f"/review/session.html?id={sid}", seeded.observer)
    assert page2.locator("#immutable").is_visible()
    assert "status → approved" in page2.locator("#audit-table").inner_text()
    # what was approved: the reduction version and the SHA-256 of its report, as stored
    pinned = httpx.get(f"{server_url}/api/v1/sessions/{sid}", headers=h).json()
    assert pinned["approved_reduction_version"] == 1 and len(pinned["approved_report_sha256"]) == 64
    assert page2.locator("#approved-sha256").inner_text() == pinned["approved_report_sha256"]
    assert page2.locator("#approved-record").inner_text().startswith("v1")
    # stored so in the server's own database (SQLite file or PostgreSQL schema), read directly
    stored = "SELECT approved_report_sha256 FROM sessions WHERE id = :sid AND status = 'approved'"
    assert server.scalar(stored, sid=sid) == pinned["approved_report_sha256"]
