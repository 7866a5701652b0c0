"""Rejected readings and exclude / restore on the session review page, in Chromium.

An arc-length night from the independent atco13 generator with one star sighting entered under
another star's name (the wrong-star blunder). The server's reduction rejects that pair and names
the star that was really sighted (the report's top-level ``rejected`` list); the generator knows
which one it was. While submitted the session is frozen (the page says so and offers no
control); once the supervisor returns it, they exclude the reading from the rejection's row (a
reason is required; a new reduction version), then restore it from the sightings table;
observers get no such controls. The history page shows both verdicts.
"""

from __future__ import annotations

import httpx
import numpy as np
import pytest
from generators.arc_truth import make_night
from review_seed import seeded_once, sign_in

DESK = {"width": 1280, "height": 1100}
LIMITS = {"arc_pointing_error_max_arcsec": 30.0, "arc_sigma_max_arcsec": 30.0}
BAD_PAIR = 3  # the star reading of this pair is entered under pair 0's star


@pytest.fixture(scope="module")
def blunder(server_url, api_client, make_user, api_token):
    seeded = seeded_once(server_url, api_client, make_user, api_token)
    h_obs = {"Authorization": f"Bearer {api_token(*seeded.observer)}"}
    h_sup = {"Authorization": f"Bearer {api_token(*seeded.supervisor)}"}
    tag = seeded.observer[0].split("-")[-1]
    ins = api_client.post("/api/v1/instruments", json={"kind": "theodolite", "model": "T3000",
                                                       "serial": f"BLUNDER-{tag}", **LIMITS}, headers=h_sup)
    assert ins.status_code == 201, ins.text
    night = make_night(41, n_pairs=8, options={"pairing": "preceding"})  # the generator's pairing
    sightings = [{**s, "client_id": f"blunder-{i}"} for i, s in enumerate(night.doc["sightings"])]
    index = 2 * BAD_PAIR + 1  # the document alternates Polaris, star
    planned = sightings[index]["target"]
    sightings[index]["target"] = sightings[1]["target"]
    body = {"instrument_id": ins.json()["id"], "method": "arc_length", "title": "arc night, wrong star",
            "site": night.doc["site"], "started_at": sightings[0]["utc"], "options": night.doc["options"]}
    sid = api_client.post("/api/v1/sessions", json=body, headers=h_obs).json()["id"]
    url = f"/api/v1/sessions/{sid}"
    assert api_client.post(f"{url}/sightings", json=sightings, headers=h_obs).status_code == 201
    v1 = api_client.post(f"{url}/reduce", json={"options": {}}, headers=h_obs).json()
    assert api_client.patch(url, json={"status": "submitted"}, headers=h_obs).status_code == 200
    rows = api_client.get(f"{url}/sightings").json()
    return {"seeded": seeded, "sid": sid, "rows": rows, "index": index, "planned": planned, "v1": v1,
            "night": night, "instrument_id": ins.json()["id"], "h_sup": h_sup}


def _versions(server_url, sid, h):
    return httpx.get(f"{server_url}/api/v1/sessions/{sid}/reductions", headers=h, timeout=30).json()


def test_rejections_exclude_and_restore(new_context, blunder, server_url, test_output):
    b = blunder
    sid, index = b["sid"], b["index"]
    bad_id = b["rows"][index]["id"]
    v1 = b["v1"]["report"]
    # the server rejected the wrong pair and named the star the generator really sighted
    (rej,) = v1["rejected"]
    assert rej["index"] == index and rej["identified_as"]["hip"] == int(b["planned"].split()[1])
    # without that pair Δ is the generator's mean d − K of the others
    truth = np.delete(b["night"].truth_diff_arcsec, BAD_PAIR).mean()
    assert v1["pointing_error_arcsec"] == pytest.approx(truth, abs=0.01)

    page = new_context(viewport=DESK).new_page()
    sign_in(page, f"/review/session.html?id={sid}", b["seeded"].supervisor)
    rows = page.locator("#rejections-table tbody tr")
    assert rows.count() == 1
    cells = [c.inner_text() for c in rows.first.locator("td").all()]
    ident = rej["identified_as"]
    assert cells[:5] == [str(index), rej["target"], f"{rej['residual_arcsec']:.2f}", rej["reason"],
                         f"HIP {ident['hip']} {ident['name']} ({ident['residual_arcsec']:.2f}″)"]
    # the session's verdicts: the rejected pair is not in Δ or σ, so within the limits; no history
    arc = page.locator("#verdicts-table tr[data-quantity='arc_delta']")
    want_spec = "out" if abs(v1["pointing_error_arcsec"]) > 30 or v1["sigma_arcsec"] > 30 else "in"
    assert arc.locator(".verdict-spec").get_attribute("data-verdict") == want_spec == "in"
    assert arc.locator(".verdict-control").get_attribute("data-verdict") == "not_enough_history"
    # submitted: frozen, no exclude / restore control
    assert page.locator("#exclusion-frozen").is_visible()
    assert page.locator("button.exclude-btn, button.exclude-rejected").count() == 0
    page.screenshot(path=str(test_output / "review-rejections.png"), full_page=True)
    page.fill("#comment", "a wrong star in pair 4: exclude it")
    page.click("#return")
    page.wait_for_selector("#exclusion-form", state="attached")
    page.wait_for_selector("body[data-ready='1']")
    assert page.locator("#status").inner_text() == "returned"

    # exclude from the rejection's row: the reason comes filled in with the suggestion
    page.click("#rejections-table button.exclude-rejected")
    assert page.locator("#exclusion-form").is_visible()
    assert f"HIP {ident['hip']}" in page.locator("#exclusion-reason").input_value()
    reason = f"wrong star: HIP {ident['hip']} was sighted"
    page.fill("#exclusion-reason", reason)
    page.click("#exclusion-confirm")
    page.wait_for_selector(f"#sightings-table tr.excluded[data-id='{bad_id}']")
    page.wait_for_selector("body[data-ready='1']")
    assert reason in page.locator(f"#sightings-table tr[data-id='{bad_id}']").inner_text()
    assert "exclude" in page.locator("#audit-table").inner_text()
    versions = _versions(server_url, sid, b["h_sup"])
    v2 = versions[-1]
    assert [v["version"] for v in versions] == [1, 2] and bad_id not in v2["sighting_ids"]
    # the same pairs as the rejection left: the same Δ, nothing left to reject
    assert v2["report"]["n_pairs"] == v1["n_pairs"]
    assert v2["report"]["pointing_error_arcsec"] == pytest.approx(v1["pointing_error_arcsec"], abs=1e-9)
    assert v2["report"].get("rejected", []) == []
    assert page.locator("#rejections-none").is_visible()
    assert "\nv2 (" in page.locator("#provenance").inner_text()
    page.screenshot(path=str(test_output / "review-excluded.png"), full_page=True)

    # restore from the sightings table: no reason, nothing sent
    page.click(f"#sightings-table button.restore-btn[data-id='{bad_id}']")
    page.click("#exclusion-confirm")
    assert page.locator("#exclusion-msg").inner_text() == "A reason is required."
    assert len(_versions(server_url, sid, b["h_sup"])) == 2
    page.fill("#exclusion-reason", "checked the field book: keep the reading on record")
    page.click("#exclusion-confirm")
    page.wait_for_selector(f"#sightings-table button.exclude-btn[data-id='{bad_id}']")
    page.wait_for_selector("body[data-ready='1']")
    versions = _versions(server_url, sid, b["h_sup"])
    assert [v["version"] for v in versions] == [1, 2, 3]
    assert versions[-1]["report"]["rejected"] == v1["rejected"]
    assert page.locator("#rejections-table tbody tr").count() == 1
    assert "checked the field book" in page.locator("#audit-table").inner_text()


def test_observer_sees_rejections_without_controls_in_chinese(new_context, blunder, server_url, api_client,
                                                              api_token):
    b = blunder
    page = new_context(viewport=DESK, locale="zh-CN").new_page()
    sign_in(page, f"/review/session.html?id={b['sid']}", b["seeded"].observer)
    assert page.locator("#rejections h2").inner_text() == "平差剔除的读数"
    assert page.locator("#session-verdicts h2").inner_text() == "本时段的结论"
    assert page.locator("#rejections-table tbody tr").count() == 1
    assert page.locator("button.exclude-btn, button.restore-btn, button.exclude-rejected").count() == 0
    untranslated = page.evaluate("() => window.starcalI18n.untranslatedKeys('zh-CN')")
    assert [k for k in untranslated if k.startswith("review.")] == []
    # the server refuses observers too
    h_obs = {"Authorization": f"Bearer {api_token(*b['seeded'].observer)}"}
    r = httpx.post(f"{server_url}/api/v1/review/sessions/{b['sid']}/sightings/{b['rows'][1]['id']}/exclusion",
                   json={"excluded": True, "reason": "mine"}, headers=h_obs)
    assert r.status_code == 403

    # the history page (submitted and approved sessions): two verdicts for the instrument,
    # control not judged (one session)
    url = f"{server_url}/api/v1/sessions/{b['sid']}"
    if httpx.get(url, headers=h_obs).json()["status"] != "submitted":
        assert httpx.patch(url, json={"status": "submitted"}, headers=h_obs).status_code == 200
    sign_in(page, f"/review/index.html?instrument_id={b['instrument_id']}", b["seeded"].observer)
    page.wait_for_selector("#verdict-control")
    summary = api_client.get("/api/v1/history/summary", params={"instrument_id": b["instrument_id"]}).json()
    assert summary["in_spec"] is True and summary["in_control"] is None
    assert page.locator("#verdict").get_attribute("data-ok") == "true"
    assert page.locator("#verdict-control").get_attribute("data-ok") == "null"
