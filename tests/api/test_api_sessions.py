"""Sessions, sightings and stored reductions over REST, on SQLite and PostgreSQL.

The readings come from the independent atco13 generator (tests/generators/arc_truth.py);
the stored reduction must equal the stateless one and `starcal reduce` on the same document.
"""

from __future__ import annotations

import io
import json
from contextlib import redirect_stdout

import pytest
from generators.arc_truth import make_night
from sqlalchemy import func, select
from starcal.db import models as m

BASE = "/api/v1/sessions"


@pytest.fixture(scope="module")
def night():
    return make_night(3, n_pairs=6)


def new_session(api, who="observer", **extra):
    body = {"method": "arc_length", "title": "test night", **extra}
    r = api.client.post(BASE, json=body, headers=api.h(who))
    assert r.status_code == 201, r.text
    return r.json()


def with_ids(sightings, tag):
    return [{**s, "client_id": f"{tag}-{i}"} for i, s in enumerate(sightings)]


def count(api, model, **where):
    with api.database.session() as s:
        q = select(func.count()).select_from(model)
        for k, v in where.items():
            q = q.where(getattr(model, k) == v)
        return s.scalar(q)


def test_sightings_are_stored_exactly_as_sent(api, night):
    sess = new_session(api)
    sent = with_ids(night.doc["sightings"], "exact")
    r = api.client.post(f"{BASE}/{sess['id']}/sightings", json=sent, headers=api.h("observer"))
    assert r.status_code == 201, r.text
    out = r.json()
    assert [o["client_id"] for o in out] == [s["client_id"] for s in sent]
    assert all(o["stored_now"] for o in out)
    listed = api.client.get(f"{BASE}/{sess['id']}/sightings", headers=api.h("observer")).json()
    for got, want in zip(listed, sent, strict=True):
        assert got["raw"] == want  # the JSON as sent, every float bit for bit
        assert got["azimuth_deg"] == want["azimuth_deg"]
        assert got["elevation_deg"] == want["elevation_deg"]
        assert got["utc"] == want["utc"]  # microseconds kept, UTC
        assert got["excluded"] is False


def test_answer_is_each_record_as_listed(api, night):
    """The POST answer (new rows, rows already stored, repeats within the batch, a single
    object) is field for field what GET .../sightings lists through SightingOut, in its
    key order, and the batch leaves one audit entry naming every id it stored."""
    sess = new_session(api)
    url = f"{BASE}/{sess['id']}/sightings"
    h = api.h("observer")
    sent = with_ids(night.doc["sightings"][:6], "ans")
    sent[1] = {**sent[1], "azimuth_deg": 73, "utc": "2024-05-02T05:00:00.123456+08:00"}
    sent[2] = {**sent[2], "excluded": True, "exclusion_reason": "cloud", "group": "g1"}
    sent[3] = {k: v for k, v in sent[3].items() if k != "client_id"}
    first = api.client.post(url, json=sent[:4], headers=h)
    assert first.status_code == 201, first.text
    mixed = api.client.post(url, json=[sent[0], sent[4], sent[4], sent[5], sent[2]], headers=h)
    assert mixed.status_code == 201, mixed.text
    single = api.client.post(url, json=sent[5], headers=h)
    assert single.status_code == 200
    listed = {o["id"]: o for o in api.client.get(url, headers=h).json()}
    assert len(listed) == 6
    for answer, stored_now in ((first.json(), [True] * 4),
                               (mixed.json(), [False, True, False, True, False]),
                               ([single.json()], [False])):
        assert [o["stored_now"] for o in answer] == stored_now
        for o in answer:
            want = {**listed[o["id"]], "stored_now": o["stored_now"]}
            assert o == want and list(o) == list(want)
    assert listed[first.json()[1]["id"]]["utc"] == "2024-05-01T21:00:00.123456Z"
    assert listed[first.json()[1]["id"]]["azimuth_deg"] == 73.0
    assert [o["id"] for o in mixed.json()][:3] == [first.json()[0]["id"], mixed.json()[1]["id"],
                                                   mixed.json()[1]["id"]]
    log = api.client.get("/api/v1/audit", params={"entity": "sightings"},
                         headers=api.h("supervisor")).json()
    batches = [e for e in log if e["action"] == "create" and e["after"]["session_id"] == sess["id"]]
    assert [e["after"]["ids"] for e in batches] == [
        [o["id"] for o in mixed.json() if o["stored_now"]], [o["id"] for o in first.json()]]
    assert all(e["username"] == "observer" and e["entity_id"] == e["after"]["ids"][0]
               and e["after"]["count"] == len(e["after"]["ids"]) for e in batches)


def test_single_sighting_and_retries_store_once(api, night):
    sess = new_session(api)
    url = f"{BASE}/{sess['id']}/sightings"
    one = {**night.doc["sightings"][0], "client_id": "only-one"}
    first = api.client.post(url, json=one, headers=api.h("observer"))
    assert first.status_code == 201 and first.json()["stored_now"] is True
    again = api.client.post(url, json={**one, "azimuth_deg": 1.0}, headers=api.h("observer"))
    assert again.status_code == 200
    assert again.json()["id"] == first.json()["id"]
    assert again.json()["azimuth_deg"] == one["azimuth_deg"]  # the stored record, not the retry
    batch = with_ids(night.doc["sightings"][:5], "batch")
    r1 = api.client.post(url, json=batch, headers=api.h("observer"))
    r2 = api.client.post(url, json=batch + [batch[0]], headers=api.h("observer"))
    assert r1.status_code == 201 and r2.status_code == 200
    assert [o["id"] for o in r2.json()] == [o["id"] for o in r1.json()] + [r1.json()[0]["id"]]
    assert count(api, m.Sighting, session_id=sess["id"]) == 6


def test_batch_with_one_bad_sighting_stores_nothing(api, night):
    sess = new_session(api)
    batch = with_ids(night.doc["sightings"][:4], "half")
    batch[2] = {**batch[2], "elevation_deg": 95.0}
    r = api.client.post(f"{BASE}/{sess['id']}/sightings", json=batch, headers=api.h("observer"))
    assert r.status_code == 422
    assert r.json()["detail"][0]["field"] == "sightings[2].elevation_deg"
    batch[2] = {**batch[2], "elevation_deg": 40.0, "target": "Polarix"}
    r = api.client.post(f"{BASE}/{sess['id']}/sightings", json=batch, headers=api.h("observer"))
    assert r.status_code == 422
    assert r.json()["detail"][0]["field"] == "sightings[2].target"
    assert "Polaris" in r.json()["detail"][0]["message"]
    assert count(api, m.Sighting, session_id=sess["id"]) == 0


def test_reduce_stores_versions_equal_to_stateless_and_cli(api, night, tmp_path):
    sess = new_session(api, site=night.doc.get("site"))
    url = f"{BASE}/{sess['id']}"
    api.client.post(f"{url}/sightings", json=with_ids(night.doc["sightings"], "red"),
                    headers=api.h("observer")).raise_for_status()
    r1 = api.client.post(f"{url}/reduce", json={}, headers=api.h("observer"))
    assert r1.status_code == 201, r1.text
    v1 = r1.json()
    assert v1["version"] == 1 and v1["method"] == "arc_length"
    assert len(v1["sighting_ids"]) == len(night.doc["sightings"])
    assert v1["provenance"] == v1["report"]["provenance"]

    doc = api.client.get(f"{url}/document", headers=api.h("observer")).json()
    stateless = api.client.post("/api/v1/reductions", json=doc, headers=api.h("observer"))
    assert stateless.status_code == 200, stateless.text
    assert stateless.json() == v1["report"]

    from starcal.cli import main

    path = tmp_path / "night.json"
    path.write_text(json.dumps(doc))
    buf = io.StringIO()
    with redirect_stdout(buf):
        assert main(["reduce", str(path), "--json"]) == 0
    assert json.loads(buf.getvalue()) == v1["report"]

    # exclude one star reading: a new version uses one pair fewer; the reading is unchanged
    listed = api.client.get(f"{url}/sightings", headers=api.h("observer")).json()
    star = listed[1]
    r = api.client.patch(f"{url}/sightings/{star['id']}", json={"excluded": True},
                         headers=api.h("observer"))
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "reason"
    r = api.client.patch(f"{url}/sightings/{star['id']}",
                         json={"excluded": True, "reason": "cloud on the star"},
                         headers=api.h("observer"))
    assert r.status_code == 200
    got = r.json()
    assert got["excluded"] and got["exclusion_reason"] == "cloud on the star"
    assert got["excluded_by_id"] == api.users["observer"]
    assert (got["azimuth_deg"], got["elevation_deg"], got["raw"]) == (
        star["azimuth_deg"], star["elevation_deg"], star["raw"])
    r2 = api.client.post(f"{url}/reduce", json={"options": {}}, headers=api.h("observer"))
    assert r2.status_code == 201, r2.text
    v2 = r2.json()
    assert v2["version"] == 2
    assert star["id"] not in v2["sighting_ids"]
    assert len(v2["sighting_ids"]) == len(v1["sighting_ids"]) - 1
    assert v2["report"]["n_pairs"] == v1["report"]["n_pairs"] - 1
    versions = api.client.get(f"{url}/reductions", headers=api.h("supervisor")).json()
    assert [v["version"] for v in versions] == [1, 2]
    assert api.client.get(f"{url}/reductions/2", headers=api.h("observer")).json()["id"] == v2["id"]
    assert api.client.get(f"{url}/reductions/9", headers=api.h("observer")).status_code == 404


def test_reduction_failing_midway_stores_nothing(api, night, monkeypatch):
    sess = new_session(api)
    url = f"{BASE}/{sess['id']}"
    api.client.post(f"{url}/sightings", json=with_ids(night.doc["sightings"], "mid"),
                    headers=api.h("observer")).raise_for_status()
    before_audit = count(api, m.AuditEntry)

    from starcal.db import reductions as reductions_db

    real_audit = reductions_db.audit

    def failing_audit(db, actor, action, obj, *args, **kwargs):
        if obj.__tablename__ == "reductions":
            db.flush()  # the reduction row is in the transaction when this fails
            raise RuntimeError("disk full")
        return real_audit(db, actor, action, obj, *args, **kwargs)

    monkeypatch.setattr(reductions_db, "audit", failing_audit)
    r = api.client.post(f"{url}/reduce", json={}, headers=api.h("observer"))
    assert r.status_code == 500
    monkeypatch.undo()
    assert count(api, m.Reduction, session_id=sess["id"]) == 0
    assert count(api, m.AuditEntry) == before_audit

    # a reducer that raises (bad input, or a crash on a degenerate input) stores nothing: 4xx
    from starcal.errors import InputError
    from starcal.reductions import arc_length

    def refuses(doc, ctx):
        raise InputError("pair 3 has no Polaris reading", "sightings[5].target")

    def crashes(doc, ctx):
        raise ZeroDivisionError("float division by zero")

    for reducer, field in ((refuses, "sightings[5].target"), (crashes, "sightings")):
        monkeypatch.setattr(arc_length, "reduce", reducer)
        r = api.client.post(f"{url}/reduce", json={}, headers=api.h("observer"))
        assert r.status_code == 422, r.text
        assert r.json()["detail"][0]["field"] == field
        monkeypatch.undo()
    assert count(api, m.Reduction, session_id=sess["id"]) == 0
    r = api.client.post(f"{url}/reduce", json={}, headers=api.h("observer"))
    assert r.status_code == 201 and r.json()["version"] == 1


def test_workflow_and_immutability_after_approval(api, night):
    sess = new_session(api)
    url = f"{BASE}/{sess['id']}"
    obs, sup = api.h("observer"), api.h("supervisor")
    assert api.client.patch(url, json={"status": "submitted"}, headers=obs).status_code == 409  # empty
    api.client.post(f"{url}/sightings", json=with_ids(night.doc["sightings"], "wf"),
                    headers=obs).raise_for_status()
    assert api.client.patch(url, json={"status": "approved"}, headers=obs).status_code == 409
    r = api.client.patch(url, json={"status": "submitted"}, headers=obs)
    assert r.status_code == 200 and r.json()["status"] == "submitted" and r.json()["submitted_at"]
    assert api.client.patch(url, json={"status": "approved"}, headers=obs).status_code == 403
    more = {**night.doc["sightings"][0], "client_id": "late"}
    assert api.client.post(f"{url}/sightings", json=more, headers=obs).status_code == 409
    r = api.client.patch(url, json={"status": "returned", "review_comment": "redo star 3"}, headers=sup)
    assert r.status_code == 200 and r.json()["review_comment"] == "redo star 3"
    assert r.json()["reviewed_by_id"] == api.users["supervisor"]
    api.client.post(f"{url}/reduce", json={}, headers=obs).raise_for_status()
    assert api.client.patch(url, json={"status": "submitted"}, headers=obs).status_code == 200
    r = api.client.patch(url, json={"status": "approved"}, headers=sup)
    assert r.status_code == 200 and r.json()["status"] == "approved"

    sid = api.client.get(f"{url}/sightings", headers=obs).json()[0]["id"]
    n_sightings = count(api, m.Sighting, session_id=sess["id"])
    for who in ("observer", "supervisor", "admin"):
        h = api.h(who)
        for method, path, body in (
            ("patch", url, {"title": "changed"}),
            ("patch", url, {"status": "returned"}),
            ("post", f"{url}/sightings", {**night.doc["sightings"][0], "client_id": f"x-{who}"}),
            ("patch", f"{url}/sightings/{sid}", {"excluded": True, "reason": "late change"}),
            ("post", f"{url}/reduce", {}),
        ):
            r = getattr(api.client, method)(path, json=body, headers=h)
            assert r.status_code == 409, (who, method, path, r.status_code, r.text)
            assert r.json()["detail"][0]["message"]
    assert count(api, m.Sighting, session_id=sess["id"]) == n_sightings
    assert count(api, m.Reduction, session_id=sess["id"]) == 1
    assert api.client.get(url, headers=obs).json()["title"] == "test night"


def test_every_write_is_audited_with_before_and_after(api, night):
    sess = new_session(api)
    url = f"{BASE}/{sess['id']}"
    api.client.patch(url, json={"title": "renamed", "temperature_c": 5.5},
                     headers=api.h("observer")).raise_for_status()
    log = api.client.get("/api/v1/audit", params={"entity": "sessions", "entity_id": sess["id"]},
                         headers=api.h("supervisor")).json()
    assert [e["action"] for e in log] == ["update", "create"]
    upd = log[0]
    assert upd["username"] == "observer" and upd["user_id"] == api.users["observer"]
    assert upd["before"]["title"] == "test night" and upd["after"]["title"] == "renamed"
    assert upd["before"]["temperature_c"] is None and upd["after"]["temperature_c"] == 5.5
    assert api.client.get("/api/v1/audit", headers=api.h("observer")).status_code == 403


def test_session_filters(api):
    s1 = new_session(api, started_at="2024-03-01T20:00:00Z")
    s2 = new_session(api, who="observer2", started_at="2024-03-05T20:00:00Z", method="time_angle")
    h = api.h("supervisor")
    ids = lambda **p: {s["id"] for s in api.client.get(BASE, params=p, headers=h).json()}  # noqa: E731
    both = ids(date_from="2024-03-01", date_to="2024-03-05")
    assert {s1["id"], s2["id"]} <= both
    assert s2["id"] not in ids(date_from="2024-03-01", date_to="2024-03-04")
    assert ids(observer_id=api.users["observer2"], date_from="2024-03-01", date_to="2024-03-31") == {s2["id"]}
    assert ids(method="time_angle", date_from="2024-03-01", date_to="2024-03-31") == {s2["id"]}
    r = api.client.get(BASE, params={"date_from": "March"}, headers=h)
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "date_from"


def test_station_does_its_whole_job_with_a_key(api, night):
    """Station software with only a key: session, sightings (with a retry), reduction, submit."""
    key = api.client.post("/api/v1/api-keys", json={"name": "station 7", "user_id": api.users["observer"],
                                                    "scope": "account"},
                          headers=api.h("admin")).json()["key"]
    c, kh = api.client, {"X-API-Key": key}
    site = night.doc.get("site")
    sess = c.post(BASE, json={"method": "arc_length", "title": "station 7 night", "site": site,
                              "temperature_c": 10.0}, headers=kh)
    assert sess.status_code == 201, sess.text
    url = f"{BASE}/{sess.json()['id']}"
    batch = with_ids(night.doc["sightings"], "st7")
    assert c.post(f"{url}/sightings", json=batch[:7], headers=kh).status_code == 201
    assert c.post(f"{url}/sightings", json=batch, headers=kh).status_code == 201  # resend all
    assert len(c.get(f"{url}/sightings", headers=kh).json()) == len(batch)
    red = c.post(f"{url}/reduce", json={}, headers=kh)
    assert red.status_code == 201 and red.json()["report"]["n_pairs"] >= 1
    assert c.patch(url, json={"status": "submitted"}, headers=kh).json()["status"] == "submitted"
    assert c.patch(url, json={"status": "approved"}, headers=kh).status_code == 403
    assert c.get(f"{url}/reductions", headers=kh).json()[0]["id"] == red.json()["id"]
