"""The web layer's promises: every API route declares its answer (a response model, or for a
download its media type), reports are typed (``starcal-report/1``, published in docs/schemas),
and a report that does not match its method's model is a server error that stores nothing."""

from __future__ import annotations

import importlib
import json
from pathlib import Path

import jsonschema_rs
import pytest
from fastapi.responses import JSONResponse
from fastapi.routing import APIRoute
from generators.mixed_documents import mixed_documents
from starcal import methods
from starcal.api.app import ROUTERS
from starcal.db import models as m
from starcal.services import reports

SCHEMA_FILE = Path(__file__).parents[2] / "docs" / "schemas" / "starcal-report-1.json"


def api_routes() -> list[APIRoute]:
    return [r for name in ROUTERS for r in importlib.import_module(f"starcal.api.routes.{name}").router.routes
            if isinstance(r, APIRoute)]


def test_every_route_declares_its_answer():
    """A response model, or (downloads) the media type of a non-JSON response class in its
    200 answer, or no body at all (204)."""
    undeclared = []
    for r in api_routes():
        if r.response_model is not None or r.status_code == 204:
            continue
        media = getattr(r.response_class, "media_type", None)
        content = (r.responses.get(200) or {}).get("content", {})
        if r.response_class is not JSONResponse and media and any(k.startswith(media) for k in content):
            continue
        undeclared.append(f"{sorted(r.methods)} {r.path}")
    assert not undeclared
    assert len(api_routes()) > 60  # the enumeration found the routers' routes


def test_the_published_schema_is_the_registrys():
    assert json.loads(SCHEMA_FILE.read_text()) == reports.json_schema(), \
        "regenerate docs/schemas/starcal-report-1.json from starcal.services.reports.json_schema()"


def test_the_schema_endpoint_serves_it(api):
    r = api.client.get("/api/v1/schemas/report")
    assert r.status_code == 200 and r.json() == json.loads(SCHEMA_FILE.read_text())
    assert r.json()["$id"] == "starcal-report/1"


def test_reports_of_every_method_validate_and_a_wrong_one_does_not(api):
    validator = jsonschema_rs.validator_for(json.loads(SCHEMA_FILE.read_text()))
    seen = set()
    for doc in mixed_documents(n_stars=6, per_star=4, n_pairs=4):
        r = api.client.post("/api/v1/reductions", json=doc, headers=api.h("observer"))
        assert r.status_code == 200, r.text
        report = r.json()
        assert validator.is_valid(report)
        seen.add(report["method"])
        broken = {**report, {"arc_length": "n_pairs", "time_angle": "n",
                             "equal_altitude": "n_groups"}[report["method"]]: "many"}
        assert not validator.is_valid(broken)
        with pytest.raises(reports.ReportInvalid):
            reports.parse(broken)
    assert seen == set(methods.names())


def test_a_report_outside_its_model_is_a_500_and_stores_nothing(api, monkeypatch):
    from generators.arc_truth import make_night

    night = make_night(7, n_pairs=3)
    h = api.h("observer")
    sess = api.client.post("/api/v1/sessions", json={"method": "arc_length"}, headers=h).json()
    sightings = [{**s, "client_id": f"wl-{i}"} for i, s in enumerate(night.doc["sightings"])]
    api.client.post(f"/api/v1/sessions/{sess['id']}/sightings", json=sightings, headers=h).raise_for_status()
    from starcal.reductions import arc_length

    real = arc_length.reduce
    monkeypatch.setattr(arc_length, "reduce", lambda doc, ctx: {**real(doc, ctx), "n_pairs": -1})
    r = api.client.post(f"/api/v1/sessions/{sess['id']}/reduce", json={}, headers=h)
    assert r.status_code == 500
    monkeypatch.undo()
    with api.database.session() as s:
        assert s.query(m.Reduction).filter_by(session_id=sess["id"]).count() == 0
    assert api.client.post(f"/api/v1/sessions/{sess['id']}/reduce", json={}, headers=h).status_code == 201


def test_the_method_list(api):
    r = api.client.get("/api/v1/methods", headers=api.h("observer"))
    assert [x["name"] for x in r.json()] == ["arc_length", "time_angle", "equal_altitude"]
    assert {x["name"]: x["kind"] for x in r.json()} == {"arc_length": "pointing", "time_angle": "pointing",
                                                         "equal_altitude": "personal_equation"}
    assert api.client.get("/api/v1/methods").status_code == 401


def test_planner_and_pointing_inputs_are_strict(api):
    h = api.h("observer")
    plan = {"method": "arc_length", "latitude_deg": 30.5, "longitude_deg": 114.3,
            "start_utc": "2024-03-10T12:00:00Z", "n_stars": 3}
    r = api.client.post("/api/v1/planner", json={**plan, "latitude": 30.5}, headers=h)
    assert r.status_code == 422 and [d["field"] for d in r.json()["detail"]] == ["latitude"]
    r = api.client.post("/api/v1/planner", json={**plan, "latitude_deg": "30.5"}, headers=h)
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "latitude_deg"
    r = api.client.get("/api/v1/planner", params={**plan, "colour": "red"}, headers=h)
    assert r.status_code == 422 and [d["field"] for d in r.json()["detail"]] == ["colour"]
    r = api.client.post("/api/v1/pointing/correct", json={"model": {"IA": 10.0}, "azimuth_deg": [10.0],
                                                         "elevation_deg": [45.0], "extra": 1}, headers=h)
    assert r.status_code == 422 and [d["field"] for d in r.json()["detail"]] == ["extra"]
    r = api.client.post("/api/v1/pointing/correct", json={"model": {"IA": 10.0}, "azimuth_deg": ["10"],
                                                         "elevation_deg": [45.0]}, headers=h)
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "azimuth_deg[0]"
