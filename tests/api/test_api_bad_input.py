"""A careless client gets a 4xx naming the field, never a 5xx, and nothing is half stored."""

from __future__ import annotations

import pytest
from sqlalchemy import func, select
from starcal.db import models as m

GOOD = {"target": "Vega", "utc": "2024-05-01T20:00:00.5Z", "azimuth_deg": 10.0, "elevation_deg": 50.0}


@pytest.fixture(scope="module")
def sess(api):
    r = api.client.post("/api/v1/sessions", json={"method": "arc_length"}, headers=api.h("observer"))
    assert r.status_code == 201
    return r.json()


def post_raw(api, path, content: bytes, **headers):
    return api.client.post(path, content=content, headers={
        **api.h("observer"), "Content-Type": "application/json", **headers})


def fields(r) -> list:
    body = r.json()
    assert set(body) == {"detail"} and body["detail"], body
    for item in body["detail"]:
        assert set(item) == {"field", "message", "code", "params"} and item["message"]
    return [d["field"] for d in body["detail"]]


def n_sightings(api, sid) -> int:
    with api.database.session() as s:
        return s.scalar(select(func.count()).select_from(m.Sighting).where(m.Sighting.session_id == sid))


@pytest.mark.parametrize("content, field", [
    (b'{"target": "Vega", "azimuth_deg": 10, ', None),                              # truncated
    (b"", None),                                                                       # empty
    (b'{"target": "Vega", "azimuth_deg": NaN, "elevation_deg": 50}', "azimuth_deg"),
    (b'{"target": "Vega", "azimuth_deg": 1, "elevation_deg": Infinity}', "elevation_deg"),
    (b'{"target": "Vega", "azimuth_deg": -Infinity, "elevation_deg": 5}', "azimuth_deg"),
    (b'{"target": "Vega", "azimuth_deg": "ten", "elevation_deg": 50}', "azimuth_deg"),
    (b'{"target": "Vega", "azimuth_deg": 10, "elevation_deg": 91}', "elevation_deg"),
    (b'{"target": "Vega", "azimuth_deg": 1e400, "elevation_deg": 50}', "azimuth_deg"),  # inf
    (b'{"target": "Vega", "azimuth_deg": 10}', "elevation_deg"),                      # missing
    (b'{"target": "Vega", "azimuth_deg": 10, "elevation_deg": 50, "elevaton": 3}', "elevaton"),
    (b'{"target": "Vega", "utc": "yesterday", "azimuth_deg": 10, "elevation_deg": 50}', "utc"),
    (b'{"target": "Vega", "utc": "2024-05-01T20:00:00", "azimuth_deg": 10, "elevation_deg": 50}', "utc"),
    (b'{"target": "Vega", "utc": "2024-02-30T20:00:00Z", "azimuth_deg": 10, "elevation_deg": 50}', "utc"),
    (b'{"target": "Betelgoose", "azimuth_deg": 10, "elevation_deg": 50}', "target"),
    (b'{"target": "HIP 99999999", "azimuth_deg": 10, "elevation_deg": 50}', "target"),
    (b'{"target": "Ve\\u0000ga", "azimuth_deg": 10, "elevation_deg": 50}', "target"),
    (b'{"target": "\\ud800", "azimuth_deg": 10, "elevation_deg": 50}', "target"),
    (b'{"target": "Vega", "azimuth_deg": 10, "elevation_deg": 50, "relative_humidity": 45}',
     "relative_humidity"),
    (b'{"target": "Vega", "azimuth_deg": 10, "elevation_deg": 50, "face": "X"}', "face"),
    (b'"Vega"', None),
    (b"[]", "sightings"),
    (b"[1, 2]", "sightings[0]"),
    (b'[{"target": "Vega", "azimuth_deg": 10, "elevation_deg": 50}, {"target": "Vega"}]',
     "sightings[1].azimuth_deg"),
    (b"\xff\xfe{}", None),
    (b"[" * 100_000 + b"]" * 100_000, None),
])
def test_bad_sightings_are_refused_naming_the_field(api, sess, content, field):
    url = f"/api/v1/sessions/{sess['id']}/sightings"
    r = post_raw(api, url, content)
    assert 400 <= r.status_code < 500, r.text
    got = fields(r)
    if field is not None:
        assert field in got, got
    assert n_sightings(api, sess["id"]) == 0


@pytest.mark.parametrize("path, body, field", [
    ("/api/v1/sessions", {"method": "arc"}, "method"),
    ("/api/v1/sessions", {"method": "arc_length", "temperature_c": "warm"}, "temperature_c"),
    ("/api/v1/sessions", {"method": "arc_length", "site": {"latitude_deg": 100, "longitude_deg": 0}},
     "site.latitude_deg"),
    ("/api/v1/sessions", {"method": "arc_length", "instrument_id": 999999}, "instrument_id"),
    ("/api/v1/sessions", {"method": "arc_length", "instrument_id": 10**30}, "instrument_id"),
    ("/api/v1/sessions", {"method": "arc_length", "started_at": "2024-01-01T00:00:00"}, "started_at"),
    ("/api/v1/sessions", {"method": "arc_length", "colour": "red"}, "colour"),
    ("/api/v1/sites", {"name": "x", "latitude_deg": 0, "longitude_deg": 400}, "longitude_deg"),
    ("/api/v1/sites", {"name": "a\x00b", "latitude_deg": 0, "longitude_deg": 4}, "name"),
    ("/api/v1/reductions", {"method": "arc_length", "sightings": []}, "sightings"),
    ("/api/v1/reductions", {"method": "arc_length", "sightings": [
        {"target": "Nonesuch", "azimuth_deg": 1, "elevation_deg": 40}]}, "sightings[0].target"),
    ("/api/v1/reductions", {"method": "time_angle", "site": {"latitude_deg": 40, "longitude_deg": 116},
                            "sightings": [{"target": "Vega", "azimuth_deg": 1, "elevation_deg": 40}]},
     "sightings[0].utc"),
    ("/api/v1/reductions", {"method": "levitation", "sightings": [GOOD]}, "method"),
    ("/api/v1/reductions", {"method": "arc_length", "sightings": [GOOD, {**GOOD, "elevation_deg": 4.2}]},
     "sightings[1].elevation_deg"),
    ("/api/v1/reductions", {"method": "arc_length", "options": {"refraction_model": "bennett"},
                            "sightings": [GOOD]}, "options.refraction_model"),
])
def test_bad_bodies_name_the_field(api, path, body, field):
    r = api.client.post(path, json=body, headers=api.h("observer"))
    assert r.status_code == 422, r.text
    assert field in fields(r)


def test_nan_literal_in_a_pydantic_body(api):
    r = post_raw(api, "/api/v1/sessions", b'{"method": "arc_length", "pressure_hpa": NaN}')
    assert r.status_code == 422 and "pressure_hpa" in fields(r)
    r = post_raw(api, "/api/v1/sessions", b'{"method": "arc_length",')
    assert r.status_code == 422 and fields(r)
    r = post_raw(api, "/api/v1/sessions", b'{"method": "arc_length", "options": {"k": {"z": "\\ud800"}}}')
    assert r.status_code == 422 and fields(r) == ["options.k.z"]


def test_path_and_query_errors(api, sess):
    h = api.h("observer")
    for path, field in (("/api/v1/sessions/abc", "session_id"), ("/api/v1/sessions/0", "session_id"),
                        (f"/api/v1/sessions/{10**30}", "session_id")):
        r = api.client.get(path, headers=h)
        assert r.status_code == 422 and field in fields(r)
    assert api.client.get("/api/v1/sessions/2147483647", headers=h).status_code == 404
    r = api.client.get("/api/v1/sessions", params={"limit": 100000}, headers=h)
    assert r.status_code == 422 and "limit" in fields(r)
    r = api.client.get("/api/v1/catalogs/1/stars", params={"q": "a\x00b"}, headers=h)
    assert r.status_code == 422 and "q" in fields(r)
    r = api.client.patch(f"/api/v1/sessions/{sess['id']}/sightings/2147483647",
                         json={"excluded": True, "reason": "x"}, headers=h)
    assert r.status_code == 404


def test_oversized_bodies_get_413(api, sess):
    url = f"/api/v1/sessions/{sess['id']}/sightings"
    limit = api.settings.max_body_bytes
    one = b'{"target": "Vega", "azimuth_deg": 10.0, "elevation_deg": 50.0},'
    big = b"[" + one * (limit // len(one) + 10) + one[:-1] + b"]"
    assert len(big) > limit
    r = post_raw(api, url, big)
    assert r.status_code == 413 and fields(r) == [None]

    def chunks():  # no Content-Length: the limit is counted as the body arrives
        yield b"["
        for _ in range(limit // len(one) + 10):
            yield one
        yield one[:-1] + b"]"

    r = api.client.post(url, content=chunks(), headers={**api.h("observer"),
                                                         "Content-Type": "application/json"})
    assert r.status_code == 413
    assert n_sightings(api, sess["id"]) == 0
    # the same sightings in batches within the limit are fine
    r = api.client.post(url, json=[GOOD] * 100, headers=api.h("observer"))
    assert r.status_code == 201 and len(r.json()) == 100


def test_non_finite_numbers_inside_free_form_options(api, sess):
    for content in (b'{"method": "arc_length", "options": {"k": NaN}}',
                    b'{"method": "arc_length", "options": {"k": [1, 1e999]}}'):
        r = post_raw(api, "/api/v1/sessions", content)
        assert r.status_code == 422, r.text
        assert fields(r)
    r = post_raw(api, f"/api/v1/sessions/{sess['id']}/reduce", b'{"options": {"deep": {"x": -1e400}}}')
    assert r.status_code == 422, r.text
    r = post_raw(api, "/api/v1/reductions",
                 b'{"method": "arc_length", "options": {"x": 1e400}, "sightings": '
                 b'[{"target": "Vega", "azimuth_deg": 1, "elevation_deg": 40}]}')
    assert r.status_code == 422 and fields(r) == ["options.x"]


def test_stateless_reduction_can_skip_bad_sightings_on_request(api):
    """options.skip_bad_sightings: the same lenient parse as `starcal reduce --skip-bad`."""
    from generators.arc_truth import make_night

    doc = make_night(82, n_pairs=3, options={"pairing": "preceding"}).doc
    doc["sightings"][3]["azimuth_deg"] = "north-ish"
    r = api.client.post("/api/v1/reductions", json=doc, headers=api.h("observer"))
    assert r.status_code == 422 and fields(r) == ["sightings[3].azimuth_deg"]
    doc["options"] = {**doc.get("options", {}), "skip_bad_sightings": True}
    r = api.client.post("/api/v1/reductions", json=doc, headers=api.h("observer"))
    assert r.status_code == 200, r.text
    report = r.json()
    assert [s["sighting"] for s in report["skipped"]] == [3]
    assert report["n_pairs"] == 2
