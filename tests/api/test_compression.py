"""Every answer of 1 kB or more travels gzip-compressed to a client that accepts it, the same
JSON (or CSV, or file) once decoded, with ``Vary: Accept-Encoding``; none without the client's
``Accept-Encoding``; the answers that carry a credential (a sign-in's token, a new station key)
never (BREACH); ETags of compressed answers are weak and still answer 304. The review pages'
history answers were ~0.25 MB for one instrument and 1.4 MB for all (issue 13,
bench/review_dashboard_load.py). On SQLite and PostgreSQL (``starcal.api.compress``)."""

from __future__ import annotations

import gzip
import json
import random
import re
import sys
from datetime import timedelta
from pathlib import Path

import pytest
from generators.arc_truth import make_night
from sqlalchemy import insert
from starcal.api.compress import MINIMUM_SIZE, SECRET_ANSWERS, Compress, carries_secret
from starcal.db import models as m
from starlette.applications import Starlette
from starlette.responses import JSONResponse
from starlette.routing import Route
from starlette.testclient import TestClient

sys.path.insert(0, str(Path(__file__).resolve().parent))
import synthetic_history as synth  # noqa: E402

#: a property that holds a credential: access_token, key, api_key, client_secret, password …
SECRET_NAME = re.compile(r"(^|_)(token|key|secret|password)$")
NOT_SECRET = {"label_key"}  # GET /api/v1/methods: the apps' i18n key of a method's name
NO_GZIP = ({"Accept-Encoding": "identity"}, {"Accept-Encoding": ""})


N_HISTORY = 150  # stored sessions: the history answers are then ~50-100 kB of JSON


@pytest.fixture(scope="module")
def reduced(api) -> list[int]:
    """One arc-length night reduced by the server, and a history of :data:`N_HISTORY` stored
    arc-length reductions of that observer (tests/api/synthetic_history.py's report shape)."""
    obs = api.h("observer")
    night = make_night(6, n_pairs=8)
    body = {"method": "arc_length", "title": "gzip night", "site": night.doc["site"],
            "started_at": night.doc["sightings"][0]["utc"]}
    sid = api.client.post("/api/v1/sessions", json=body, headers=obs).json()["id"]
    sightings = [{**s, "client_id": f"gz-{i}"} for i, s in enumerate(night.doc["sightings"])]
    api.client.post(f"/api/v1/sessions/{sid}/sightings", json=sightings, headers=obs).raise_for_status()
    api.client.post(f"/api/v1/sessions/{sid}/reduce", json={"options": {}}, headers=obs).raise_for_status()
    rng = random.Random(13)
    with api.database.engine.begin() as c:
        for k in range(N_HISTORY):
            at = synth.START + timedelta(days=7 * k)
            rep = synth._arc_report(rng, 1.5, 1.0, 12, at)
            row = {"title": f"history {k}", "method": "arc_length", "status": "submitted",
                   "observer_id": api.users["observer"], "options": {}, "notes": "", "started_at": at,
                   "created_at": at, "updated_at": at, "review_comment": ""}
            new = insert(m.ObservationSession).values(row).returning(m.ObservationSession.id)
            new_id = c.execute(new).scalar()
            c.execute(insert(m.Reduction).values(session_id=new_id, version=1, method="arc_length",
                                                 options={}, provenance={}, report=rep, sighting_ids=[],
                                                 created_at=at))
    return [sid]


def timeless(body: bytes):
    """The JSON without the instant it was answered at (a ``now``, if any)."""
    doc = json.loads(body)
    return {k: v for k, v in doc.items() if k != "now"} if isinstance(doc, dict) else doc


def raw_get(api, url: str, headers: dict) -> tuple[bytes, dict]:
    """The bytes as they travelled (not decoded) and the headers."""
    with api.client.stream("GET", url, headers=headers) as r:
        assert r.status_code == 200, r.read()
        return b"".join(r.iter_raw()), r.headers


@pytest.mark.parametrize("path", ["/api/v1/history/pointing", "/api/v1/sessions",
                                  "/api/v1/review/sessions/{sid}", "/api/v1/exports/history.json"])
def test_large_answers_are_gzip_encoded_when_accepted(api, reduced, path):
    url = path.format(sid=reduced[0])
    sup = api.h("supervisor")
    packed, headers = raw_get(api, url, {**sup, "Accept-Encoding": "gzip, deflate, br"})
    assert headers["content-encoding"] == "gzip" and "accept-encoding" in headers["vary"].lower()
    assert int(headers["content-length"]) == len(packed)
    assert headers["content-security-policy"] and headers["x-request-id"]  # the other middlewares still apply
    for no in NO_GZIP:
        plain, plain_headers = raw_get(api, url, {**sup, **no})
        assert plain_headers.get("content-encoding") is None
        assert "accept-encoding" in plain_headers["vary"].lower()  # a cache keeps the two apart
        assert timeless(gzip.decompress(packed)) == timeless(plain)
    assert len(plain) > 5_000 and len(packed) < len(plain) / 3
    print(f"{url}: {len(plain)} bytes, {len(packed)} gzip ({api.engine})")


def test_csv_exports_stream_compressed_and_download_the_same(api, reduced):
    sup = api.h("supervisor")
    for url in ("/api/v1/exports/history.csv", f"/api/v1/exports/sessions/{reduced[0]}.csv?part=sightings"):
        packed, headers = raw_get(api, url, {**sup, "Accept-Encoding": "gzip"})
        plain, plain_headers = raw_get(api, url, {**sup, "Accept-Encoding": "identity"})
        assert headers["content-encoding"] == "gzip" and plain_headers.get("content-encoding") is None
        assert headers["content-disposition"] == plain_headers["content-disposition"]
        assert headers["content-disposition"].startswith("attachment;")
        assert gzip.decompress(packed) == plain and plain.startswith("\ufeff".encode())


def test_small_answers_and_errors_go_as_they_are(api):
    sup = {**api.h("supervisor"), "Accept-Encoding": "gzip"}
    me = api.client.get("/api/v1/auth/me", headers=sup)
    assert me.status_code == 200 and len(me.content) < MINIMUM_SIZE
    assert me.headers.get("content-encoding") is None
    missing = api.client.get("/api/v1/review/sessions/999999", headers=sup)
    assert missing.status_code == 404 and missing.headers.get("content-encoding") is None


def test_credentials_are_never_compressed(api):
    form = {"username": "admin", "password": api.passwords["admin"]}
    token = api.client.post("/api/v1/auth/token", data=form, headers={"Accept-Encoding": "gzip"})
    assert token.status_code == 200 and token.json()["access_token"]
    assert token.headers.get("content-encoding") is None
    name = "gzip-key-" + "x" * 90  # reflected beside the key
    key = api.client.post("/api/v1/api-keys", json={"name": name},
                          headers={**api.h("supervisor"), "Accept-Encoding": "gzip"})
    assert key.status_code == 201 and key.json()["key"] and key.json()["name"] == name
    assert key.headers.get("content-encoding") is None


def test_the_secret_rule_holds_whatever_the_size():
    """The middleware at minimum size 1: the credential answers still go plain, the rest gzip."""
    async def answer(request):
        return JSONResponse({"access_token": "s" * 40, "echo": request.query_params.get("q", "")})

    routes = [Route(path, answer, methods=[method]) for method, path in SECRET_ANSWERS]
    routes.append(Route("/api/v1/other", answer, methods=["GET", "POST"]))
    client = TestClient(Compress(Starlette(routes=routes), minimum_size=1))
    for method, path in SECRET_ANSWERS:
        for url in (path, path + "/"):
            r = client.request(method, url, headers={"Accept-Encoding": "gzip"}, follow_redirects=False)
            assert r.headers.get("content-encoding") is None, (method, url, r.status_code)
    for method in ("GET", "POST"):
        other = client.request(method, "/api/v1/other?q=x", headers={"Accept-Encoding": "gzip"})
        assert other.headers["content-encoding"] == "gzip", method


def test_every_answer_model_with_a_credential_is_in_the_secret_list(api):
    """A new route answering a token, key, secret or password (its OpenAPI 2xx schema has such a
    property) must be added to SECRET_ANSWERS."""
    schema = api.app.openapi()
    components = schema["components"]["schemas"]

    def properties(s: dict) -> set[str]:
        if "$ref" in s:
            return properties(components[s["$ref"].rsplit("/", 1)[1]])
        if s.get("type") == "array":
            return properties(s.get("items", {}))
        return set(s.get("properties", {}))

    found = set()
    for path, item in schema["paths"].items():
        for method, op in item.items():
            for code, answer in op.get("responses", {}).items():
                body = answer.get("content", {}).get("application/json", {}).get("schema", {})
                names = properties(body) if code.startswith("2") else set()
                if any(SECRET_NAME.search(name) for name in names - NOT_SECRET):
                    found.add((method.upper(), path))
    assert found == set(SECRET_ANSWERS), found
    assert all(carries_secret(m, p) for m, p in found)


@pytest.mark.parametrize("path", ["/review/dashboard.js", "/vendor/plotly-basic.min.js"])
def test_compressed_files_have_weak_etags_that_still_revalidate(api, path):
    packed, headers = raw_get(api, path, {"Accept-Encoding": "gzip"})
    plain, plain_headers = raw_get(api, path, {"Accept-Encoding": "identity"})
    assert headers["content-encoding"] == "gzip" and gzip.decompress(packed) == plain
    strong = plain_headers["etag"]
    assert not strong.startswith("W/") and headers["etag"] == f"W/{strong}"
    for etag, enc in ((headers["etag"], "gzip"), (strong, "gzip"), (strong, "identity")):
        again = api.client.get(path, headers={"If-None-Match": etag, "Accept-Encoding": enc})
        assert again.status_code == 304 and again.content == b"", (etag, enc)
