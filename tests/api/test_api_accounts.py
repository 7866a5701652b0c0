"""Accounts: revocable tokens, own password change, the last admin, station-key scopes,
sign-in throttling, audit and timing (SQLite and PostgreSQL)."""

from __future__ import annotations

import itertools
import statistics
import time

import pytest
from sqlalchemy import select
from starcal.api import login
from starcal.db import models as m

_n = itertools.count()


def uniq(prefix: str) -> str:
    return f"{prefix}-{next(_n)}"


def sign_in(api, username: str, password: str):
    return api.client.post("/api/v1/auth/token", data={"username": username, "password": password})


def bearer(token: str) -> dict:
    return {"Authorization": f"Bearer {token}"}


def me(api, headers) -> int:
    return api.client.get("/api/v1/auth/me", headers=headers).status_code


def new_user(api, role: str = "observer", password: str = "first-pass-1") -> tuple[int, str]:
    name = uniq(role)
    r = api.client.post("/api/v1/users", json={"username": name, "password": password, "role": role},
                        headers=api.h("admin"))
    assert r.status_code == 201, r.text
    return r.json()["id"], name


class FakeClock:
    def __init__(self):
        self.now = 1000.0

    def __call__(self) -> float:
        return self.now


@pytest.fixture
def fresh_sign_in(api):
    """A new throttle for this test (the module's app keeps its own), on a fake clock."""
    fresh = login.SignIn(api.settings)
    clock = FakeClock()
    fresh.throttle.clock = clock
    kept = api.app.state.sign_in
    api.app.state.sign_in = fresh
    yield fresh, clock
    api.app.state.sign_in = kept


def test_logout_ends_every_earlier_token(api, fresh_sign_in):
    uid, name = new_user(api)
    first = sign_in(api, name, "first-pass-1").json()["access_token"]
    second = sign_in(api, name, "first-pass-1").json()["access_token"]
    assert me(api, bearer(first)) == me(api, bearer(second)) == 200
    assert api.client.post("/api/v1/auth/logout", headers=bearer(first)).status_code == 204
    assert me(api, bearer(first)) == me(api, bearer(second)) == 401
    third = sign_in(api, name, "first-pass-1").json()["access_token"]
    assert me(api, bearer(third)) == 200


def test_changing_your_password_needs_the_old_one_and_ends_old_tokens(api, fresh_sign_in):
    uid, name = new_user(api)
    old = sign_in(api, name, "first-pass-1").json()["access_token"]
    url = "/api/v1/auth/password"
    r = api.client.post(url, json={"current_password": "not-it-at-all", "new_password": "second-pass-2"},
                        headers=bearer(old))
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "current_password"
    r = api.client.post(url, json={"current_password": "first-pass-1", "new_password": "short"},
                        headers=bearer(old))
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "new_password"
    assert me(api, bearer(old)) == 200  # refused changes change nothing
    r = api.client.post(url, json={"current_password": "first-pass-1", "new_password": "second-pass-2"},
                        headers=bearer(old))
    assert r.status_code == 204
    assert me(api, bearer(old)) == 401
    assert sign_in(api, name, "first-pass-1").status_code == 401
    assert sign_in(api, name, "second-pass-2").status_code == 200


@pytest.mark.parametrize("change", [{"role": "supervisor"}, {"password": "admin-set-pass-9"},
                                    {"active": False}])
def test_admin_changes_end_the_users_tokens(api, fresh_sign_in, change):
    uid, name = new_user(api)
    token = sign_in(api, name, "first-pass-1").json()["access_token"]
    # a change that changes nothing keeps the tokens
    assert api.client.patch(f"/api/v1/users/{uid}", json={"full_name": "Same Person"},
                            headers=api.h("admin")).status_code == 200
    assert me(api, bearer(token)) == 200
    assert api.client.patch(f"/api/v1/users/{uid}", json=change, headers=api.h("admin")).status_code == 200
    assert me(api, bearer(token)) == 401


def test_reactivation_does_not_revive_old_tokens(api, fresh_sign_in):
    uid, name = new_user(api)
    token = sign_in(api, name, "first-pass-1").json()["access_token"]
    for active in (False, True):
        r = api.client.patch(f"/api/v1/users/{uid}", json={"active": active}, headers=api.h("admin"))
        assert r.status_code == 200 and r.json()["active"] is active
    assert me(api, bearer(token)) == 401
    assert sign_in(api, name, "first-pass-1").status_code == 200


def test_the_last_active_admin_stays(api):
    admin = api.users["admin"]
    for change, field in (({"role": "supervisor"}, "role"), ({"active": False}, "active")):
        r = api.client.patch(f"/api/v1/users/{admin}", json=change, headers=api.h("admin"))
        assert r.status_code == 409 and r.json()["detail"][0]["field"] == field, r.text
    with api.database.session() as s:
        row = s.get(m.User, admin)
        assert row.role == "admin" and row.active
    # with a second admin the first may step down; the second then cannot
    other, _ = new_user(api, role="admin")
    r = api.client.patch(f"/api/v1/users/{other}", json={"active": False}, headers=api.h("admin"))
    assert r.status_code == 200
    assert api.client.patch(f"/api/v1/users/{admin}", json={"role": "supervisor"},
                            headers=api.h("admin")).status_code == 409
    assert api.client.patch(f"/api/v1/users/{other}", json={"active": True},
                            headers=api.h("admin")).status_code == 200
    r = api.client.patch(f"/api/v1/users/{other}", json={"role": "observer"}, headers=api.h("admin"))
    assert r.status_code == 200 and r.json()["role"] == "observer"


def _key(api, scope: str, who: str = "admin", user: str = "observer") -> dict:
    r = api.client.post("/api/v1/api-keys", json={"name": uniq("st"), "user_id": api.users[user],
                                                  "scope": scope}, headers=api.h(who))
    assert r.status_code == 201, r.text
    assert r.json()["scope"] == scope
    return {"X-API-Key": r.json()["key"]}


SIGHTING = {"target": "Vega", "azimuth_deg": 10.0, "elevation_deg": 50.0}


def test_ingest_keys_record_their_own_sessions_only(api):
    c, kh = api.client, _key(api, "ingest")
    assert c.get("/api/v1/catalogs", headers=kh).status_code == 200
    assert c.get("/api/v1/time", headers=kh).status_code == 200
    own = c.post("/api/v1/sessions", json={"method": "arc_length"}, headers=kh)
    assert own.status_code == 201 and own.json()["observer_id"] == api.users["observer"]
    url = f"/api/v1/sessions/{own.json()['id']}"
    assert c.post(f"{url}/sightings", json=SIGHTING, headers=kh).status_code == 201
    assert c.get(f"{url}/sightings", headers=kh).status_code == 200
    other = c.post("/api/v1/sessions", json={"method": "arc_length"}, headers=api.h("observer2")).json()
    r = c.post(f"/api/v1/sessions/{other['id']}/sightings", json=SIGHTING, headers=kh)
    assert r.status_code == 403
    for method, path, body in (("patch", url, {"notes": "x"}), ("post", f"{url}/reduce", {}),
                               ("post", "/api/v1/sites", {"name": uniq("s"), "latitude_deg": 1,
                                                          "longitude_deg": 2}),
                               ("get", "/api/v1/audit", None)):
        r = getattr(c, method)(path, headers=kh, **({"json": body} if body is not None else {}))
        assert r.status_code == 403 and "ingest" in r.json()["detail"][0]["message"], (method, path)


def test_a_supervisors_ingest_key_cannot_write_for_others(api):
    c, kh = api.client, _key(api, "ingest", who="supervisor", user="supervisor")
    r = c.post("/api/v1/sessions", json={"method": "arc_length", "observer_id": api.users["observer"]},
               headers=kh)
    assert r.status_code == 403
    theirs = c.post("/api/v1/sessions", json={"method": "arc_length"}, headers=api.h("observer")).json()
    assert c.post(f"/api/v1/sessions/{theirs['id']}/sightings", json=SIGHTING,
                  headers=kh).status_code == 403
    # the supervisor's own bearer token still may
    assert c.post(f"/api/v1/sessions/{theirs['id']}/sightings", json=SIGHTING,
                  headers=api.h("supervisor")).status_code == 201


def test_read_keys_only_read_and_no_key_exceeds_its_account(api):
    c, kh = api.client, _key(api, "read")
    assert c.get("/api/v1/sessions", headers=kh).status_code == 200
    r = c.post("/api/v1/sessions", json={"method": "arc_length"}, headers=kh)
    assert r.status_code == 403 and "read" in r.json()["detail"][0]["message"]
    full = _key(api, "account")  # an observer's key with all its account's rights: still an observer
    assert c.post("/api/v1/instruments", json={"kind": "theodolite", "serial": uniq("T")},
                  headers=full).status_code == 403
    assert c.get("/api/v1/audit", headers=full).status_code == 403
    r = c.post("/api/v1/api-keys", json={"name": "x", "scope": "everything"}, headers=api.h("admin"))
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "scope"


def test_throttle_backs_off_per_username_with_retry_after(api, fresh_sign_in):
    sign_in_state, clock = fresh_sign_in
    uid, name = new_user(api)
    free = api.settings.login_free_failures_per_user
    for _ in range(free + 1):
        assert sign_in(api, name, "wrong-password").status_code == 401
    r = sign_in(api, name, "first-pass-1")  # even the right password waits
    assert r.status_code == 429 and r.headers["Retry-After"] == "1"
    assert r.json()["detail"][0]["field"] == "username"
    clock.now += 1.01
    assert sign_in(api, name, "wrong-password").status_code == 401
    r = sign_in(api, name, "wrong-password")
    assert r.status_code == 429 and r.headers["Retry-After"] == "2"  # doubled
    clock.now += 2.01
    assert sign_in(api, name, "wrong-password").status_code == 401
    assert sign_in(api, name, "wrong-password").headers["Retry-After"] == "4"
    clock.now += 4.01
    assert sign_in(api, name, "first-pass-1").status_code == 200  # success clears the name
    assert sign_in(api, name, "wrong-password").status_code == 401
    # other users are not held up by one user's failures (the client limit is higher)
    assert sign_in(api, "observer", api.passwords["observer"]).status_code == 200


def test_throttle_per_client_across_usernames(api, fresh_sign_in):
    sign_in_state, clock = fresh_sign_in
    free = api.settings.login_free_failures_per_client
    for i in range(free + 1):
        assert sign_in(api, uniq("nobody"), "guess-1").status_code == 401, i
    r = sign_in(api, uniq("nobody"), "guess-1")
    assert r.status_code == 429 and int(r.headers["Retry-After"]) >= 1
    assert sign_in(api, "observer", api.passwords["observer"]).status_code == 429  # same client
    clock.now += api.settings.login_max_backoff_s + 1
    assert sign_in(api, "observer", api.passwords["observer"]).status_code == 200


def test_sign_ins_are_audited(api, fresh_sign_in):
    uid, name = new_user(api)
    ghost = uniq("ghost")
    assert sign_in(api, name, "first-pass-1").status_code == 200
    assert sign_in(api, name, "wrong-password").status_code == 401
    assert sign_in(api, ghost, "wrong-password").status_code == 401
    with api.database.session() as s:
        rows = s.scalars(select(m.AuditEntry).where(m.AuditEntry.action.in_(("login", "login_failed")))
                         .order_by(m.AuditEntry.id)).all()
    mine = [(r.action, r.user_id, r.after["username"], r.after.get("reason")) for r in rows
            if r.after["username"] in (name, ghost)]
    assert mine == [("login", uid, name, None), ("login_failed", uid, name, "wrong password"),
                    ("login_failed", None, ghost, "unknown user")]
    assert all(r.after["client"] for r in rows)


def test_unknown_users_take_as_long_as_wrong_passwords(api, fresh_sign_in, monkeypatch):
    """No username enumeration by timing: an unknown name costs the same argon2 work.

    With a hasher of realistic cost (tens of ms), the median time of a wrong password for a
    real user and of an unknown user must agree within a factor of 2 (before the dummy hash
    they differed by a factor of ~100)."""
    from argon2 import PasswordHasher
    from starcal.db import security

    monkeypatch.setattr(security, "_HASHER", PasswordHasher(time_cost=3, memory_cost=32768,
                                                            parallelism=1))
    uid, name = new_user(api, password="timing-pass-1")
    fresh = login.SignIn(api.settings.model_copy(update={"login_free_failures_per_user": 10**6,
                                                         "login_free_failures_per_client": 10**6}))
    api.app.state.sign_in = fresh  # fresh_sign_in puts the module's back afterwards
    sign_in(api, uniq("warm"), "x-password")  # the dummy hash is made on first use
    known, unknown = [], []
    for _ in range(9):
        for sample, user in ((known, name), (unknown, uniq("nobody"))):
            t0 = time.perf_counter()
            assert sign_in(api, user, "wrong-password").status_code == 401
            sample.append(time.perf_counter() - t0)
    ratio = statistics.median(unknown) / statistics.median(known)
    assert 0.5 < ratio < 2.0, (statistics.median(known), statistics.median(unknown))


def test_disabled_and_unknown_users_are_checked_against_a_hash(monkeypatch):
    seen = []
    monkeypatch.setattr(login, "verify_password", lambda h, p: seen.append(h) or False)
    disabled = login.Account(7, "x", False, "real-hash", 0)
    assert login.check_password(None, "pw") is False
    assert login.check_password(disabled, "pw") is False
    assert len(seen) == 2 and all(h.startswith("$argon2id$") for h in seen)
