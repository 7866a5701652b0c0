"""The session review page's data, ``GET /api/v1/review/sessions/{id}``, travels gzip-compressed
to a client that accepts it (the page's one network wait on a repeat visit, issue 13), the
same JSON either way; other answers are left as they are. On SQLite and PostgreSQL."""

from __future__ import annotations

import gzip
import json

from generators.arc_truth import make_night


def _reduced_session(api) -> int:
    night = make_night(6, n_pairs=8)
    obs = api.h("observer")
    body = {"method": "arc_length", "title": "gzip night", "site": night.doc["site"]}
    sid = api.client.post("/api/v1/sessions", json=body, headers=obs).json()["id"]
    sightings = [{**s, "client_id": f"gz-{i}"} for i, s in enumerate(night.doc["sightings"])]
    api.client.post(f"/api/v1/sessions/{sid}/sightings", json=sightings, headers=obs).raise_for_status()
    api.client.post(f"/api/v1/sessions/{sid}/reduce", json={"options": {}}, headers=obs).raise_for_status()
    return sid


def test_the_review_bundle_is_gzip_compressed_when_accepted(api):
    sid = _reduced_session(api)
    url = f"/api/v1/review/sessions/{sid}"
    sup = api.h("supervisor")
    plain = api.client.get(url, headers={**sup, "Accept-Encoding": "identity"})
    assert plain.status_code == 200 and plain.headers.get("content-encoding") is None
    with api.client.stream("GET", url, headers={**sup, "Accept-Encoding": "gzip"}) as packed:
        raw = b"".join(packed.iter_raw())
        headers = packed.headers
    assert headers["content-encoding"] == "gzip" and "accept-encoding" in headers["vary"].lower()
    assert headers["content-security-policy"] and headers["x-request-id"]  # the other middlewares still apply
    assert json.loads(gzip.decompress(raw)) == plain.json()
    assert len(plain.content) > 10_000 and len(raw) < len(plain.content) / 3
    print(f"review bundle of session {sid}: {len(plain.content)} bytes, {len(raw)} gzip ({api.engine})")


def test_only_the_review_bundle_is_compressed(api):
    sup = {**api.h("supervisor"), "Accept-Encoding": "gzip"}
    sid = api.client.get("/api/v1/sessions", headers=sup).json()[0]["id"]
    export = api.client.get(f"/api/v1/exports/sessions/{sid}.json", headers=sup)
    assert export.status_code == 200 and len(export.content) > 10_000
    assert export.headers.get("content-encoding") is None
    missing = api.client.get("/api/v1/review/sessions/999999", headers=sup)
    assert missing.status_code == 404 and missing.headers.get("content-encoding") is None
