"""The session page's audit trail: a batch of sightings is one entry shown with its count and
id range (both languages), and an admin's four-eyes override needs a written reason, which the
audit trail then shows."""

from __future__ import annotations

from datetime import UTC, datetime, timedelta

import pytest
from e2e_support import ADMIN_PASSWORD, LANDSCAPE
from generators.arc_truth import make_night
from playwright.sync_api import expect
from review_seed import sign_in

pytestmark = pytest.mark.browser
ADMIN = ("admin", ADMIN_PASSWORD)


def test_a_batch_of_ten_thousand_sightings_is_one_entry_with_its_count(new_context, api_client, test_output):
    site = {"latitude_deg": 40.0, "longitude_deg": 116.3, "height_m": 50.0, "approximate": True}
    sid = api_client.post("/api/v1/sessions", json={"method": "arc_length", "title": "burst batch",
                                                    "site": site}).json()["id"]
    t0 = datetime(2026, 12, 14, 13, 0, tzinfo=UTC)
    rows = [{"target": "Polaris" if i % 2 == 0 else "Kochab", "client_id": f"b-{i}",
             "utc": (t0 + timedelta(milliseconds=200 * i)).isoformat().replace("+00:00", "Z"),
             "azimuth_deg": 0.5 + (i % 7) * 1e-4, "elevation_deg": 40.0 + (i % 5) * 1e-4, "face": "L"}
            for i in range(10_000)]
    r = api_client.post(f"/api/v1/sessions/{sid}/sightings", json=rows, timeout=120)
    assert r.status_code == 201, r.text
    audit = api_client.get(f"/api/v1/review/sessions/{sid}", timeout=60).json()["audit"]
    batch = [e for e in audit if e["entity"] == "sightings" and e["action"] == "create"]
    assert len(batch) == 1 and batch[0]["after"]["count"] == 10_000
    first, last = batch[0]["after"]["ids"][0], batch[0]["after"]["ids"][-1]
    assert last - first == 9_999

    page = new_context(viewport=LANDSCAPE).new_page()
    page.set_default_timeout(180_000)  # 10,000 sightings in the page's table: slow on a loaded machine
    page.goto(f"/review/session.html?id={sid}")
    page.wait_for_selector("#login-form")
    page.fill("#login-user", ADMIN[0])
    page.fill("#login-pass", ADMIN[1])
    page.click("#login-submit")
    page.wait_for_selector("body[data-ready='1']")
    row = page.locator("#audit-table tbody tr[data-action=create][data-entity=sightings]")
    expect(row).to_have_count(1)
    expect(row).to_contain_text(f"created 10,000 sightings (#{first}–#{last})")
    expect(row).to_contain_text(f"sighting #{first}–#{last}")
    row.scroll_into_view_if_needed()
    page.screenshot(path=str(test_output / "review-audit-batch.png"))
    page.goto(f"/review/session.html?id={sid}&lang=zh-CN")  # signed in already
    page.wait_for_selector("html[lang=zh-CN] body[data-ready='1']")
    expect(row).to_contain_text(f"创建观测 10,000 条（#{first}–#{last}）")


def test_an_admins_override_needs_a_reason_and_is_audited(new_context, api_client, test_output):
    night = make_night(61, n_pairs=6)
    sightings = [{**s, "client_id": f"ov-{i}"} for i, s in enumerate(night.doc["sightings"])]
    sid = api_client.post("/api/v1/sessions", json={"method": "arc_length", "title": "admin's own night",
                                                    "site": night.doc["site"]}).json()["id"]
    assert api_client.post(f"/api/v1/sessions/{sid}/sightings", json=sightings).status_code == 201
    reduced = api_client.post(f"/api/v1/sessions/{sid}/reduce", json={"options": {}}, timeout=60)
    assert reduced.status_code == 201, reduced.text
    assert api_client.patch(f"/api/v1/sessions/{sid}", json={"status": "submitted"}).status_code == 200

    page = new_context(viewport=LANDSCAPE).new_page()
    sign_in(page, f"/review/session.html?id={sid}", ADMIN)
    expect(page.locator("#override-reason")).to_be_disabled()
    page.fill("#comment", "Checked against the field book.")
    page.click("#approve")  # the admin observed this night: the server's four-eyes rule says no
    expect(page.locator("#decision-msg")).to_contain_text("403")
    expect(page.locator("#decision-msg")).to_contain_text("tick the override")
    assert page.locator("#status").inner_text() == "submitted"
    page.check("#override")
    page.fill("#override-reason", "  ")
    page.click("#approve")  # no reason: nothing is sent
    expect(page.locator("#decision-msg")).to_have_text(
        "Write the reason for the override (at least 3 characters), or untick the override.")
    assert api_client.get(f"/api/v1/sessions/{sid}").json()["status"] == "submitted"
    reason = "Night observed alone at the remote station; second supervisor unreachable for a week."
    page.fill("#override-reason", reason)
    page.click("#approve")
    page.wait_for_selector("#immutable")
    assert page.locator("#status").inner_text() == "approved"
    row = page.locator("#audit-table tbody tr[data-action='four-eyes-override']")
    expect(row).to_have_count(1)
    expect(row).to_contain_text("four-eyes rule overridden")
    expect(row).to_contain_text(reason)
    page.screenshot(path=str(test_output / "review-override-audited.png"), full_page=True)
    kept = [e for e in api_client.get(f"/api/v1/review/sessions/{sid}").json()["audit"]
            if e["action"] == "four-eyes-override"]
    assert [e["after"]["reason"] for e in kept] == [reason]
