"""Offline mid-sequence: sightings wait in the outbox through a reload and a server restart,
then are stored exactly once each; an out-of-window pair is flagged at once."""

from __future__ import annotations

import pytest
from e2e_support import wait_js
from field_ui import (
    Instrument,
    compute_plan,
    enter_sighting,
    login,
    open_observe,
    set_session_options,
    start_session,
)
from playwright.sync_api import expect

pytestmark = pytest.mark.browser

LOCAL_RECORDS = """async () => {
  const rows = await window.starcalField.outbox.listSightings(window.starcalField.state.session.key);
  return rows.map((r) => ({client_id: r.client_id, synced: r.synced, utc: r.data.utc,
                           target: r.data.target}));
}"""

FORGET_SYNCED = """async () => {
  // as if every answer had been lost: mark all records unsynced again, then sync
  const db = await new Promise((ok, bad) => {
    const r = indexedDB.open("starcal-field");
    r.onsuccess = () => ok(r.result);
    r.onerror = bad;
  });
  const tx = db.transaction("sightings", "readwrite");
  const store = tx.objectStore("sightings");
  const all = await new Promise((ok) => { const r = store.getAll(); r.onsuccess = () => ok(r.result); });
  for (const rec of all) { rec.synced = 0; store.put(rec); }
  await new Promise((ok) => { tx.oncomplete = ok; });
  return window.starcalField.syncNow();
}"""


@pytest.mark.both_engines
def test_offline_reload_and_restart_store_each_sighting_once(new_context, server, api_client):
    ctx = new_context()
    page = ctx.new_page()
    login(page)
    session_id = start_session(page, "arc_length")
    plan = compute_plan(page)
    # classic mode: the pair timer holds the untimed tolerance (compensated: the 324 s drift guard)
    set_session_options(page, api_client, session_id, {"mode": "classic"})
    wait_js(page, "navigator.serviceWorker && navigator.serviceWorker.controller !== null")
    open_observe(page)
    instrument = Instrument(seed=11)

    # online: Polaris, then the plan's least tolerant star, marked after its untimed window
    enter_sighting(page, instrument)
    shortest = min(plan["stars"], key=lambda s: s["tolerance_1as_s"])
    page.fill("#obs-target", shortest["target"])
    page.wait_for_selector("#pair-timer.over", timeout=(shortest["tolerance_1as_s"] + 10) * 1000)
    enter_sighting(page, instrument)
    assert page.inner_text("#pair-timer").startswith("!")
    expect(page.locator("#pairs-table tbody tr.flag")).to_have_count(1)
    expect(page.locator("#unsynced")).to_have_attribute("data-count", "0")

    # offline: five more sightings go to the outbox
    ctx.set_offline(True)
    page.wait_for_selector("#net-status[data-online=false]")
    for k in range(5):
        enter_sighting(page, instrument, as_dms=bool(k % 2))
        expect(page.locator("#unsynced")).to_have_attribute("data-count", str(k + 1))
    local = page.evaluate(LOCAL_RECORDS)
    offline_ids = [r["client_id"] for r in local if not r["synced"]]
    assert len(offline_ids) == 5 and len(local) == 7

    # reload while offline (the service worker serves the app) and restart the server
    page.reload()
    page.wait_for_selector("body[data-ready=true]")
    assert page.is_hidden("#view-login") and page.is_visible("#view-observe")  # token kept offline
    expect(page.locator("#net-status")).to_have_attribute("data-online", "false")
    expect(page.locator("#unsynced")).to_have_attribute("data-count", "5")
    expect(page.locator("#sightings-table tbody tr")).to_have_count(7)
    server.restart(crash=True)

    # back online: the outbox drains by itself
    ctx.set_offline(False)
    page.wait_for_selector("#unsynced[data-count='0']", timeout=30_000)
    stored = api_client.get(f"/api/v1/sessions/{session_id}/sightings").json()
    assert len(stored) == 7
    by_id = {s["client_id"]: s for s in stored}
    assert set(by_id) == {r["client_id"] for r in local}
    for r in local:
        assert by_id[r["client_id"]]["raw"]["utc"] == r["utc"]
        assert by_id[r["client_id"]]["target"] == r["target"]

    # every answer lost and the whole outbox re-sent: still stored once each
    assert page.evaluate(FORGET_SYNCED) == 0
    again = api_client.get(f"/api/v1/sessions/{session_id}/sightings").json()
    assert sorted(s["id"] for s in again) == sorted(s["id"] for s in stored)
    # and in the server's own database (SQLite file or PostgreSQL schema), read directly
    assert server.scalar("SELECT count(*) FROM sightings WHERE session_id = :sid", sid=session_id) == 7


def test_session_started_offline_is_created_once_when_the_server_is_back(new_context, api_client):
    ctx = new_context()
    page = ctx.new_page()
    login(page)  # signed in at base, then the network goes
    ctx.set_offline(True)
    page.wait_for_selector("#net-status[data-online=false]")
    start = page.locator("#setup-start")
    page.select_option("#setup-method", "arc_length")
    page.fill("#setup-lat", "40 00 00")
    page.fill("#setup-lon", "116.3")
    page.fill("#setup-height", "50")
    start.click()
    page.wait_for_selector("#view-observe:not([hidden])")
    key = page.evaluate("window.starcalField.state.session.key")
    assert page.evaluate("window.starcalField.state.session.id") is None
    instrument = Instrument(seed=21)
    typed = [enter_sighting(page, instrument),  # no plan: the crew names the star
             enter_sighting(page, instrument, target="Kochab"),
             enter_sighting(page, instrument)]
    assert [t["target"] for t in typed] == ["Polaris", "Kochab", "Polaris"]
    expect(page.locator("#unsynced")).to_have_attribute("data-count", "3")

    ctx.set_offline(False)
    page.wait_for_selector("#unsynced[data-count='0']", timeout=30_000)
    session_id = page.evaluate("window.starcalField.state.session.id")
    mine = [s for s in api_client.get("/api/v1/sessions?method=arc_length&limit=500").json()
            if key in (s["notes"] or "")]
    assert [s["id"] for s in mine] == [session_id]
    stored = api_client.get(f"/api/v1/sessions/{session_id}/sightings").json()
    assert [s["raw"]["utc"] for s in stored] == [t["utc"] for t in typed]
    # as if the creation's answer had been lost: the session is still pending on the tablet;
    # the next sync finds it on the server by its tablet key instead of creating another one
    page.evaluate("""(key) => {
      const body = {method: "arc_length", notes: `StarCal field app session ${key}`,
                    site: {latitude_deg: 40, longitude_deg: 116.3, height_m: 50, approximate: true}};
      localStorage.setItem("starcal.pending_sessions", JSON.stringify([{key, body}]));
      return window.starcalField.syncNow();
    }""", key)
    assert page.evaluate("localStorage.getItem('starcal.pending_sessions')") == "[]"
    mine = [s for s in api_client.get("/api/v1/sessions?method=arc_length&limit=500").json()
            if key in (s["notes"] or "")]
    assert len(mine) == 1
