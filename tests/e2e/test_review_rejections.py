"""Rejected readings and exclude / restore on the session review page, in Chromium.

An arc-length night from the independent atco13 generator with one star sighting entered under
another star's name (the wrong-star blunder). Its stored reduction carries the report's
top-level ``rejected`` list (that pair, with the suggested identification: the star the
generator really sighted). While submitted the session is frozen (the page says so and offers
no control); once the supervisor returns it, they exclude the reading from the rejection's row
(a reason is required; a new reduction version), then restore it from the sightings table;
observers get no such controls. The history page shows both verdicts.
"""

from __future__ import annotations

import httpx
import numpy as np
import pytest
from generators.arc_truth import make_night
from review_seed import seeded_once, sign_in, store_report_version

DESK = {"width": 1280, "height": 1100}
LIMITS = {"arc_pointing_error_max_arcsec": 30.0, "arc_sigma_max_arcsec": 30.0}
BAD_PAIR = 3  # the star reading of this pair is entered under pair 0's star


@pytest.fixture(scope="module")
def blunder(server, server_url, api_client, make_user, api_token):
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
    rows = api_client.get(f"/api/v1/sessions/{sid}/sightings").json()
    bad = [p for p in v1["report"]["pairs"] if p["star_utc"][:19] == rows[index]["utc"][:19]][0]
    rejected = [{"index": index, "target": rows[index]["target"], "residual_arcsec": bad["residual_arcsec"],
                 "reason": "pair residual beyond 3σ of the others",
                 "identified_as": {"hip": int(planned.split()[1]), "name": "", "residual_arcsec": 0.8}}]
    version = store_report_version(server, sid, {**v1["report"], "rejected": rejected}, v1["sighting_ids"])
    assert version == 2
    return {"seeded": seeded, "sid": sid, "rows": rows, "index": index, "planned": planned, "v1": v1,
            "rejected": rejected[0], "night": night, "instrument_id": ins.json()["id"], "h_sup": h_sup}


def _versions(server_url, sid, h):
    return httpx.get(f"{server_url}/api/v1/sessions/{sid}/reductions", headers=h, timeout=30).json()


def test_rejections_exclude_and_restore(new_context, blunder, server_url, test_output):
    b = blunder
    sid, index = b["sid"], b["index"]
    bad_id = b["rows"][index]["id"]
    page = new_context(viewport=DESK).new_page()
    sign_in(page, f"/review/session.html?id={sid}", b["seeded"].supervisor)
    # submitted: frozen, no exclude / restore control
    assert page.locator("#exclusion-frozen").is_visible()
    assert page.locator("button.exclude-btn, button.exclude-rejected").count() == 0
    page.fill("#comment", "a wrong star in pair 4: exclude it")
    page.click("#return")
    page.wait_for_selector("#exclusion-form", state="attached")
    page.wait_for_selector("body[data-ready='1']")
    assert page.locator("#status").inner_text() == "returned"
    rows = page.locator("#rejections-table tbody tr")
    assert rows.count() == 1
    cells = [c.inner_text() for c in rows.first.locator("td").all()]
    rej = b["rejected"]
    assert cells[:5] == [str(index), rej["target"], f"{rej['residual_arcsec']:.2f}", rej["reason"],
                         f"{b['planned']} (0.80″)"]
    # the session's verdicts: the wrong pair drives |Δ| over the instrument's 30″; too little history
    v1 = b["v1"]["report"]
    arc = page.locator("#verdicts-table tr[data-quantity='arc_delta']")
    want_spec = "out" if abs(v1["pointing_error_arcsec"]) > 30 or v1["sigma_arcsec"] > 30 else "in"
    assert want_spec == "out"
    assert arc.locator(".verdict-spec").get_attribute("data-verdict") == want_spec
    assert arc.locator(".verdict-control").get_attribute("data-verdict") == "not_enough_history"
    page.screenshot(path=str(test_output / "review-rejections.png"), full_page=True)

    # exclude from the rejection's row: the reason comes filled in with the suggestion
    page.click("#rejections-table button.exclude-rejected")
    assert page.locator("#exclusion-form").is_visible()
    assert b["planned"] in page.locator("#exclusion-reason").input_value()
    page.fill("#exclusion-reason", f"wrong star: {b['planned']} was sighted")
    page.click("#exclusion-confirm")
    page.wait_for_selector(f"#sightings-table tr.excluded[data-id='{bad_id}']")
    page.wait_for_selector("body[data-ready='1']")
    row_text = page.locator(f"#sightings-table tr[data-id='{bad_id}']").inner_text()
    assert f"wrong star: {b['planned']} was sighted" in row_text
    assert "exclude" in page.locator("#audit-table").inner_text()
    versions = _versions(server_url, sid, b["h_sup"])
    v3 = versions[-1]
    assert [v["version"] for v in versions] == [1, 2, 3] and bad_id not in v3["sighting_ids"]
    assert v3["report"]["n_pairs"] == v1["n_pairs"] - 1
    # without the wrong pair Δ is the generator's mean d − K of the other pairs
    truth = np.delete(b["night"].truth_diff_arcsec, BAD_PAIR).mean()
    assert v3["report"]["pointing_error_arcsec"] == pytest.approx(truth, abs=0.01)
    r3 = v3["report"]
    spec3 = "out" if abs(r3["pointing_error_arcsec"]) > 30 or r3["sigma_arcsec"] > 30 else "in"
    arc = page.locator("#verdicts-table tr[data-quantity='arc_delta']")
    assert arc.locator(".verdict-spec").get_attribute("data-verdict") == spec3 == "in"
    assert "\nv3 (" in page.locator("#provenance").inner_text()
    page.screenshot(path=str(test_output / "review-excluded.png"), full_page=True)

    # restore from the sightings table: no reason, nothing sent
    page.click(f"#sightings-table button.restore-btn[data-id='{bad_id}']")
    page.click("#exclusion-confirm")
    assert page.locator("#exclusion-msg").inner_text() == "A reason is required."
    assert len(_versions(server_url, sid, b["h_sup"])) == 3
    page.fill("#exclusion-reason", "checked the field book: planned star after all")
    page.click("#exclusion-confirm")
    page.wait_for_selector(f"#sightings-table button.exclude-btn[data-id='{bad_id}']")
    page.wait_for_selector("body[data-ready='1']")
    versions = _versions(server_url, sid, b["h_sup"])
    assert [v["version"] for v in versions] == [1, 2, 3, 4]
    assert versions[-1]["report"]["pointing_error_arcsec"] == v1["pointing_error_arcsec"]
    assert "checked the field book" in page.locator("#audit-table").inner_text()


def test_observer_sees_rejections_without_controls_in_chinese(new_context, blunder, server_url, api_client,
                                                              api_token):
    b = blunder
    page = new_context(viewport=DESK, locale="zh-CN").new_page()
    sign_in(page, f"/review/session.html?id={b['sid']}", b["seeded"].observer)
    assert page.locator("#rejections h2").inner_text() == "平差剔除的读数"
    assert page.locator("#session-verdicts h2").inner_text() == "本时段的结论"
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
    assert page.locator("#verdict").get_attribute("data-ok") == str(summary["in_spec"]).lower()
    assert summary["in_control"] is None
    assert page.locator("#verdict-control").get_attribute("data-ok") == "null"
