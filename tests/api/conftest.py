"""API fixtures: an app on a fresh database per test module, run on SQLite and PostgreSQL.

``api`` gives a TestClient plus signed-in headers for each role: ``api.h("observer")``,
``api.h("observer2")``, ``api.h("supervisor")``, ``api.h("admin")``. PostgreSQL is required
(STARCAL_TEST_DATABASE_URL, default the local ``test`` database): unreachable means fail.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from functools import lru_cache

import pytest
from starcal.config import Settings
from starcal.db.session import Database

warnings.filterwarnings("ignore", message=".*httpx2.*")


def _cheap_argon2() -> None:
    """argon2id with minimal cost for the API tests (the server keeps RFC 9106 defaults,
    checked in tests/db): hashing at full cost takes ~0.5 s per login on a busy CI box."""
    from argon2 import PasswordHasher
    from starcal.db import security

    security._HASHER = PasswordHasher(time_cost=1, memory_cost=1024, parallelism=1)


_cheap_argon2()


def _check_every_report_against_the_published_schema() -> None:
    """Every report a reduction of this suite produces through the API is also checked against
    docs/schemas/starcal-report-1.json by an independent validator (jsonschema-rs), besides
    the server's own pydantic check: a report the schema would refuse fails its test."""
    import json
    from pathlib import Path

    import jsonschema_rs
    from starcal.services import reports

    path = Path(__file__).parents[2] / "docs" / "schemas" / "starcal-report-1.json"
    schema = json.loads(path.read_text())
    validator = jsonschema_rs.validator_for(schema)
    server_check = reports.validated

    def validated(report: dict) -> dict:
        report = server_check(report)
        errors = [f"{'/'.join(map(str, e.instance_path))}: {e.message}"
                  for e in validator.iter_errors(report)]
        assert not errors, f"report outside starcal-report/1: {errors[:5]}"
        return report

    reports.validated = validated


_check_every_report_against_the_published_schema()


def _check_every_error_answer_carries_a_code() -> None:
    """Every 4xx/5xx answer the suite's TestClients receive is ``{"detail": [...]}`` whose every
    item carries a ``code`` of starcal.messages and its ``params`` (so the apps can say it in
    the user's language) and its English ``message`` is exactly the code's template filled with
    the params (pydantic's refusals too). An answer without them fails the test that got it."""
    from starcal.messages import MESSAGES, render
    from starlette.testclient import TestClient

    original = TestClient.request

    def request(self, method, url, *args, **kwargs):
        answer = original(self, method, url, *args, **kwargs)
        if answer.status_code >= 400 and str(method).upper() != "HEAD" and answer.content:
            body = answer.json()
            detail = body.get("detail") if isinstance(body, dict) else None
            assert isinstance(detail, list) and detail, f"{method} {url} → {answer.status_code}: {body!r}"
            for item in detail:
                code, params = item.get("code"), item.get("params")
                assert code in MESSAGES and isinstance(params, dict), (
                    f"{method} {url} → {answer.status_code}: a problem without a known code: {item!r}")
                assert not (code == "request.invalid" and params.get("type") == "value_error"), (
                    f"{method} {url}: a validator raised a bare ValueError: {item!r}")
                assert render(code, params) == item["message"], (
                    f"{method} {url}: {code} {params} does not render to {item['message']!r}")
        return answer

    TestClient.request = request  # type: ignore[method-assign]


_check_every_error_answer_carries_a_code()

PASSWORDS = {
    "admin": "admin-secret-1",
    "supervisor": "super-secret-1",
    "observer": "observer-secret-1",
    "observer2": "observer-secret-2",
}
#: the default catalog is loaded this deep in tests (the server loads Hp <= 6.5)
TEST_CATALOG_MAX_MAG = 3.0


@dataclass
class Api:
    client: object
    app: object
    database: Database
    settings: Settings
    engine: str
    headers: dict = field(default_factory=dict)
    users: dict = field(default_factory=dict)
    passwords: dict = field(default_factory=lambda: dict(PASSWORDS))

    def h(self, who: str) -> dict:
        return self.headers[who]


@lru_cache
def password_hash(password: str) -> str:
    """argon2 costs ~0.5 s here: hash each test password once per process."""
    from starcal.db.security import hash_password

    return hash_password(password)


def make_api(url: str, data_dir, engine: str, **settings) -> Api:
    from fastapi.testclient import TestClient
    from starcal.api.app import create_app
    from starcal.api.security import make_token
    from starcal.db import audit as audit_db
    from starcal.db import models as m
    from starcal.db import users
    from starcal.db.bootstrap import bootstrap
    from starcal.db.migrate import upgrade

    st = Settings(data_dir=data_dir, database_url=url, secret_key="test-secret-key-0123456789abcdef",
                  admin_password=PASSWORDS["admin"], **settings)
    db = Database(url)
    upgrade(url)
    with db.session() as s:  # admin first, with the cached hash (bootstrap then leaves it)
        audit_db.create(s, None, m.User(username="admin", role="admin", full_name="Administrator",
                                    password_hash=password_hash(PASSWORDS["admin"])))
    bootstrap(db, admin_password=PASSWORDS["admin"], catalog_max_mag=TEST_CATALOG_MAX_MAG,
              migrate=False)
    with db.session() as s:
        ids = {"admin": users.get_user_by_name(s, "admin").id}
        for name, role in (("supervisor", "supervisor"), ("observer", "observer"),
                           ("observer2", "observer")):
            user = audit_db.create(s, None, m.User(username=name, role=role,
                                               password_hash=password_hash(PASSWORDS[name])))
            ids[name] = user.id
    app = create_app(st, db)
    client = TestClient(app, raise_server_exceptions=False)
    api = Api(client, app, db, st, engine, users=ids)
    for name in PASSWORDS:  # tokens as POST /api/v1/auth/token mints them (tested in test_api_auth)
        token = make_token(app.state.secret_key, ids[name], name, 3600)
        api.headers[name] = {"Authorization": f"Bearer {token}"}
    return api


@pytest.fixture(scope="module")
def db_url(scratch_db):
    return scratch_db


@pytest.fixture(scope="module")
def api(db_url, tmp_path_factory):
    engine, url = db_url
    a = make_api(url, tmp_path_factory.mktemp("data"), engine)
    yield a
    a.client.close()
    a.database.dispose()
