"""Excluding / restoring a sighting from the review page, and one session's verdicts, on SQLite
and PostgreSQL.

``POST /api/v1/review/sessions/{id}/sightings/{sighting_id}/exclusion``: supervisors only, a
reason required, audited, a new reduction version in the same transaction; a submitted session
is frozen (409) until it is returned, an approved one for good. The readings come
from the independent atco13 generator (tests/generators/arc_truth.py); the new Δ is checked
against the generator's true d − K of the pairs that remain.
"""

from __future__ import annotations

import numpy as np
import pytest
from generators.arc_truth import make_night
from sqlalchemy import func, select
from starcal.db import models as m


@pytest.fixture(scope="module")
def night():
    return make_night(4, n_pairs=8, options={"pairing": "preceding"})  # the generator's pairing


def _count(api, model, **where):
    with api.database.session() as s:
        q = select(func.count()).select_from(model)
        for k, v in where.items():
            q = q.where(getattr(model, k) == v)
        return s.scalar(q)


def _submitted(api, night, tag, returned=True):
    """A reduced, submitted session (returned by the supervisor unless ``returned`` is false)."""
    obs = api.h("observer")
    body = {"method": "arc_length", "title": tag, "site": night.doc["site"], "options": night.doc["options"]}
    r = api.client.post("/api/v1/sessions", json=body, headers=obs)
    sid = r.json()["id"]
    sightings = [{**s, "client_id": f"{tag}-{i}"} for i, s in enumerate(night.doc["sightings"])]
    api.client.post(f"/api/v1/sessions/{sid}/sightings", json=sightings, headers=obs).raise_for_status()
    v1 = api.client.post(f"/api/v1/sessions/{sid}/reduce", json={"options": {}}, headers=obs)
    assert v1.status_code == 201, v1.text
    r = api.client.patch(f"/api/v1/sessions/{sid}", json={"status": "submitted"}, headers=obs)
    assert r.status_code == 200, r.text
    if returned:
        r = api.client.post(f"/api/v1/review/sessions/{sid}/decision", headers=api.h("supervisor"),
                            json={"decision": "return", "comment": "check the rejected readings"})
        assert r.status_code == 200, r.text
    rows = api.client.get(f"/api/v1/sessions/{sid}/sightings", headers=obs).json()
    return sid, rows, v1.json()


def _url(sid, sighting_id):
    return f"/api/v1/review/sessions/{sid}/sightings/{sighting_id}/exclusion"


def test_exclude_and_restore_make_new_versions_with_the_reason_audited(api, night):
    sid, rows, v1 = _submitted(api, night, "exc")
    sup = api.h("supervisor")
    star_rows = [i for i, r in enumerate(rows) if r["target"] != rows[0]["target"]]
    j = 3  # the star reading of pair 4 (the document alternates Polaris, star)
    index = star_rows[j]
    target = rows[index]
    # observers may not; a reason is required; nothing changes meanwhile
    r = api.client.post(_url(sid, target["id"]), json={"excluded": True, "reason": "wrong star"},
                        headers=api.h("observer"))
    assert r.status_code == 403
    for body in ({"excluded": True}, {"excluded": True, "reason": "   "}):
        r = api.client.post(_url(sid, target["id"]), json=body, headers=sup)
        assert r.status_code == 422 and r.json()["detail"][0]["field"].endswith("reason"), r.text
    assert _count(api, m.Reduction, session_id=sid) == 1

    r = api.client.post(_url(sid, target["id"]), json={"excluded": True, "reason": "neighbour star sighted"},
                        headers=sup)
    assert r.status_code == 201, r.text
    got = r.json()
    assert got["sighting"]["excluded"] and got["sighting"]["exclusion_reason"] == "neighbour star sighted"
    assert got["sighting"]["excluded_by_id"] == api.users["supervisor"]
    assert got["sighting"]["raw"] == target["raw"]  # the reading itself never changes
    v2 = got["reduction"]
    assert v2["version"] == 2 and target["id"] not in v2["sighting_ids"]
    assert v2["report"]["n_pairs"] == v1["report"]["n_pairs"] - 1
    # Δ is the mean over the pairs that remain (v1's residuals are about v1's Δ), and the change
    # is the generator's: its true d − K without that pair against with it
    pairs = v1["report"]["pairs"]
    d1 = v1["report"]["pointing_error_arcsec"]
    others = [p["residual_arcsec"] for p in pairs if p["star_utc"][:19] != target["utc"][:19]]
    assert len(others) == len(pairs) - 1
    assert v2["report"]["pointing_error_arcsec"] == pytest.approx(d1 + np.mean(others), abs=1e-9)
    truth = night.truth_diff_arcsec
    want = np.delete(truth, j).mean() - truth.mean()
    got_change = v2["report"]["pointing_error_arcsec"] - v1["report"]["pointing_error_arcsec"]
    assert got_change == pytest.approx(want, abs=0.01) and abs(want) > 1  # the pair mattered

    r = api.client.post(_url(sid, target["id"]), json={"excluded": True, "reason": "again"}, headers=sup)
    assert r.status_code == 409 and r.json()["detail"][0]["field"] == "excluded"

    body = {"excluded": False, "reason": "it was the planned star"}
    r = api.client.post(_url(sid, target["id"]), json=body, headers=sup)
    assert r.status_code == 201, r.text
    v3 = r.json()["reduction"]
    assert v3["version"] == 3 and not r.json()["sighting"]["excluded"]
    assert v3["report"]["pointing_error_arcsec"] == v1["report"]["pointing_error_arcsec"]
    assert sorted(v3["sighting_ids"]) == sorted(v1["sighting_ids"])

    bundle = api.client.get(f"/api/v1/review/sessions/{sid}", headers=api.h("observer")).json()
    trail = [(a["action"], a["entity"], (a["after"] or {}).get("reason")) for a in bundle["audit"]
             if a["entity"] == "reductions" or (a["entity"] == "sightings" and a["action"] != "create")]
    assert trail == [("create", "reductions", None), ("exclude", "sightings", "neighbour star sighted"),
                     ("create", "reductions", None), ("include", "sightings", "it was the planned star"),
                     ("create", "reductions", None)]
    assert [v["version"] for v in bundle["versions"]] == [1, 2, 3]


def test_failed_reduction_stores_no_flag_and_no_version(api, night, monkeypatch):
    sid, rows, _ = _submitted(api, night, "fail")
    from starcal.errors import InputError
    from starcal.reductions import arc_length

    def refuses(doc, ctx):
        raise InputError.of("arc_pointing.no_pairs_fit", "sightings")

    monkeypatch.setattr(arc_length, "reduce", refuses)
    audit_before = _count(api, m.AuditEntry)
    r = api.client.post(_url(sid, rows[1]["id"]), json={"excluded": True, "reason": "cloud"},
                        headers=api.h("supervisor"))
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "sightings"
    monkeypatch.undo()
    assert _count(api, m.Reduction, session_id=sid) == 1
    assert _count(api, m.AuditEntry) == audit_before
    stored = api.client.get(f"/api/v1/sessions/{sid}/sightings", headers=api.h("observer")).json()
    assert not stored[1]["excluded"]


def test_wrong_sighting_and_approved_session(api, night):
    sid, rows, _ = _submitted(api, night, "appr", returned=False)
    other, other_rows, _ = _submitted(api, night, "other")
    sup = api.h("supervisor")
    r = api.client.post(_url(sid, other_rows[0]["id"]), json={"excluded": True, "reason": "x"}, headers=sup)
    assert r.status_code == 404 and r.json()["detail"][0]["field"] == "sighting_id"
    # submitted: frozen until returned (the records lifecycle); nothing is stored
    r = api.client.post(_url(sid, rows[1]["id"]), json={"excluded": True, "reason": "late"}, headers=sup)
    assert r.status_code == 409 and r.json()["detail"][0]["field"] == "status"
    assert not api.client.get(f"/api/v1/sessions/{sid}/sightings", headers=sup).json()[1]["excluded"]
    body = {"decision": "approve", "comment": "ok"}
    r = api.client.post(f"/api/v1/review/sessions/{sid}/decision", json=body, headers=sup)
    assert r.status_code == 200, r.text
    r = api.client.post(_url(sid, rows[1]["id"]), json={"excluded": True, "reason": "late"}, headers=sup)
    assert r.status_code == 409
    assert _count(api, m.Reduction, session_id=sid) == 1


def test_one_sessions_verdicts(api, night):
    """``GET /api/v1/history/sessions/{id}``: a session without history is not judged for control;
    against the instrument's limits it is (|Δ| limit below and above the generator's Δ)."""
    sup = api.h("supervisor")
    sid, _rows, v1 = _submitted(api, night, "verdict")
    delta = v1["report"]["pointing_error_arcsec"]
    sigma = v1["report"]["sigma_arcsec"]
    ins = api.client.post("/api/v1/instruments", json={"kind": "theodolite", "serial": "VERDICT-1",
                                                       "arc_pointing_error_max_arcsec": abs(delta) + 1,
                                                       "arc_sigma_max_arcsec": sigma / 2}, headers=sup).json()
    assert api.client.patch(f"/api/v1/sessions/{sid}", json={"instrument_id": ins["id"]},
                            headers=api.h("observer")).status_code == 200
    got = api.client.get(f"/api/v1/history/sessions/{sid}", headers=api.h("observer")).json()
    (arc,) = got["pointing"]
    assert arc["quantity"] == "arc_delta" and arc["value_arcsec"] == delta
    assert (arc["spec"], arc["spec_failed"]) == ("out", ["sigma"])
    assert arc["control"] == "not_enough_history" and arc["control_n"] == 0
    assert got["status"] == "returned" and got["reduction_version"] == 1
    r = api.client.get("/api/v1/history/sessions/99999999", headers=api.h("observer"))
    assert r.status_code == 404 and r.json()["detail"][0]["field"] == "session_id"
