"""TPOINT export of a stored time-angle session: over REST, by ``starcal pointing export``
from the database and from the server; read back by the importer (SQLite and PostgreSQL)."""

from __future__ import annotations

import uuid

import numpy as np
import pytest
from generators.pointing_truth import EOP, SITE, make_session
from live_server import serving
from starcal.cli import main
from starcal.config import get_settings
from starcal.reductions.tpoint_file import read_tpoint

MODEL = {"IA": -120.0, "IE": 25.0, "CA": 10.0, "NPAE": -6.0, "AN": 8.0, "AW": -14.0}
AS = 180 * 3600 / np.pi


@pytest.fixture(scope="module")
def stored(api):
    """(session id, ideal az, ideal el) of a time-angle session stored over REST."""
    doc, az, el = make_session(MODEL, n=20, noise_arcsec=0.5, seed=5, max_mag=3.0)
    h = api.h("observer")
    sid = api.client.post("/api/v1/sessions", headers=h, json={
        "method": "time_angle", "title": "export night", "site": SITE,
        "eop": {"dut1_s": EOP[0], "xp_arcsec": EOP[1], "yp_arcsec": EOP[2]}}).json()["id"]
    r = api.client.post(f"/api/v1/sessions/{sid}/sightings", headers=h, json=doc["sightings"])
    assert r.status_code == 201, r.text
    return sid, az, el


def check_file(text: str, az, el, sid: int) -> None:
    run = read_tpoint(text)
    assert run.n == 20 and run.caption == f"StarCal session {sid} export night"
    assert abs(run.latitude_deg - SITE["latitude_deg"]) * 3600 < 1e-4
    daz = (run.observed_azimuth_rad - az + np.pi) % (2 * np.pi) - np.pi
    assert np.abs(daz * np.cos(el)).max() * AS < 1e-3  # the pyerfa atco13 places
    assert np.abs(run.observed_elevation_rad - el).max() * AS < 1e-3


def test_rest_export(api, stored):
    sid, az, el = stored
    r = api.client.get(f"/api/v1/exports/sessions/{sid}.tpoint", headers=api.h("observer"))
    assert r.status_code == 200, r.text
    assert r.headers["content-type"].startswith("text/plain")
    assert f'filename="session-{sid}.tpoint"' in r.headers["content-disposition"]
    check_file(r.text, az, el, sid)
    assert api.client.get(f"/api/v1/exports/sessions/{sid}.tpoint").status_code == 401
    r = api.client.get("/api/v1/exports/sessions/999999.tpoint", headers=api.h("observer"))
    assert r.status_code == 404
    arc = api.client.post("/api/v1/sessions", headers=api.h("observer"),
                          json={"method": "arc_length"}).json()["id"]
    api.client.post(f"/api/v1/sessions/{arc}/sightings", headers=api.h("observer"),
                    json={"target": "Polaris", "azimuth_deg": 0.5, "elevation_deg": 40.0})
    r = api.client.get(f"/api/v1/exports/sessions/{arc}.tpoint", headers=api.h("observer"))
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "method"


def test_cli_export_from_the_database(api, stored, tmp_path, monkeypatch, capsys):
    sid, az, el = stored
    monkeypatch.setenv("STARCAL_DATABASE_URL", api.settings.database_url)
    monkeypatch.setenv("STARCAL_DATA_DIR", str(tmp_path / "cli"))
    get_settings.cache_clear()
    try:
        out = tmp_path / "run.dat"
        assert main(["pointing", "export", str(sid), "--tpoint", "-o", str(out)]) == 0
        check_file(out.read_text(), az, el, sid)
        rest = api.client.get(f"/api/v1/exports/sessions/{sid}.tpoint", headers=api.h("observer")).text
        assert out.read_text() == rest
        capsys.readouterr()
        assert main(["pointing", "export", "999999", "--tpoint"]) == 2
        assert "SESSION: no session 999999" in capsys.readouterr().err
    finally:
        get_settings.cache_clear()


def test_cli_export_from_the_server(api, stored, monkeypatch, capsys):
    sid, az, el = stored
    key = api.client.post("/api/v1/api-keys", headers=api.h("admin"), json={
        "name": f"export {uuid.uuid4().hex[:6]}", "user_id": api.users["observer"],
        "scope": "read"}).json()["key"]
    with serving(api.app) as base:
        monkeypatch.setenv("STARCAL_API_KEY", key)
        capsys.readouterr()
        assert main(["pointing", "export", str(sid), "--tpoint", "--server", base]) == 0
        check_file(capsys.readouterr().out, az, el, sid)
        assert main(["pointing", "export", "999999", "--tpoint", "--server", base]) == 2
        assert "(HTTP 404)" in capsys.readouterr().err
