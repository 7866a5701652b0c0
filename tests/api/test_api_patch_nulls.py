"""PATCH semantics of the registers (SQLite and PostgreSQL): an absent field is unchanged,
an explicit JSON null clears a nullable column, a null on a required one is refused by name."""

from __future__ import annotations

import itertools

_n = itertools.count()

CAMERA = {"rotation_deg": -20.0, "plate_scale_arcsec_per_px": 1.8, "field_of_view_x_arcsec": 1200.0,
          "field_of_view_y_arcsec": 900.0}


def uniq(prefix: str) -> str:
    return f"{prefix}-nulls-{next(_n)}"


def test_null_clears_the_camera_and_the_audit_shows_it(api):
    sup, c = api.h("supervisor"), api.client
    ins = c.post("/api/v1/instruments", json={"kind": "total_station", "serial": uniq("TS"),
                                              "owner": "Survey", "camera": CAMERA}, headers=sup)
    assert ins.status_code == 201 and ins.json()["camera"] == CAMERA, ins.text
    url = f"/api/v1/instruments/{ins.json()['id']}"
    r = c.patch(url, json={"notes": "camera removed"}, headers=sup)  # absent: unchanged
    assert r.status_code == 200 and r.json()["camera"] == CAMERA and r.json()["owner"] == "Survey"
    r = c.patch(url, json={"camera": None}, headers=sup)
    assert r.status_code == 200, r.text
    got = c.get(url, headers=api.h("observer")).json()
    assert got["camera"] is None and got["notes"] == "camera removed" and got["owner"] == "Survey"
    log = c.get("/api/v1/audit", params={"entity": "instruments", "entity_id": ins.json()["id"]},
                headers=api.h("admin")).json()
    last = max(log, key=lambda e: e["id"])
    assert last["action"] == "update"
    assert last["before"]["camera"] == CAMERA and last["after"]["camera"] is None


def test_null_clears_a_base_points_site(api):
    sup, c = api.h("supervisor"), api.client
    site = c.post("/api/v1/sites", json={"name": uniq("Site"), "latitude_deg": 40.0,
                                         "longitude_deg": 116.0}, headers=sup).json()
    bp = c.post("/api/v1/base-points", json={"name": uniq("BP"), "site_id": site["id"], "latitude_deg": 40.0,
                                             "longitude_deg": 116.0, "sigma_latitude_arcsec": 0.3},
                headers=sup)
    assert bp.status_code == 201 and bp.json()["site_id"] == site["id"], bp.text
    url = f"/api/v1/base-points/{bp.json()['id']}"
    r = c.patch(url, json={"site_id": None}, headers=sup)
    assert r.status_code == 200, r.text
    got = c.get(url, headers=api.h("observer")).json()
    assert got["site_id"] is None and got["sigma_latitude_arcsec"] == 0.3 and got["name"] == bp.json()["name"]


def test_null_on_a_required_field_is_refused_by_name(api):
    sup, c = api.h("supervisor"), api.client
    ins = c.post("/api/v1/instruments", json={"kind": "theodolite", "serial": uniq("TH"), "camera": CAMERA},
                 headers=sup).json()
    site = c.post("/api/v1/sites", json={"name": uniq("Site"), "latitude_deg": 40.0,
                                         "longitude_deg": 116.0}, headers=sup).json()
    bp = c.post("/api/v1/base-points", json={"name": uniq("BP"), "latitude_deg": 40.0,
                                             "longitude_deg": 116.0}, headers=sup).json()
    for url, field in ((f"/api/v1/instruments/{ins['id']}", "kind"),
                       (f"/api/v1/instruments/{ins['id']}", "owner"),
                       (f"/api/v1/sites/{site['id']}", "latitude_deg"),
                       (f"/api/v1/sites/{site['id']}", "name"),
                       (f"/api/v1/base-points/{bp['id']}", "longitude_deg")):
        before = c.get(url, headers=sup).json()
        # the clearable camera goes with it: nothing half stored
        also = {"camera": None} if "instruments" in url else {}
        r = c.patch(url, json={field: None, **also}, headers=sup)
        assert r.status_code == 422, (url, field, r.text)
        detail = r.json()["detail"][0]
        assert detail["field"] == field and detail["code"] == "registers.null_required"
        assert field in detail["message"]
        assert c.get(url, headers=sup).json() == before
