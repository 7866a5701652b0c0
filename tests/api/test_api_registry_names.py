"""Registered names compared after Unicode NFKC normalisation; implausible catalog rows refused
by the API with nothing stored (issue 12), on SQLite and PostgreSQL."""

from __future__ import annotations

import itertools

from sqlalchemy import func, select
from starcal.db import models as m

_n = itertools.count(1)


def test_a_no_break_space_makes_no_new_site_or_base_point_name(api):
    h = api.h("supervisor")
    name = f"Station {next(_n)} North"
    r = api.client.post("/api/v1/sites", json={"name": name, "latitude_deg": 30, "longitude_deg": 117},
                        headers=h)
    assert r.status_code == 201
    site_id = r.json()["id"]
    for twin in (name.replace(" ", "\u00a0"), name.replace("S", "\uff33"), f" {name.replace(' ', '  ')} "):
        r = api.client.post("/api/v1/sites", json={"name": twin, "latitude_deg": 31, "longitude_deg": 118},
                            headers=h)
        assert r.status_code == 409 and r.json()["detail"][0]["field"] == "name", (twin, r.text)
    other = api.client.post("/api/v1/sites", json={"name": f"Other {next(_n)}", "latitude_deg": 1,
                                                   "longitude_deg": 2}, headers=h).json()
    r = api.client.patch(f"/api/v1/sites/{other['id']}", json={"name": name.replace(" ", "\u2007")},
                         headers=h)
    assert r.status_code == 409
    # a new name is stored in its normalised form
    r = api.client.post("/api/v1/sites", json={"name": "Ｐｅａｋ\u00a0" + str(next(_n)), "latitude_deg": 1,
                                               "longitude_deg": 2}, headers=h)
    assert r.status_code == 201 and r.json()["name"].startswith("Peak ")
    assert api.client.get(f"/api/v1/sites/{site_id}", headers=h).json()["name"] == name

    bp = f"Pillar {next(_n)}"
    body = {"latitude_deg": 30, "longitude_deg": 117}
    assert api.client.post("/api/v1/base-points", json={"name": bp, **body}, headers=h).status_code == 201
    r = api.client.post("/api/v1/base-points", json={"name": bp.replace(" ", "\u00a0"), **body}, headers=h)
    assert r.status_code == 409


def test_an_implausible_catalog_row_is_refused_and_nothing_stored(api):
    with api.database.session() as s:
        before = s.scalar(select(func.count()).select_from(m.StarCatalog))
    csv_text = ("hip,name,ra_deg,dec_deg,pmra_cosdec_masyr,pmdec_masyr,parallax_mas\n"
                "0,Fine,10.5,20.25,1.5,-2.5,10.0\n"
                "0,Arcsec for mas,11.0,21.0,1.5,-2.5,10000\n")
    r = api.client.post("/api/v1/catalogs", json={"name": f"plaus-{next(_n)}", "format": "csv",
                                                  "content": csv_text}, headers=api.h("supervisor"))
    assert r.status_code == 422, r.text
    d = r.json()["detail"][0]
    assert d["field"] == "content: row 3.parallax_mas" and "10000 mas" in d["message"]
    with api.database.session() as s:
        assert s.scalar(select(func.count()).select_from(m.StarCatalog)) == before
