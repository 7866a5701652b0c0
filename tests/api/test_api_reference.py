"""Catalogs, instruments, sites, base points, campaigns, EOP uploads and the reduction
history over REST (SQLite and PostgreSQL)."""

from __future__ import annotations

import itertools
from pathlib import Path

import astropy_iers_data
import numpy as np
import pytest
from astropy.time import Time
from generators.arc_truth import make_night
from starcal.astro import eop as eop_mod
from starcal.astro.catalog import read_os_bsc

_n = itertools.count()


def uniq(prefix: str) -> str:
    return f"{prefix}-{next(_n)}"


def test_default_catalog_listed_and_searchable(api):
    h = api.h("observer")
    cats = api.client.get("/api/v1/catalogs", headers=h).json()
    default = [c for c in cats if c["is_default"]]
    assert len(default) == 1 and default[0]["name"] == "hipparcos2" and default[0]["n_stars"] > 100
    cid = default[0]["id"]
    r = api.client.get(f"/api/v1/catalogs/{cid}/stars", params={"q": "Polaris"}, headers=h)
    assert [s["hip"] for s in r.json()] == [11767]
    star = r.json()[0]
    assert abs(star["ra_deg"] - 37.946) < 0.01 and abs(star["dec_deg"] - 89.264) < 0.01
    r = api.client.get(f"/api/v1/catalogs/{cid}/stars", params={"q": "勾陈一"}, headers=h)
    assert [s["hip"] for s in r.json()] == [11767]
    r = api.client.get(f"/api/v1/catalogs/{cid}/stars",
                       params={"dec_min_deg": 80, "limit": 1000}, headers=h)
    assert r.json() and all(s["dec_deg"] >= 80 for s in r.json())
    assert api.client.get("/api/v1/catalogs/2147483647/stars", headers=h).status_code == 404


def test_import_csv_and_os_bsc(api, data_dir):
    h = api.h("supervisor")
    csv_text = ("hip,name,ra_deg,dec_deg,pmra_cosdec_masyr,pmdec_masyr,parallax_mas,mag\n"
                "0,Test A,10.5,20.25,1.5,-2.5,10.0,3.3\n"
                "0,Test B,359.5,-10.0,,,,\n")
    r = api.client.post("/api/v1/catalogs", json={"name": uniq("csv"), "format": "csv",
                                                  "content": csv_text}, headers=h)
    assert r.status_code == 201, r.text
    cid = r.json()["id"]
    assert r.json()["n_stars"] == 2 and r.json()["source_format"] == "csv"
    stars = api.client.get(f"/api/v1/catalogs/{cid}/stars", params={"q": "test"}, headers=h).json()
    a = next(s for s in stars if s["name"] == "Test A")
    assert (a["ra_deg"], a["dec_deg"], a["pmdec_masyr"], a["mag"]) == (10.5, 20.25, -2.5, 3.3)
    b = next(s for s in stars if s["name"] == "Test B")
    assert b["mag"] is None and b["parallax_mas"] == 0.0
    # the same name again is a conflict; a bad row is named
    r = api.client.post("/api/v1/catalogs", json={"name": r.json()["name"], "format": "csv",
                                                  "content": csv_text}, headers=h)
    assert r.status_code == 409 and r.json()["detail"][0]["field"] == "name"
    r = api.client.post("/api/v1/catalogs", json={"name": uniq("bad"), "format": "csv",
                                                  "content": "hip,ra_deg,dec_deg\n1,400,0\n"}, headers=h)
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "content: row 2.ra_deg"

    text = (data_dir / "os-bright-star-catalog" / "os-bright-star-catalog-hip.utf8").read_text("utf-8")
    lines = text.splitlines()[:300]
    r = api.client.post("/api/v1/catalogs", json={"name": uniq("osbsc"), "format": "os-bsc",
                                                  "content": "\n".join(lines)}, headers=h)
    assert r.status_code == 201, r.text
    want, _ = read_os_bsc("\n".join(lines))
    assert r.json()["n_stars"] == len(want)
    stars = api.client.get(f"/api/v1/catalogs/{r.json()['id']}/stars", params={"limit": 1000},
                           headers=h).json()
    got = {s["hip"]: s for s in stars}
    i = int(np.argmin(want.mag))
    assert np.isclose(np.radians(got[int(want.hip[i])]["ra_deg"]), want.ra_rad[i], rtol=1e-15)


def test_reduction_with_an_imported_catalog(api):
    """A session on an imported catalog reduces with it (and refuses stars it lacks)."""
    night = make_night(5, n_pairs=3)
    from starcal.astro.stars import default_catalog

    full = default_catalog()
    hips = {int(s["target"].split()[1]) for s in night.doc["sightings"] if s["target"].startswith("HIP")}
    rows = ["hip,name,ra_deg,dec_deg,pmra_cosdec_masyr,pmdec_masyr,parallax_mas,mag"]
    for hip in sorted(hips):
        j = full.index_of_hip(hip)
        values = (np.degrees(full.ra_rad[j]), np.degrees(full.dec_rad[j]), full.pmra_cosdec_masyr[j],
                  full.pmdec_masyr[j], full.parallax_mas[j], full.mag[j])
        rows.append(f"{hip},HIP {hip}," + ",".join(repr(float(v)) for v in values))
    sup = api.h("supervisor")
    r = api.client.post("/api/v1/catalogs", json={"name": uniq("night"), "format": "csv",
                                                  "content": "\n".join(rows)}, headers=sup)
    assert r.status_code == 201, r.text
    cat = r.json()
    obs = api.h("observer")
    sess = api.client.post("/api/v1/sessions", json={"method": "arc_length", "catalog_id": cat["id"],
                                                     "site": night.doc.get("site")}, headers=obs).json()
    url = f"/api/v1/sessions/{sess['id']}"
    r = api.client.post(f"{url}/sightings", json={"target": "Sirius", "azimuth_deg": 1, "elevation_deg": 30},
                        headers=obs)
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "target"
    api.client.post(f"{url}/sightings", json=night.doc["sightings"], headers=obs).raise_for_status()
    stored = api.client.post(f"{url}/reduce", json={}, headers=obs)
    assert stored.status_code == 201, stored.text
    assert stored.json()["provenance"]["catalog"]["name"] == cat["name"]
    plain = api.client.post("/api/v1/reductions", json=night.doc, headers=obs).json()
    # the imported RAs went through degrees (CSV, database): up to 2e-16 rad off, ~1e-11" in Δ
    assert stored.json()["report"]["pointing_error_arcsec"] == pytest.approx(
        plain["pointing_error_arcsec"], abs=1e-9)


def test_instruments_sites_base_points_campaigns(api):
    sup, obs = api.h("supervisor"), api.h("observer")
    c = api.client
    inst = c.post("/api/v1/instruments", json={"kind": "phototheodolite", "serial": uniq("PT"),
                                               "model": "TK-1", "owner": "range 3"}, headers=sup).json()
    assert c.post("/api/v1/instruments", json={"kind": "theodolite", "serial": inst["serial"]},
                  headers=sup).status_code == 409
    r = c.patch(f"/api/v1/instruments/{inst['id']}", json={"notes": "recollimated"}, headers=sup)
    assert r.json()["notes"] == "recollimated" and r.json()["serial"] == inst["serial"]
    site = c.post("/api/v1/sites", json={"name": uniq("Xinglong"), "latitude_deg": 40.3958,
                                         "longitude_deg": 117.5775, "height_m": 900}, headers=obs).json()
    bp = c.post("/api/v1/base-points", json={
        "name": uniq("BP"), "site_id": site["id"], "latitude_deg": 40.39581, "longitude_deg": 117.57749,
        "sigma_latitude_arcsec": 0.12, "sigma_longitude_s": 0.008, "source": "table 1"}, headers=sup)
    assert bp.status_code == 201 and bp.json()["sigma_longitude_s"] == 0.008
    assert c.post("/api/v1/base-points", json={"name": uniq("BP"), "site_id": 2147483647,
                                               "latitude_deg": 1, "longitude_deg": 2},
                  headers=sup).json()["detail"][0]["field"] == "site_id"
    camp = c.post("/api/v1/campaigns", json={
        "name": uniq("Campaign"), "observer_id": api.users["observer"], "instrument_id": inst["id"],
        "base_point_id": bp.json()["id"], "starts_on": "2024-04-01", "ends_on": "2024-06-30"}, headers=sup)
    assert camp.status_code == 201, camp.text
    cid = camp.json()["id"]
    r = c.post("/api/v1/campaigns", json={"name": uniq("C"), "starts_on": "2024-04-01",
                                          "ends_on": "2024-03-01"}, headers=sup)
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "ends_on"
    pre = c.post("/api/v1/sessions", json={"method": "equal_altitude", "campaign_id": cid,
                                           "campaign_phase": "pre", "base_point_id": bp.json()["id"],
                                           "instrument_id": inst["id"], "site_id": site["id"]},
                 headers=obs).json()
    post = c.post("/api/v1/sessions", json={"method": "equal_altitude", "campaign_id": cid,
                                            "campaign_phase": "post"}, headers=obs).json()
    got = c.get(f"/api/v1/campaigns/{cid}", headers=obs).json()
    assert got["session_ids"] == [pre["id"], post["id"]]
    doc = c.get(f"/api/v1/sessions/{pre['id']}/document", headers=obs).json()
    assert doc["known_longitude_deg"] == 117.57749 and doc["site"]["height_m"] == 900
    listed = c.get("/api/v1/sessions", params={"campaign_id": cid}, headers=obs).json()
    assert {s["id"] for s in listed} == {pre["id"], post["id"]}


def test_eop_upload_installs_the_table(api, tmp_path):
    finals = Path(astropy_iers_data.__file__).parent / "data" / "finals2000A.all"
    lines = finals.read_text().splitlines()
    # a shorter table, as finals2000A.data is: from 2022 on, with the predictions
    first = next(i for i, ln in enumerate(lines) if ln[:2] == "22")
    keep = lines[first:]
    r = api.client.post("/api/v1/eop", json={"filename": "finals2000A.data", "content": "\n".join(keep)},
                        headers=api.h("supervisor"))
    assert r.status_code == 201, r.text
    up = r.json()
    assert Time(up["mjd_first"], format="mjd").datetime.date().isoformat() == "2022-01-01"
    assert up["mjd_last"] > Time("2025-01-01").mjd
    installed = api.settings.eop_dir / eop_mod.USER_FILE_NAME
    assert installed.read_text().splitlines() == keep
    eo = eop_mod.earth_orientation(Time("2024-05-01T00:00:00", scale="utc"), None, api.settings.eop_dir)
    assert eo.source == "user"
    listed = api.client.get("/api/v1/eop", headers=api.h("observer")).json()
    assert listed[0]["id"] == up["id"] and "content" not in listed[0]
    r = api.client.post("/api/v1/eop", json={"content": "hello\nworld\n"}, headers=api.h("supervisor"))
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "content"
    assert installed.read_text().splitlines() == keep  # a bad file leaves the installed one alone


def test_reduction_history_endpoint(api):
    night = make_night(7, n_pairs=4)
    obs = api.h("observer")
    inst = api.client.post("/api/v1/instruments", json={"kind": "theodolite", "serial": uniq("H")},
                           headers=api.h("supervisor")).json()
    sess = api.client.post("/api/v1/sessions", json={"method": "arc_length", "instrument_id": inst["id"],
                                                     "started_at": night.doc["sightings"][0]["utc"]},
                           headers=obs).json()
    url = f"/api/v1/sessions/{sess['id']}"
    api.client.post(f"{url}/sightings", json=night.doc["sightings"], headers=obs).raise_for_status()
    for _ in range(2):
        api.client.post(f"{url}/reduce", json={}, headers=obs).raise_for_status()
    h = api.client.get("/api/v1/reductions", params={"instrument_id": inst["id"]}, headers=obs).json()
    assert [x["version"] for x in h] == [2, 1] and all(x["session_id"] == sess["id"] for x in h)
    latest = api.client.get("/api/v1/reductions", params={"instrument_id": inst["id"], "latest_only": True},
                            headers=obs).json()
    assert [x["version"] for x in latest] == [2]
    day = night.doc["sightings"][0]["utc"][:10]
    assert len(api.client.get("/api/v1/reductions", params={"instrument_id": inst["id"], "date_from": day,
                                                            "date_to": day}, headers=obs).json()) == 2
    assert api.client.get("/api/v1/reductions", params={"instrument_id": inst["id"], "date_to": "2000-01-01"},
                          headers=obs).json() == []
