"""Base points with the deflection of the vertical over REST (SQLite and PostgreSQL)."""

from __future__ import annotations

import itertools

_n = itertools.count()


def uniq(prefix: str) -> str:
    return f"{prefix}-{next(_n)}"


def test_geodetic_base_point_carries_its_deflection_into_the_document(api):
    sup, obs = api.h("supervisor"), api.h("observer")
    c = api.client
    astro = c.post("/api/v1/base-points", json={"name": uniq("BP"), "latitude_deg": 40.0,
                                                "longitude_deg": 116.0}, headers=sup)
    assert astro.status_code == 201 and astro.json()["coordinates"] == "astronomical"
    assert astro.json()["deflection_xi_arcsec"] is None
    r = c.post("/api/v1/base-points", json={"name": uniq("BP"), "latitude_deg": 40.0, "longitude_deg": 116.0,
                                            "deflection_xi_arcsec": 2.0}, headers=sup)
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "deflection_eta_arcsec"
    bp = c.post("/api/v1/base-points", json={"name": uniq("GNSS"), "latitude_deg": 40.001,
                                             "longitude_deg": 116.002, "deflection_xi_arcsec": 2.5,
                                             "deflection_eta_arcsec": -4.0, "source": "GNSS + EGM2008"},
                headers=sup)
    assert bp.status_code == 201, bp.text
    got = c.get(f"/api/v1/base-points/{bp.json()['id']}", headers=obs).json()
    assert got["coordinates"] == "geodetic"
    assert (got["deflection_xi_arcsec"], got["deflection_eta_arcsec"]) == (2.5, -4.0)
    session = c.post("/api/v1/sessions", json={
        "method": "equal_altitude", "base_point_id": bp.json()["id"],
        "site": {"latitude_deg": 40.0, "longitude_deg": 116.0, "height_m": 50, "approximate": True}},
        headers=obs).json()
    doc = c.get(f"/api/v1/sessions/{session['id']}/document", headers=obs).json()
    assert doc["known_latitude_deg"] == 40.001 and doc["known_longitude_deg"] == 116.002
    assert doc["site"]["deflection_xi_arcsec"] == 2.5 and doc["site"]["deflection_eta_arcsec"] == -4.0
    # a submitted session keeps the deflection frozen with its context
    frozen = c.post("/api/v1/sessions", json={
        "method": "equal_altitude", "base_point_id": bp.json()["id"],
        "site": {"latitude_deg": 40.0, "longitude_deg": 116.0, "height_m": 50, "approximate": True}},
        headers=obs).json()
    sightings = [{"target": "Vega", "utc": "2024-05-01T18:00:00Z", "azimuth_deg": 60.0,
                  "elevation_deg": 45.0, "group": "1", "client_id": uniq("s")}]
    r = c.post(f"/api/v1/sessions/{frozen['id']}/sightings", json=sightings, headers=obs)
    assert r.status_code == 201, r.text
    r = c.patch(f"/api/v1/sessions/{frozen['id']}", json={"status": "submitted"}, headers=obs)
    assert r.status_code == 200, r.text
    # one component cleared alone is refused; both cleared make the point astronomical again
    r = c.patch(f"/api/v1/base-points/{bp.json()['id']}", json={"deflection_eta_arcsec": None}, headers=sup)
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "deflection_eta_arcsec"
    r = c.patch(f"/api/v1/base-points/{bp.json()['id']}",
                json={"deflection_xi_arcsec": None, "deflection_eta_arcsec": None}, headers=sup)
    assert r.status_code == 200 and r.json()["coordinates"] == "astronomical"
    doc = c.get(f"/api/v1/sessions/{session['id']}/document", headers=obs).json()
    assert "deflection_xi_arcsec" not in doc["site"]
    doc = c.get(f"/api/v1/sessions/{frozen['id']}/document", headers=obs).json()
    assert doc["site"]["deflection_xi_arcsec"] == 2.5 and doc["site"]["deflection_eta_arcsec"] == -4.0
    # an inline session site states its own deflection through the exchange-format fields
    r = c.post("/api/v1/sessions", json={
        "method": "time_angle", "site": {"latitude_deg": 40.0, "longitude_deg": 116.0,
                                         "deflection_xi_arcsec": 1.0, "deflection_eta_arcsec": 2.0}},
        headers=obs)
    assert r.status_code == 201 and r.json()["site"]["deflection_eta_arcsec"] == 2.0
    r = c.post("/api/v1/sessions", json={
        "method": "time_angle", "site": {"latitude_deg": 40.0, "longitude_deg": 116.0,
                                         "deflection_xi_arcsec": 1000.0, "deflection_eta_arcsec": 2.0}},
        headers=obs)
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "site.deflection_xi_arcsec"
