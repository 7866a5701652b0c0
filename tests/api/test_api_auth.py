"""Accounts, tokens, station keys and the role of every write (SQLite and PostgreSQL)."""

from __future__ import annotations

import itertools

import jwt
import pytest
from sqlalchemy import select
from starcal.db import models as m

_n = itertools.count()


def uniq(prefix: str) -> str:
    return f"{prefix}-{next(_n)}"


def test_token_endpoint(api):
    c = api.client
    r = c.post("/api/v1/auth/token", data={"username": "observer", "password": api.passwords["observer"]})
    assert r.status_code == 200
    body = r.json()
    assert body["token_type"] == "bearer" and body["expires_in_s"] == api.settings.token_ttl_s
    claims = jwt.decode(body["access_token"], api.app.state.secret_key, algorithms=["HS256"])
    assert claims["sub"] == str(api.users["observer"])
    me = c.get("/api/v1/auth/me", headers={"Authorization": f"Bearer {body['access_token']}"})
    assert me.status_code == 200 and me.json()["username"] == "observer" and me.json()["role"] == "observer"

    r = c.post("/api/v1/auth/token", data={"username": "observer", "password": "wrong-password"})
    assert r.status_code == 401 and r.json()["detail"][0]["field"] == "password"
    r = c.post("/api/v1/auth/token", data={"username": "nobody", "password": "whatever1"})
    assert r.status_code == 401
    r = c.post("/api/v1/auth/token", json={"username": "observer", "password": api.passwords["observer"]})
    assert r.status_code == 422  # OAuth2 wants a form, and says which field is missing
    assert {d["field"] for d in r.json()["detail"]} >= {"username", "password"}


@pytest.mark.parametrize("header", [
    {}, {"Authorization": "Bearer not-a-jwt"}, {"Authorization": "Basic b2JzZXJ2ZXI6eA=="},
    {"X-API-Key": "sk_000000000000_guess"}, {"X-API-Key": "garbage"},
])
def test_no_or_bad_credentials_is_401(api, header):
    for path in ("/api/v1/sessions", "/api/v1/catalogs", "/api/v1/auth/me"):
        r = api.client.get(path, headers=header)
        assert r.status_code == 401, (path, header)
        assert r.json()["detail"][0]["message"]
    assert api.client.get("/api/v1/health").status_code == 200  # the one open endpoint


def test_expired_tampered_and_disabled_tokens(api):
    from starcal.api.security import make_token

    key = api.app.state.secret_key
    expired = make_token(key, api.users["observer"], "observer", -10)
    forged = make_token("another-secret-key-0123456789abcdef", api.users["admin"], "admin", 3600)
    for token in (expired, forged):
        r = api.client.get("/api/v1/auth/me", headers={"Authorization": f"Bearer {token}"})
        assert r.status_code == 401
    # a disabled account's token stops working at once
    r = api.client.post("/api/v1/users", json={"username": uniq("temp"), "password": "temp-pass-1"},
                        headers=api.h("admin"))
    assert r.status_code == 201
    uid = r.json()["id"]
    token = make_token(key, uid, r.json()["username"], 3600)
    assert api.client.get("/api/v1/auth/me", headers={"Authorization": f"Bearer {token}"}).status_code == 200
    r = api.client.patch(f"/api/v1/users/{uid}", json={"active": False}, headers=api.h("admin"))
    assert r.status_code == 200 and r.json()["active"] is False
    assert api.client.get("/api/v1/auth/me", headers={"Authorization": f"Bearer {token}"}).status_code == 401


def test_station_key_lifecycle(api):
    c = api.client
    r = c.post("/api/v1/api-keys", json={"name": "station A", "user_id": api.users["observer"]},
               headers=api.h("admin"))
    assert r.status_code == 201, r.text
    created = r.json()
    key = created["key"]
    assert key.startswith("sk_") and created["prefix"] in key
    with api.database.session() as s:
        row = s.get(m.ApiKey, created["id"])
        assert row.key_hash != key and key not in row.key_hash and len(row.key_hash) == 64
    listed = c.get("/api/v1/api-keys", headers=api.h("supervisor")).json()
    assert all("key" not in k for k in listed)  # shown once, never again
    kh = {"X-API-Key": key}
    assert c.get("/api/v1/auth/me", headers=kh).json()["username"] == "observer"
    r = c.post("/api/v1/sessions", json={"method": "time_angle", "title": "station"}, headers=kh)
    assert r.status_code == 201 and r.json()["observer_id"] == api.users["observer"]
    sid = r.json()["id"]
    log = c.get("/api/v1/audit", params={"entity": "sessions", "entity_id": sid},
                headers=api.h("supervisor")).json()
    assert log[0]["api_key_id"] == created["id"] and log[0]["username"] == "observer"
    # keys cannot mint keys or accounts, and an observer's key cannot act as a supervisor
    assert c.post("/api/v1/api-keys", json={"name": "x"}, headers=kh).status_code == 403
    assert c.post("/api/v1/instruments", json={"kind": "theodolite", "serial": uniq("s")},
                  headers=kh).status_code == 403
    # only admins make keys for someone else
    for user in ("admin", "observer"):
        r = c.post("/api/v1/api-keys", json={"name": "x", "user_id": api.users[user]},
                   headers=api.h("supervisor"))
        assert r.status_code == 403, user
    # revoked: 401 at once, the row stays
    r = c.delete(f"/api/v1/api-keys/{created['id']}", headers=api.h("admin"))
    assert r.status_code == 200 and r.json()["revoked_at"]
    assert c.get("/api/v1/auth/me", headers=kh).status_code == 401
    assert c.get("/api/v1/sessions", headers=kh).status_code == 401
    # a wrong secret with a real prefix is refused too
    other = c.post("/api/v1/api-keys", json={"name": "station B"}, headers=api.h("admin")).json()
    forged = other["key"][:-4] + ("AAAA" if not other["key"].endswith("AAAA") else "BBBB")
    assert c.get("/api/v1/auth/me", headers={"X-API-Key": forged}).status_code == 401
    assert c.get("/api/v1/auth/me", headers={"X-API-Key": other["key"]}).status_code == 200


def _fixtures(api):
    """Rows the matrix writes against: a session of observer2, an instrument, a site."""
    c = api.client
    sess = c.post("/api/v1/sessions", json={"method": "arc_length"}, headers=api.h("observer2")).json()
    inst = c.post("/api/v1/instruments", json={"kind": "total_station", "serial": uniq("TS")},
                  headers=api.h("supervisor")).json()
    site = c.post("/api/v1/sites", json={"name": uniq("site"), "latitude_deg": 40, "longitude_deg": 116},
                  headers=api.h("observer")).json()
    return sess, inst, site


CSV = "hip,name,ra_deg,dec_deg,mag\n11767,Polaris,37.95,89.26,2.0\n"

#: (method, path template, body factory, lowest role allowed)
WRITES = [
    ("post", "/api/v1/users", lambda: {"username": uniq("u"), "password": "password-1"}, "admin"),
    ("patch", "/api/v1/users/{observer2}", lambda: {"full_name": "Obs Two"}, "admin"),
    ("post", "/api/v1/api-keys", lambda: {"name": uniq("key")}, "supervisor"),
    ("post", "/api/v1/instruments", lambda: {"kind": "theodolite", "serial": uniq("T")}, "supervisor"),
    ("patch", "/api/v1/instruments/{inst}", lambda: {"notes": uniq("n")}, "supervisor"),
    ("post", "/api/v1/sites", lambda: {"name": uniq("s"), "latitude_deg": 1, "longitude_deg": 2},
     "observer"),
    ("patch", "/api/v1/sites/{site}", lambda: {"notes": uniq("n")}, "supervisor"),
    ("post", "/api/v1/base-points", lambda: {"name": uniq("bp"), "latitude_deg": 39.9,
                                             "longitude_deg": 116.3}, "supervisor"),
    ("post", "/api/v1/campaigns", lambda: {"name": uniq("c")}, "supervisor"),
    ("post", "/api/v1/catalogs", lambda: {"name": uniq("cat"), "format": "csv", "content": CSV},
     "supervisor"),
    ("post", "/api/v1/eop", lambda: {"content": "not an IERS file"}, "supervisor"),
    ("post", "/api/v1/sessions", lambda: {"method": "arc_length"}, "observer"),
    ("patch", "/api/v1/sessions/{sess}", lambda: {"notes": uniq("n")}, "owner"),
    ("post", "/api/v1/sessions/{sess}/sightings",
     lambda: {"target": "Vega", "azimuth_deg": 10, "elevation_deg": 50, "client_id": uniq("c")}, "owner"),
    ("post", "/api/v1/reductions", lambda: {"method": "arc_length", "sightings": [
        {"target": "Polaris", "azimuth_deg": 0, "elevation_deg": 40}]}, "observer"),
]
RANK = {"anonymous": 0, "observer": 1, "supervisor": 2, "admin": 3}


@pytest.mark.parametrize("who", ["anonymous", "observer", "supervisor", "admin"])
def test_each_role_against_each_write(api, who):
    sess, inst, site = _fixtures(api)
    ids = {"sess": sess["id"], "inst": inst["id"], "site": site["id"], "observer2": api.users["observer2"]}
    headers = {} if who == "anonymous" else api.h(who)
    for method, template, body, lowest in WRITES:
        path = template.format(**ids)
        r = getattr(api.client, method)(path, json=body(), headers=headers)
        need = "supervisor" if lowest == "owner" else lowest  # `who` never owns observer2's session
        if who == "anonymous":
            expected = {401}
        elif RANK[who] >= RANK[need]:
            # allowed: done, or refused for its content (a bad EOP file, a reduction's input)
            expected = {200, 201} if "/eop" not in path and "/reductions" not in path else {200, 422}
        else:
            expected = {403}
        assert r.status_code in expected, (who, method, path, r.status_code, r.text)
        assert r.headers["content-type"].startswith("application/json")


def test_observers_write_only_their_own_sessions(api):
    c = api.client
    own = c.post("/api/v1/sessions", json={"method": "arc_length"}, headers=api.h("observer")).json()
    r = c.post("/api/v1/sessions", json={"method": "arc_length", "observer_id": api.users["observer2"]},
               headers=api.h("observer"))
    assert r.status_code == 403
    r = c.post("/api/v1/sessions", json={"method": "arc_length", "observer_id": api.users["observer2"]},
               headers=api.h("supervisor"))
    assert r.status_code == 201 and r.json()["observer_id"] == api.users["observer2"]
    assert c.patch(f"/api/v1/sessions/{own['id']}", json={"notes": "mine"},
                   headers=api.h("observer")).status_code == 200
    assert c.patch(f"/api/v1/sessions/{own['id']}", json={"notes": "yours"},
                   headers=api.h("observer2")).status_code == 403
    assert c.patch(f"/api/v1/sessions/{own['id']}", json={"review_comment": "ok"},
                   headers=api.h("observer")).status_code == 403
    with api.database.session() as s:
        assert s.scalar(select(m.ObservationSession.notes).where(
            m.ObservationSession.id == own["id"])) == "mine"
