"""Review bundle, approve/return with a comment, and the CSV/JSON exports, on SQLite and
PostgreSQL, checked against the stored sightings and reports (the arc-length night comes from
the independent atco13 generator)."""

from __future__ import annotations

import csv
import io

import pytest
from generators.arc_truth import make_night

S = "/api/v1/sessions"


@pytest.fixture(scope="module")
def session(api):
    night = make_night(5, n_pairs=6)
    body = {"method": "arc_length", "title": "export night", "site": night.doc["site"],
            "started_at": night.doc["sightings"][0]["utc"]}
    sid = api.client.post(S, json=body, headers=api.h("observer")).json()["id"]
    rows = [{**s, "client_id": f"x-{i}"} for i, s in enumerate(night.doc["sightings"])]
    r = api.client.post(f"{S}/{sid}/sightings", json=rows, headers=api.h("observer"))
    assert r.status_code == 201, r.text
    return sid, r.json()


def _csv(text: str) -> list[dict]:
    assert text.startswith("\ufeff")
    return list(csv.DictReader(io.StringIO(text[1:])))


def test_results_export_needs_a_reduction(api, session):
    sid, _ = session
    r = api.client.get(f"/api/v1/exports/sessions/{sid}.csv", params={"part": "results"},
                       headers=api.h("observer"))
    assert r.status_code == 409 and r.json()["detail"][0]["field"] == "part"


def test_review_flow_bundle_and_audit(api, session):
    sid, stored = session
    obs, sup = api.h("observer"), api.h("supervisor")
    excluded = stored[3]["id"]
    r = api.client.patch(f"{S}/{sid}/sightings/{excluded}", json={"excluded": True, "reason": "wind gust"},
                         headers=obs)
    assert r.status_code == 200, r.text
    assert api.client.post(f"{S}/{sid}/reduce", json={"options": {}}, headers=obs).status_code == 201
    assert api.client.patch(f"{S}/{sid}", json={"status": "submitted"}, headers=obs).status_code == 200

    b = api.client.get(f"/api/v1/review/sessions/{sid}", headers=obs).json()
    assert b["can_review"] is False and b["viewer"]["role"] == "observer"
    assert [s["id"] for s in b["sightings"]] == [s["id"] for s in stored]
    assert [s["exclusion_reason"] for s in b["sightings"] if s["excluded"]] == ["wind gust"]
    assert b["reduction"]["version"] == 1 and excluded not in b["reduction"]["sighting_ids"]
    actions = [(a["entity"], a["action"]) for a in b["audit"]]
    assert ("sessions", "create") in actions and ("sightings", "exclude") in actions
    assert ("reductions", "create") in actions and ("sessions", "status:submitted") in actions
    created = [a for a in b["audit"] if (a["entity"], a["action"]) == ("sightings", "create")]
    # one entry per stored batch, naming every sighting it stored (each once)
    assert sorted(i for a in created for i in a["after"]["ids"]) == sorted(s["id"] for s in stored)
    assert all(a["after"]["count"] == len(a["after"]["ids"]) for a in created)
    assert api.client.get(f"/api/v1/review/sessions/{sid}", headers=sup).json()["can_review"] is True

    d = f"/api/v1/review/sessions/{sid}/decision"
    assert api.client.post(d, json={"decision": "approve", "comment": "ok"}, headers=obs).status_code == 403
    r = api.client.post(d, json={"decision": "approve", "comment": ""}, headers=sup)
    assert r.status_code == 422 and r.json()["detail"][0]["field"].endswith("comment")
    r = api.client.post(d, json={"decision": "return", "comment": "pair 4 looks odd: re-reduce"}, headers=sup)
    assert r.status_code == 200 and r.json()["status"] == "returned"
    assert r.json()["review_comment"] == "pair 4 looks odd: re-reduce"
    assert api.client.post(f"{S}/{sid}/reduce", json={"options": {}}, headers=obs).status_code == 201
    assert api.client.patch(f"{S}/{sid}", json={"status": "submitted"}, headers=obs).status_code == 200
    r = api.client.post(d, json={"decision": "approve", "comment": "fine now"}, headers=sup)
    assert r.status_code == 200 and r.json()["status"] == "approved"
    assert api.client.post(d, json={"decision": "return", "comment": "no"}, headers=sup).status_code == 409
    b = api.client.get(f"/api/v1/review/sessions/{sid}", headers=obs).json()
    assert b["immutable"] is True and [v["version"] for v in b["versions"]] == [1, 2]
    statuses = [a["after"]["status"] for a in b["audit"] if a["action"].startswith("status:")]
    assert statuses == ["submitted", "returned", "submitted", "approved"]
    assert b["names"]["observer"] == "observer"


def test_session_exports(api, session):
    sid, stored = session
    h = api.h("observer")
    j = api.client.get(f"/api/v1/exports/sessions/{sid}.json", headers=h)
    assert j.status_code == 200 and "attachment" in j.headers["content-disposition"]
    data = j.json()
    assert data["format"] == "starcal-session-export/1"
    assert [r["version"] for r in data["reductions"]] == [1, 2]
    report = data["reduction"]["report"]

    rows = _csv(api.client.get(f"/api/v1/exports/sessions/{sid}.csv", headers=h).text)
    assert [int(r["id"]) for r in rows] == [s["id"] for s in stored]
    assert [r["excluded"] for r in rows].count("true") == 1
    for r, s in zip(rows, stored, strict=True):
        assert float(r["azimuth_deg"]) == s["azimuth_deg"] and float(r["elevation_deg"]) == s["elevation_deg"]
        assert r["target"] == s["target"]

    res = _csv(api.client.get(f"/api/v1/exports/sessions/{sid}.csv", params={"part": "results"},
                              headers=h).text)
    assert len(res) == len(report["pairs"]) == report["n_pairs"]
    assert [float(r["residual_arcsec"]) for r in res] == [p["residual_arcsec"] for p in report["pairs"]]
    checks = api.client.get(f"/api/v1/exports/sessions/{sid}.csv", params={"part": "checks"}, headers=h)
    assert checks.status_code == 200 and checks.text.splitlines()[0].lstrip("\ufeff").startswith("rule")
    r = api.client.get(f"/api/v1/exports/sessions/{sid}.csv", params={"part": "nope"}, headers=h)
    assert r.status_code == 422


def test_history_exports_match_the_stored_report(api, session):
    sid, _ = session
    h = api.h("supervisor")
    report = api.client.get(f"/api/v1/review/sessions/{sid}", headers=h).json()["reduction"]["report"]
    got_csv = api.client.get("/api/v1/exports/history.csv", params={"method": "arc_length"}, headers=h)
    rows = _csv(got_csv.text)
    mine = [r for r in rows if int(r["session_id"]) == sid]
    assert len(mine) == 1
    assert float(mine[0]["pointing_error_arcsec"]) == report["pointing_error_arcsec"]
    assert float(mine[0]["sigma_arcsec"]) == report["sigma_arcsec"]
    assert mine[0]["reduction_version"] == "2" and mine[0]["observer"] == "observer"
    js = api.client.get("/api/v1/exports/history.json", headers=h).json()
    got = [r for r in js["rows"] if r["session_id"] == sid][0]
    assert got["pointing_error_arcsec"] == report["pointing_error_arcsec"] and got["status"] == "approved"
    pointing = api.client.get("/api/v1/history/pointing", params={"instrument_id": 1}, headers=h)
    assert pointing.status_code == 200
    assert api.client.get("/api/v1/exports/history.csv").status_code == 401
