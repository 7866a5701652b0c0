"""Offline on the mountain: each arc pair's residual appears at once, computed on the tablet
from the plan's ephemeris (marked provisional), and the server's value replaces it when the
network is back — within 0.05" of what the tablet had shown."""

from __future__ import annotations

import re

import pytest
from e2e_support import wait_js
from field_ui import Instrument, compute_plan, enter_sighting, login, open_observe, start_session, unsynced
from playwright.sync_api import expect

pytestmark = pytest.mark.browser

PROVISIONAL = """() => [...document.querySelectorAll('#pairs-table tbody tr .residual')].map((el) => ({
  client_id: el.dataset.clientId || null, provisional: el.classList.contains('provisional'),
  value: el.dataset.value ?? null, dk: el.dataset.dk ?? null,
  p: el.dataset.provisional ?? null, pdk: el.dataset.provisionalDk ?? null,
  pairing: el.dataset.pairing ?? null, text: el.textContent, title: el.title}))"""


def test_provisional_residuals_offline_then_replaced_by_the_servers(new_context, test_output):
    ctx = new_context()
    page = ctx.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    login(page)
    start_session(page, "arc_length")
    plan = compute_plan(page)
    assert plan["ephemeris"]["targets"][0]["target"] == "Polaris"
    wait_js(page, "navigator.serviceWorker && navigator.serviceWorker.controller !== null")
    open_observe(page)
    instrument = Instrument(ia_arcsec=40.0, ie_arcsec=12.0, noise_arcsec=1.0, seed=5)

    ctx.set_offline(True)
    page.wait_for_selector("#net-status[data-online=false]")
    enter_sighting(page, instrument)  # Polaris
    star1 = enter_sighting(page, instrument)  # the plan's first star
    assert star1["target"] == plan["sequence"][1]["target"]
    # the pair's residual is there at once, offline, marked provisional (not the server's value)
    page.wait_for_selector("#pairs-table tbody tr:nth-child(1) .residual.provisional[data-provisional]")
    first = page.evaluate(PROVISIONAL)
    assert len(first) == 1 and first[0]["value"] is None and first[0]["text"].startswith("≈")
    assert first[0]["pairing"] == "preceding"
    assert "server" in first[0]["title"]
    expect(page.locator("#provisional-legend")).to_be_visible()
    expect(page.locator("#arc-summary")).to_have_class(re.compile(r"\bprovisional\b"))

    enter_sighting(page, instrument)  # Polaris again: brackets star 1, as the server does
    enter_sighting(page, instrument)  # star 2
    wait_js(page, "document.querySelectorAll("
                  "'#pairs-table .residual.provisional[data-provisional]').length === 2")
    offline = page.evaluate(PROVISIONAL)
    assert [r["pairing"] for r in offline] == ["bracketed", "preceding"]
    assert all(r["provisional"] and r["value"] is None for r in offline)
    assert page.locator("#pairs-table .residual[data-value]").count() == 0
    assert unsynced(page) == 4
    page.screenshot(path=str(test_output / "field-provisional-offline.png"), full_page=True)
    # d − K − Δ over two pairs: the two residuals are opposite
    assert abs(float(offline[0]["p"]) + float(offline[1]["p"])) < 1e-9

    # back online: the server's values replace the provisional ones
    ctx.set_offline(False)
    wait_js(page, "document.querySelectorAll('#pairs-table .residual[data-value]').length === 2",
                           timeout=30_000)
    online = page.evaluate(PROVISIONAL)
    assert not any(r["provisional"] or r["p"] is not None for r in online)
    assert [r["client_id"] for r in online] == [r["client_id"] for r in offline]
    expect(page.locator("#provisional-legend")).to_be_hidden()
    worst = 0.0
    for prov, server in zip(offline, online, strict=True):
        worst = max(worst, abs(float(prov["p"]) - float(server["value"])),
                    abs(float(prov["pdk"]) - float(server["dk"])))
    print(f"provisional vs server residuals in the browser: worst {worst:.2e}\" (d − K and d − K − Δ)")
    assert worst < 0.05
    page.wait_for_selector("#unsynced[data-count='0']", timeout=30_000)
    assert not errors, errors
