"""Deleting register rows and editing catalogs (SQLite and PostgreSQL).

An unreferenced instrument, site, base point, campaign or imported catalog is deleted (404
after, one audit entry with its columns); a referenced one is refused with 409, its code and
how many rows of each kind refer to it, and is left as it was; a failure half-way through a
delete leaves nothing changed; exactly one catalog is the default, and new sessions get it.
"""

from __future__ import annotations

import itertools

import pytest
from sqlalchemy import func, select
from starcal.db import models as m
from starcal.db import registers

_n = itertools.count()
CSV = ("hip,name,ra_deg,dec_deg,pmra_cosdec_masyr,pmdec_masyr,parallax_mas,mag\n"
       "32349,Sirius,101.28715533,-16.71611586,-546.01,-1223.07,379.21,-1.46\n"
       "11767,Polaris,37.95456067,89.26410897,44.48,-11.85,7.54,1.97\n")


def uniq(prefix: str) -> str:
    return f"{prefix}-del-{next(_n)}"


def post(api, url: str, body: dict, who: str = "supervisor") -> dict:
    r = api.client.post(url, json=body, headers=api.h(who))
    assert r.status_code == 201, r.text
    return r.json()


def site(api) -> dict:
    return post(api, "/api/v1/sites", {"name": uniq("Site"), "latitude_deg": 40.4, "longitude_deg": 117.6})


def instrument(api) -> dict:
    return post(api, "/api/v1/instruments", {"kind": "theodolite", "serial": uniq("T3")})


def base_point(api, site_id: int | None = None) -> dict:
    return post(api, "/api/v1/base-points", {"name": uniq("BP"), "site_id": site_id, "latitude_deg": 40.4,
                                             "longitude_deg": 117.6})


def campaign(api, **refs) -> dict:
    return post(api, "/api/v1/campaigns", {"name": uniq("Campaign"), **refs})


def catalog(api) -> dict:
    return post(api, "/api/v1/catalogs", {"name": uniq("cat"), "format": "csv", "content": CSV})


def session(api, **refs) -> dict:
    return post(api, "/api/v1/sessions", {"method": "arc_length", **refs}, who="observer")


def trail(api, entity: str, ident: int) -> list[dict]:
    r = api.client.get("/api/v1/audit", params={"entity": entity, "entity_id": ident}, headers=api.h("admin"))
    assert r.status_code == 200, r.text
    return r.json()


def refused(api, url: str, code: str) -> dict:
    """The 409 of a DELETE (its one problem), the row unchanged."""
    before = api.client.get(url, headers=api.h("supervisor")).json()
    r = api.client.delete(url, headers=api.h("supervisor"))
    assert r.status_code == 409, r.text
    (problem,) = r.json()["detail"]
    assert problem["code"] == code and problem["field"] is None, problem
    assert api.client.get(url, headers=api.h("supervisor")).json() == before
    return problem


@pytest.mark.parametrize("kind", ["instruments", "sites", "base-points", "campaigns", "catalogs"])
def test_an_unreferenced_row_is_deleted_and_audited(api, kind):
    row = {"instruments": instrument, "sites": site, "base-points": base_point, "campaigns": campaign,
           "catalogs": catalog}[kind](api)
    url = f"/api/v1/{kind}/{row['id']}"
    table = {"base-points": "base_points"}.get(kind, kind)
    assert api.client.delete(url, headers=api.h("observer")).status_code == 403
    assert api.client.get(url, headers=api.h("observer")).status_code == 200
    r = api.client.delete(url, headers=api.h("supervisor"))
    assert r.status_code == 204 and r.content == b""
    assert api.client.get(url, headers=api.h("supervisor")).status_code == 404
    listed = api.client.get(f"/api/v1/{kind}", headers=api.h("observer")).json()
    assert all(x["id"] != row["id"] for x in listed)
    assert api.client.delete(url, headers=api.h("supervisor")).status_code == 404
    deleted = [e for e in trail(api, table, row["id"]) if e["action"] == "delete"]
    assert len(deleted) == 1 and deleted[0]["after"] is None
    assert deleted[0]["username"] == "supervisor"
    before = deleted[0]["before"]
    for key in ("name", "serial", "latitude_deg", "source_format"):
        if key in row:
            assert before[key] == row[key]
    if kind == "catalogs":
        with api.database.session() as s:
            stars = select(func.count()).select_from(m.Star).where(m.Star.catalog_id == row["id"])
            assert s.scalar(stars) == 0


def test_a_site_in_use_names_its_sessions_and_base_points(api):
    s = site(api)
    for _ in range(3):
        session(api, site_id=s["id"])
    base_point(api, site_id=s["id"])
    p = refused(api, f"/api/v1/sites/{s['id']}", "registers.site_in_use")
    assert p["params"] == {"name": s["name"], "sessions": 3, "base_points": 1}
    assert p["message"].startswith(f"site '{s['name']}' is used by 3 session(s) and 1 base point(s)")
    assert not [e for e in trail(api, "sites", s["id"]) if e["action"] == "delete"]


def test_an_instrument_in_use_names_sessions_campaigns_and_pointing_models(api):
    ins = instrument(api)
    session(api, instrument_id=ins["id"])
    campaign(api, instrument_id=ins["id"])
    campaign(api, instrument_id=ins["id"])
    r = api.client.post(f"/api/v1/instruments/{ins['id']}/pointing-models",
                        json={"name": "typed in", "terms": {"IA": 12.5}}, headers=api.h("supervisor"))
    assert r.status_code == 201, r.text
    p = refused(api, f"/api/v1/instruments/{ins['id']}", "registers.instrument_in_use")
    assert p["params"] == {"name": ins["serial"], "sessions": 1, "campaigns": 2, "pointing_models": 1}


def test_a_base_point_and_a_campaign_in_use(api):
    bp = base_point(api)
    camp = campaign(api, base_point_id=bp["id"])
    p = refused(api, f"/api/v1/base-points/{bp['id']}", "registers.base_point_in_use")
    assert p["params"] == {"name": bp["name"], "sessions": 0, "campaigns": 1}
    session(api, campaign_id=camp["id"], campaign_phase="pre")
    session(api, campaign_id=camp["id"], campaign_phase="post")
    p = refused(api, f"/api/v1/campaigns/{camp['id']}", "registers.campaign_in_use")
    assert p["params"] == {"name": camp["name"], "sessions": 2}


def test_a_failure_half_way_leaves_nothing_deleted(api, monkeypatch):
    s = site(api)
    url = f"/api/v1/sites/{s['id']}"

    def broken(db, row):
        db.delete(row)
        db.flush()
        raise RuntimeError("disk full")  # after the audit entry and the DELETE were flushed

    monkeypatch.setattr(registers, "delete_row", broken)
    assert api.client.delete(url, headers=api.h("supervisor")).status_code == 500
    assert api.client.get(url, headers=api.h("supervisor")).json() == s
    assert not [e for e in trail(api, "sites", s["id"]) if e["action"] == "delete"]


def test_a_deleted_id_is_never_given_again(api):
    """SQLite would give the newest row's id to the next row: a cached id, or the audit trail,
    would then name another record."""
    for make, kind in ((site, "sites"), (instrument, "instruments"), (catalog, "catalogs")):
        old = make(api)
        r = api.client.delete(f"/api/v1/{kind}/{old['id']}", headers=api.h("supervisor"))
        assert r.status_code == 204
        new = make(api)
        assert new["id"] > old["id"]
        assert [e["action"] for e in trail(api, kind, new["id"])] == ["create"]


def test_every_foreign_key_into_a_register_is_counted():
    """REFERRERS lists every foreign key into a deletable table (a catalog's stars excepted)."""
    counted = {(model.__tablename__, column.key, table.__tablename__)
               for model, uses in registers.REFERRERS.items() for table, column, _name in uses}
    targets = {model.__tablename__ for model in registers.REFERRERS}
    found = {(fk.column.table.name, fk.parent.name, table.name)
             for table in m.Base.metadata.tables.values() for fk in table.foreign_keys
             if fk.column.table.name in targets and table.name != "stars"}
    assert found == counted


def defaults(api) -> list[int]:
    return [c["id"] for c in api.client.get("/api/v1/catalogs", headers=api.h("observer")).json()
            if c["is_default"]]


def test_one_default_catalog_and_what_may_not_be_deleted(api):
    sup = api.h("supervisor")
    cats = api.client.get("/api/v1/catalogs", headers=sup).json()
    (builtin,) = [c for c in cats if c["source_format"] == "hipparcos2"]
    assert defaults(api) == [builtin["id"]]
    p = refused(api, f"/api/v1/catalogs/{builtin['id']}", "registers.catalog_builtin")
    assert p["params"] == {"name": builtin["name"]}

    mine = catalog(api)
    url = f"/api/v1/catalogs/{mine['id']}"
    assert api.client.patch(url, json={"is_default": True}, headers=api.h("observer")).status_code == 403
    r = api.client.patch(url, json={"is_default": True, "description": "field set"}, headers=sup)
    assert r.status_code == 200, r.text
    assert r.json()["is_default"] is True and r.json()["description"] == "field set"
    assert defaults(api) == [mine["id"]]
    # new sessions get the default; the built-in one is no longer it, and may still not be deleted
    assert session(api)["catalog_id"] == mine["id"]
    refused(api, f"/api/v1/catalogs/{builtin['id']}", "registers.catalog_builtin")
    # the default is not switched off, nor deleted: another is made the default
    r = api.client.patch(f"/api/v1/catalogs/{mine['id']}", json={"is_default": False}, headers=sup)
    assert r.status_code == 409 and r.json()["detail"][0]["code"] == "registers.catalog_default_off"
    assert defaults(api) == [mine["id"]]
    r = api.client.patch(f"/api/v1/catalogs/{mine['id']}", json={"is_default": None}, headers=sup)
    assert r.status_code == 422 and r.json()["detail"][0]["code"] == "registers.null_required"
    # in use by the session made above; and the default
    api.client.patch(f"/api/v1/catalogs/{builtin['id']}", json={"is_default": True}, headers=sup)
    assert defaults(api) == [builtin["id"]]
    p = refused(api, f"/api/v1/catalogs/{mine['id']}", "registers.catalog_in_use")
    assert p["params"] == {"name": mine["name"], "sessions": 1, "reductions": 0}
    other = catalog(api)
    api.client.patch(f"/api/v1/catalogs/{other['id']}", json={"is_default": True}, headers=sup)
    refused(api, f"/api/v1/catalogs/{other['id']}", "registers.catalog_default")
    api.client.patch(f"/api/v1/catalogs/{builtin['id']}", json={"is_default": True}, headers=sup)
    assert defaults(api) == [builtin["id"]]
    # each switch audited on both rows
    switches = sorted((e for e in trail(api, "catalogs", other["id"]) if e["action"] == "update"),
                      key=lambda e: e["id"])
    flips = [(e["before"]["is_default"], e["after"]["is_default"]) for e in switches]
    assert flips == [(False, True), (True, False)]
    assert api.client.delete(f"/api/v1/catalogs/{other['id']}", headers=sup).status_code == 204


def test_rename_a_catalog(api):
    sup = api.h("supervisor")
    a, b = catalog(api), catalog(api)
    url = f"/api/v1/catalogs/{a['id']}"
    r = api.client.patch(url, json={"name": b["name"]}, headers=sup)
    assert r.status_code == 409 and r.json()["detail"][0]["code"] == "registers.catalog_exists"
    new = uniq("renamed")
    r = api.client.patch(url, json={"name": new, "description": None}, headers=sup)
    assert r.status_code == 200, r.text
    got = api.client.get(url, headers=sup).json()
    assert got["name"] == new and got["description"] == "" and got["is_default"] is False
    assert got["n_stars"] == 2


def test_sessions_use_the_default_catalogs_own_stars(api):
    """A catalog made the default is the one read (not the bundled Hipparcos copy): a star it
    lacks is refused at ingest, one it holds is taken."""
    sup = api.h("supervisor")
    builtin = defaults(api)[0]
    mine = catalog(api)  # Sirius and Polaris only
    assert api.client.patch(f"/api/v1/catalogs/{mine['id']}", json={"is_default": True},
                            headers=sup).status_code == 200
    try:
        s = session(api)
        assert s["catalog_id"] == mine["id"]
        url = f"/api/v1/sessions/{s['id']}/sightings"
        reading = {"utc": "2024-03-01T20:00:00Z", "azimuth_deg": 120.0, "elevation_deg": 30.0}
        obs = api.h("observer")
        r = api.client.post(url, json=[{**reading, "target": "Vega", "client_id": "v"}], headers=obs)
        assert r.status_code == 422, r.text
        r = api.client.post(url, json=[{**reading, "target": "Sirius", "client_id": "s"}], headers=obs)
        assert r.status_code in (200, 201), r.text
    finally:
        api.client.patch(f"/api/v1/catalogs/{builtin}", json={"is_default": True}, headers=sup)
    assert defaults(api) == [builtin]
