"""Earth orientation as one checked, traceable store in the database (issue 12), both engines.

Uploads are checked line by line and refused whole; every report names the upload in use
(id and SHA-256); an admin activates an earlier upload; ``starcal eop load`` writes the same
store; two app processes on one database use the same table.
"""

from __future__ import annotations

import hashlib
import io
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest
from astropy.time import Time
from astropy.utils import iers
from fastapi.testclient import TestClient
from generators.arc_truth import make_night
from sqlalchemy import func, select
from starcal.api.app import create_app
from starcal.api.security import make_token
from starcal.config import Settings, get_settings
from starcal.db import models as m
from starcal.db.session import Database

LINES = Path(iers.IERS_A_FILE).read_text().splitlines()


@pytest.fixture(scope="module")
def night():
    return make_night(8, n_pairs=4)


def finals(night, shift_s: float = 0.0) -> str:
    """The bundled table from 400 days before the night on, UT1−UTC shifted by ``shift_s``."""
    mjd0 = Time(night.doc["sightings"][0]["utc"].rstrip("Z"), scale="utc").mjd - 400
    out = []
    for line in LINES:
        if float(line[7:15]) < mjd0:
            continue
        a, b = line[58:68], line[154:165]  # Bulletin A and B (astropy prefers B)
        if a.strip() and shift_s:
            line = line[:58] + f"{float(a) + shift_s:10.7f}" + line[68:]
        if b.strip() and shift_s:
            line = line[:154] + f"{float(b) + shift_s:11.7f}" + line[165:]
        out.append(line)
    return "\n".join(out) + "\n"


def n_uploads(api) -> int:
    with api.database.session() as s:
        return s.scalar(select(func.count()).select_from(m.EopUpload))


def upload(api, content, who="supervisor", client=None):
    return (client or api.client).post("/api/v1/eop", json={"filename": "finals2000A.data",
                                                            "content": content}, headers=api.h(who))


def reduce(client, night, headers) -> dict:
    r = client.post("/api/v1/reductions", json=night.doc, headers=headers)
    assert r.status_code == 200, r.text
    return r.json()["provenance"]


def test_an_implausible_upload_is_refused_by_line_and_nothing_stored(api, night):
    lines = finals(night).splitlines()
    before = n_uploads(api)
    bad = lines[:]
    bad[20] = bad[20][:58] + f"{5.0:10.7f}" + bad[20][68:]  # DUT1 = +5 s
    r = upload(api, "\n".join(bad))
    assert r.status_code == 422, r.text
    d = r.json()["detail"][0]
    assert d["field"] == "content" and d["message"].startswith("line 21: UT1-UTC = 5.0")
    r = upload(api, "\n".join(lines[:3] + lines[4:]))  # a day missing is fine, MJD must increase
    assert r.status_code == 201, r.text
    r = upload(api, "\n".join(lines[:3] + [lines[5]] + lines[4:]))
    assert r.status_code == 422 and r.json()["detail"][0]["message"].startswith("line 5: MJD")
    r = upload(api, "\n".join(lines), who="observer")
    assert r.status_code == 403
    r = api.client.post("/api/v1/eop", json={"filename": "..", "content": "\n".join(lines)},
                        headers=api.h("supervisor"))
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "filename"
    assert n_uploads(api) == before + 1


def test_reports_name_the_upload_and_an_admin_rolls_back(api, night):
    first = upload(api, finals(night)).json()
    second = upload(api, finals(night, 0.01)).json()
    assert first["filename"] == second["filename"] and first["sha256"] != second["sha256"]
    assert second["sha256"] == hashlib.sha256(finals(night, 0.01).encode()).hexdigest()
    listed = api.client.get("/api/v1/eop", headers=api.h("observer")).json()
    assert [u["id"] for u in listed if u["active"]] == [second["id"]]

    prov = reduce(api.client, night, api.h("observer"))
    assert prov["eop_upload"] == {"id": second["id"], "filename": "finals2000A.data",
                                  "sha256": second["sha256"]}
    assert prov["eop"]["source"] == "user" and f"upload {second['id']}" in prov["eop"]["sources"][0]
    dut1_second = prov["eop"]["dut1_s"]

    url = f"/api/v1/eop/{first['id']}/activate"
    assert api.client.post(url, headers=api.h("supervisor")).status_code == 403
    assert api.client.post("/api/v1/eop/999999/activate", headers=api.h("admin")).status_code == 404
    r = api.client.post(url, headers=api.h("admin"))
    assert r.status_code == 200 and r.json()["active"] is True
    prov = reduce(api.client, night, api.h("observer"))
    assert prov["eop_upload"]["id"] == first["id"] and prov["eop_upload"]["sha256"] == first["sha256"]
    shift = dut1_second["min"] - prov["eop"]["dut1_s"]["min"]
    assert shift == pytest.approx(0.01, abs=1e-6)
    log = api.client.get("/api/v1/audit", params={"entity": "eop_uploads", "entity_id": first["id"]},
                         headers=api.h("admin")).json()
    assert log[0]["action"] == "activate" and log[0]["username"] == "admin"
    assert log[0]["before"]["active"]["id"] == second["id"]

    # a stored reduction keeps the same provenance; the frozen context names the upload too
    sess = api.client.post("/api/v1/sessions", json={"method": "arc_length", "site": night.doc["site"]},
                           headers=api.h("observer")).json()
    su = f"/api/v1/sessions/{sess['id']}"
    sightings = [{**s, "client_id": f"eop-{i}"} for i, s in enumerate(night.doc["sightings"])]
    api.client.post(f"{su}/sightings", json=sightings, headers=api.h("observer")).raise_for_status()
    red = api.client.post(f"{su}/reduce", json={}, headers=api.h("observer")).json()
    assert red["provenance"]["eop_upload"]["id"] == first["id"]
    r = api.client.patch(su, json={"status": "submitted"}, headers=api.h("observer"))
    assert r.json()["frozen_context"]["eop_upload"]["id"] == first["id"]


def test_two_app_processes_on_one_database_agree(api, night, tmp_path):
    other = Settings(data_dir=tmp_path / "other", database_url=api.settings.database_url,
                     secret_key=api.settings.secret_key, warm_history_on_start=False)
    database = Database(api.settings.database_url)
    try:
        with TestClient(create_app(other, database), raise_server_exceptions=False) as second:
            token = make_token(second.app.state.secret_key, api.users["admin"], "admin", 3600)
            h = {"Authorization": f"Bearer {token}"}
            up = upload(api, finals(night, -0.02), client=second).json()  # through the second app
            prov = reduce(api.client, night, api.h("observer"))  # reduced by the first
            assert prov["eop_upload"]["id"] == up["id"] and prov["eop"]["source"] == "user"
            assert reduce(second, night, h) == prov
            earlier = api.client.get("/api/v1/eop", headers=api.h("observer")).json()[1]
            assert api.client.post(f"/api/v1/eop/{earlier['id']}/activate",
                                   headers=api.h("admin")).status_code == 200
            assert reduce(second, night, h)["eop_upload"]["id"] == earlier["id"]
            assert [u["id"] for u in second.get("/api/v1/eop", headers=h).json() if u["active"]] == \
                [earlier["id"]]
    finally:
        database.dispose()


def test_cli_eop_load_writes_the_store_the_api_reads(api, night, tmp_path, monkeypatch):
    from starcal.cli import main

    monkeypatch.setenv("STARCAL_DATABASE_URL", api.settings.database_url)
    monkeypatch.setenv("STARCAL_DATA_DIR", str(tmp_path / "cli"))
    get_settings.cache_clear()
    try:
        good = tmp_path / "finals2000A.daily"
        good.write_text(finals(night, 0.03))
        out = io.StringIO()
        with redirect_stdout(out):
            assert main(["eop", "load", str(good)]) == 0
        listed = api.client.get("/api/v1/eop", headers=api.h("observer")).json()
        assert listed[0]["filename"] == "finals2000A.daily" and listed[0]["active"] is True
        assert f"upload {listed[0]['id']}" in out.getvalue()
        assert reduce(api.client, night, api.h("observer"))["eop_upload"]["id"] == listed[0]["id"]

        lines = finals(night).splitlines()
        lines[7] = lines[7][:18] + f"{1.5:9.6f}" + lines[7][27:]
        bad = tmp_path / "bad.data"
        bad.write_text("\n".join(lines))
        err = io.StringIO()
        with redirect_stderr(err), redirect_stdout(io.StringIO()):
            assert main(["eop", "load", str(bad)]) == 2
        assert "FILE: line 8: polar motion x = 1.5" in err.getvalue()
        assert api.client.get("/api/v1/eop", headers=api.h("observer")).json()[0]["id"] == listed[0]["id"]
    finally:
        get_settings.cache_clear()
