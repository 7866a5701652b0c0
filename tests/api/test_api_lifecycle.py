"""The record's lifecycle over REST, on SQLite and PostgreSQL (issue 12).

Submitted is frozen (the observer withdraws to edit), approval pins a stored reduction of
the current sightings and its report's SHA-256, four eyes (own session, own station key made
for someone else; an admin's reasoned override, audited), and the context frozen at submission.
"""

from __future__ import annotations

import hashlib
import itertools
import json
from types import SimpleNamespace

import pytest
from generators.arc_truth import make_night
from starcal.db import models as m
from starcal.db import users

BASE = "/api/v1/sessions"
_n = itertools.count(1)


@pytest.fixture(scope="module")
def night():
    return make_night(5, n_pairs=6)


def recorded(api, night, who="observer", headers=None, reduce=True, **extra):
    """A session of ``who`` with the night's sightings (optionally reduced); its URL."""
    h = headers or api.h(who)
    r = api.client.post(BASE, json={"method": "arc_length", "title": "lifecycle", "site": night.doc["site"],
                                    **extra}, headers=h)
    assert r.status_code == 201, r.text
    url = f"{BASE}/{r.json()['id']}"
    tag = f"lc{next(_n)}"
    sightings = [{**s, "client_id": f"{tag}-{i}"} for i, s in enumerate(night.doc["sightings"])]
    assert api.client.post(f"{url}/sightings", json=sightings, headers=h).status_code == 201
    if reduce:
        assert api.client.post(f"{url}/reduce", json={}, headers=h).status_code == 201
    return url


def patch(api, url, who, **body):
    return api.client.patch(url, json=body, headers=api.h(who))


def audit_of(api, url):
    sid = int(url.rsplit("/", 1)[1])
    return api.client.get("/api/v1/audit", params={"entity": "sessions", "entity_id": sid},
                          headers=api.h("admin")).json()


def test_a_submitted_session_takes_no_writes_until_withdrawn(api, night):
    url = recorded(api, night)
    assert patch(api, url, "observer", status="submitted").status_code == 200
    sid = api.client.get(f"{url}/sightings", headers=api.h("observer")).json()[0]["id"]
    attempts = (
        ("patch", url, {"eop": {"dut1_s": 0.1}}),
        ("patch", url, {"options": {"skip_bad": True}}),
        ("patch", url, {"title": "renamed"}),
        ("patch", f"{url}/sightings/{sid}", {"excluded": True, "reason": "afterthought"}),
        ("post", f"{url}/reduce", {}),
        ("post", f"{url}/sightings", {**night.doc["sightings"][0], "client_id": "late-one"}),
    )
    for method, path, body in attempts:
        r = getattr(api.client, method)(path, json=body, headers=api.h("observer"))
        assert r.status_code == 409, (method, path, r.text)
        assert "withdraw" in r.json()["detail"][0]["message"]
    s = api.client.get(url, headers=api.h("observer")).json()
    assert (s["eop"], s["options"], s["title"], s["n_sightings"], s["n_reductions"]) == \
        (None, {}, "lifecycle", len(night.doc["sightings"]), 1)

    r = patch(api, url, "observer", status="draft")  # withdraw
    assert r.status_code == 200 and r.json()["status"] == "draft" and r.json()["frozen_context"] is None
    withdrawn = audit_of(api, url)[0]
    assert withdrawn["action"] == "status:draft" and withdrawn["username"] == "observer"
    assert withdrawn["before"]["status"] == "submitted" and withdrawn["after"]["status"] == "draft"
    r = api.client.patch(f"{url}/sightings/{sid}", json={"excluded": True, "reason": "cloud"},
                         headers=api.h("observer"))
    assert r.status_code == 200
    assert patch(api, url, "observer", status="submitted").status_code == 200  # resubmit
    assert patch(api, url, "observer2", status="draft").status_code == 403  # not theirs


def test_approval_needs_a_reduction_of_the_current_sightings_and_pins_it(api, night):
    bare = recorded(api, night, reduce=False)
    assert patch(api, bare, "observer", status="submitted").status_code == 200
    r = patch(api, bare, "supervisor", status="approved")
    assert r.status_code == 409 and "no stored reduction" in r.json()["detail"][0]["message"]

    url = recorded(api, night)
    rows = api.client.get(f"{url}/sightings", headers=api.h("observer")).json()
    api.client.patch(f"{url}/sightings/{rows[0]['id']}", json={"excluded": True, "reason": "gust"},
                     headers=api.h("observer")).raise_for_status()
    assert patch(api, url, "observer", status="submitted").status_code == 200
    r = patch(api, url, "supervisor", status="approved")
    assert r.status_code == 409 and "current sightings" in r.json()["detail"][0]["message"]
    assert api.client.get(url, headers=api.h("observer")).json()["status"] == "submitted"

    assert patch(api, url, "observer", status="draft").status_code == 200
    assert api.client.post(f"{url}/reduce", json={}, headers=api.h("observer")).status_code == 201
    assert patch(api, url, "observer", status="submitted").status_code == 200
    r = patch(api, url, "supervisor", status="approved")
    assert r.status_code == 200, r.text
    out = r.json()
    report = api.client.get(f"{url}/reductions/2", headers=api.h("observer")).json()["report"]
    digest = hashlib.sha256(json.dumps(report, sort_keys=True, separators=(",", ":"),
                                       ensure_ascii=False).encode("utf-8")).hexdigest()
    assert out["approved_reduction_version"] == 2 and out["approved_report_sha256"] == digest
    with api.database.session() as s:
        stored = s.get(m.ObservationSession, out["id"])
        assert (stored.approved_reduction_version, stored.approved_report_sha256) == (2, digest)

    assert api.client.post(f"{url}/reduce", json={}, headers=api.h("supervisor")).status_code == 409
    bundle = api.client.get(f"/api/v1/review/sessions/{out['id']}", headers=api.h("observer")).json()
    assert bundle["approved"] == {"version": 2, "report_sha256": digest, "verified": True}
    assert bundle["reduction"]["version"] == 2 and [v["version"] for v in bundle["versions"]] == [1, 2]


def test_four_eyes_own_session_and_own_station_key(api, night):
    own = recorded(api, night, who="supervisor")
    assert patch(api, own, "supervisor", status="submitted").status_code == 200
    r = patch(api, own, "supervisor", status="approved")
    assert r.status_code == 403 and "own session" in r.json()["detail"][0]["message"]
    d = f"/api/v1/review/sessions/{own.rsplit('/', 1)[1]}/decision"
    r = api.client.post(d, json={"decision": "approve", "comment": "mine"}, headers=api.h("supervisor"))
    assert r.status_code == 403
    r = patch(api, own, "supervisor", status="approved", override_reason="no one else on site")
    assert r.status_code == 403  # only admins override
    assert patch(api, own, "admin", status="approved").status_code == 200  # another pair of eyes

    # a key the supervisor made for the observer (written to the database directly: how keys
    # are minted through the API is the accounts' business)
    with api.database.session() as s:
        sup = SimpleNamespace(user_id=api.users["supervisor"], username="supervisor", api_key_id=None)
        row, key = users.create_api_key(s, sup, s.get(m.User, api.users["observer"]), "station 9",
                                       scope="account")  # it reduces too, not only ingests
        prefix = row.prefix
        s.commit()
    via_key = recorded(api, night, headers={"X-API-Key": key})
    assert patch(api, via_key, "observer", status="submitted").status_code == 200
    r = patch(api, via_key, "supervisor", status="approved")
    assert r.status_code == 403 and prefix in r.json()["detail"][0]["message"]
    assert api.client.get(via_key, headers=api.h("observer")).json()["status"] == "submitted"
    assert patch(api, via_key, "admin", status="approved").status_code == 200


def test_admin_override_needs_a_reason_and_is_audited(api, night):
    url = recorded(api, night, who="admin")
    assert patch(api, url, "admin", status="submitted").status_code == 200
    r = patch(api, url, "admin", status="approved")
    assert r.status_code == 403 and "override_reason" in r.json()["detail"][0]["message"]
    r = patch(api, url, "admin", status="approved", override_reason="  ")
    assert r.status_code == 422 and r.json()["detail"][0]["field"].endswith("override_reason")
    sid = url.rsplit("/", 1)[1]
    r = api.client.post(f"/api/v1/review/sessions/{sid}/decision", headers=api.h("admin"),
                        json={"decision": "approve", "comment": "checked twice",
                              "override_reason": "single-person station, signed off by phone"})
    assert r.status_code == 200 and r.json()["status"] == "approved", r.text
    entry = next(e for e in audit_of(api, url) if e["action"] == "four-eyes-override")
    assert entry["username"] == "admin"
    assert entry["after"]["reason"] == "single-person station, signed off by phone"
    assert entry["after"]["rules"] == ["this is your own session"]


def test_the_register_edited_later_leaves_a_submitted_document_alone(api, night):
    site = night.doc["site"]
    h = api.h("supervisor")
    sr = api.client.post("/api/v1/sites", json={"name": f"Frozen site {next(_n)}", **site}, headers=h)
    bp = api.client.post("/api/v1/base-points", json={
        "name": f"Frozen base {next(_n)}", "latitude_deg": site["latitude_deg"],
        "longitude_deg": site["longitude_deg"], "height_m": site.get("height_m", 0.0)}, headers=h)
    assert sr.status_code == 201 and bp.status_code == 201, (sr.text, bp.text)
    url = recorded(api, night, site_id=sr.json()["id"], base_point_id=bp.json()["id"],
                   options={"skip_bad_sightings": False}, eop={"dut1_s": 0.1})
    assert patch(api, url, "observer", status="submitted").status_code == 200
    before = api.client.get(f"{url}/document", headers=h).json()
    s = api.client.get(url, headers=h).json()
    ctx = s["frozen_context"]
    assert s["register_changed"] is False
    assert ctx["site"]["latitude_deg"] == site["latitude_deg"] and ctx["catalog_id"] == s["catalog_id"]
    assert ctx["options"] == {"skip_bad_sightings": False} and ctx["eop"] == {"dut1_s": 0.1}
    assert "eop_upload" in ctx

    lat = site["latitude_deg"] + 1.0
    assert api.client.patch(f"/api/v1/sites/{sr.json()['id']}", json={"latitude_deg": lat},
                            headers=h).status_code == 200
    assert api.client.patch(f"/api/v1/base-points/{bp.json()['id']}", json={"latitude_deg": lat},
                            headers=h).status_code == 200
    assert api.client.get(f"{url}/document", headers=h).json() == before
    assert api.client.get(url, headers=h).json()["register_changed"] is True
    assert patch(api, url, "supervisor", status="approved").status_code == 200
    assert api.client.get(f"{url}/document", headers=h).json() == before
    bundle = api.client.get(f"/api/v1/review/sessions/{url.rsplit('/', 1)[1]}", headers=h).json()
    assert bundle["session"]["register_changed"] is True

    draft = recorded(api, night, reduce=False, site_id=sr.json()["id"])
    assert api.client.get(f"{draft}/document", headers=h).json()["site"]["latitude_deg"] == lat
