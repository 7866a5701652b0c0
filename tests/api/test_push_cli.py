"""``starcal push``: an exchange file (new or given session, twice: stored once), a spool
filled while the server was unreachable then drained, and exit 2 naming the field."""

from __future__ import annotations

import hashlib
import json
import uuid

import pytest
from live_server import free_port, serving
from sqlalchemy import func, select
from starcal.cli import main
from starcal.client import Spool, client_id
from starcal.db import models as m


@pytest.fixture(scope="module")
def live(api):
    """The test app served over real HTTP; its base URL."""
    with serving(api.app) as url:
        yield url


@pytest.fixture
def key(api, monkeypatch) -> str:
    r = api.client.post("/api/v1/api-keys", json={"name": f"push {uuid.uuid4().hex[:6]}",
                                                   "user_id": api.users["observer"]},
                        headers=api.h("admin"))  # admins make keys for other accounts
    monkeypatch.setenv("STARCAL_API_KEY", r.json()["key"])
    return r.json()["key"]


DOC = {"format": "starcal-observations/1", "method": "time_angle",
       "site": {"latitude_deg": 39.9, "longitude_deg": 116.4, "height_m": 50},
       "sightings": [{"target": t, "utc": f"2024-05-01T21:00:{k:02d}.500Z", "azimuth_deg": 10.0 + k,
                      "elevation_deg": 40.0, "face": "L"} for k, t in enumerate(["Polaris", "Vega"] * 6)]}


def _count(api, session_id: int) -> int:
    with api.database.session() as s:
        return s.scalar(select(func.count()).select_from(m.Sighting)
                        .where(m.Sighting.session_id == session_id))


def _push(capsys, *args) -> tuple[int, dict | str, str]:
    code = main(["push", *map(str, args)])
    out, err = capsys.readouterr()
    try:
        return code, json.loads(out), err
    except json.JSONDecodeError:
        return code, out, err


def test_push_a_file_twice_stores_it_once(api, live, key, tmp_path, capsys):
    path = tmp_path / "night.json"
    path.write_text(json.dumps(DOC))
    code, out, err = _push(capsys, path, "--server", live, "--create-session", "--station", "T1",
                           "--batch", "5", "--json")
    assert code == 0, err
    sid = out["session_id"]
    assert (out["sent"], out["stored_now"], out["requests"], out["pending"]) == (12, 12, 3, 0)
    code, out, err = _push(capsys, path, "--server", live, "--session", sid, "--station", "T1", "--json")
    assert code == 0 and (out["stored_now"], out["already_stored"]) == (0, 12)
    assert _count(api, sid) == 12
    with api.database.session() as s:
        row = s.scalars(select(m.Sighting).where(m.Sighting.session_id == sid)
                        .order_by(m.Sighting.id)).first()
        sess = s.get(m.ObservationSession, sid)
        assert sess.method == "time_angle" and sess.site["latitude_deg"] == 39.9
    digest = hashlib.sha256(path.read_bytes()).hexdigest()
    assert row.client_id == client_id("T1", f"{digest}/0")
    assert row.raw == {**DOC["sightings"][0], "client_id": row.client_id}  # exactly as written


def test_unreachable_server_keeps_the_file_in_the_spool(api, live, key, tmp_path, capsys):
    sid = api.client.post("/api/v1/sessions", json={"method": "time_angle"},
                          headers={"X-API-Key": key}).json()["id"]
    path, spool = tmp_path / "night.json", tmp_path / "station.spool"
    path.write_text(json.dumps(DOC))
    dead = f"http://127.0.0.1:{free_port()}"
    code, out, err = _push(capsys, path, "--server", dead, "--session", sid, "--spool", spool,
                           "--attempts", "2", "--json")
    assert code == 1 and "server unreachable" in err and f"kept in {spool}" in err
    assert out["pending"] == 12 and _count(api, sid) == 0
    with Spool(spool) as sp:
        assert sp.pending() == 12
    code, out, err = _push(capsys, spool, "--server", live)
    assert code == 0, err
    assert "12 sent (12 stored now, 0 already stored)" in out
    assert _count(api, sid) == 12
    code, out, err = _push(capsys, spool, "--server", live, "--json")
    assert code == 0 and out["sent"] == 0 and out["pending"] == 0


@pytest.mark.parametrize(("mutate", "args", "field"), [
    (lambda d: d["sightings"][3].update(elevation_deg=95.0), ["--create-session"],
     "sightings[3].elevation_deg"),
    (lambda d: d["sightings"][0].update(target="No Such Star"), ["--create-session"], "sightings[0].target"),
    (lambda d: None, [], "--session"),
    (lambda d: None, ["--create-session", "--batch", "0"], "--batch"),
    (lambda d: None, ["--session", "1", "--create-session"], "--session"),
])
def test_bad_input_exits_2_naming_the_field(api, live, key, tmp_path, capsys, mutate, args, field):
    doc = json.loads(json.dumps(DOC))
    mutate(doc)
    path = tmp_path / "night.json"
    path.write_text(json.dumps(doc))
    code, out, err = _push(capsys, path, "--server", live, *args)
    assert code == 2 and out == ""
    assert f"starcal: error: {field}: " in err
    if field == "sightings[0].target":  # the session made for it is named, to push into again
        assert "--create-session: session " in err and "push it with --session" in err


def test_missing_key_and_missing_file(api, live, tmp_path, capsys, monkeypatch):
    monkeypatch.delenv("STARCAL_API_KEY", raising=False)
    path = tmp_path / "night.json"
    path.write_text(json.dumps(DOC))
    code, _, err = _push(capsys, path, "--server", live, "--create-session")
    assert code == 2 and "STARCAL_API_KEY: set STARCAL_API_KEY" in err
    code, _, err = _push(capsys, tmp_path / "none.json", "--server", live, "--create-session")
    assert code == 2 and "FILE: no such file" in err
    monkeypatch.setenv("STARCAL_API_KEY", "sk_000000000000_nope")
    code, _, err = _push(capsys, path, "--server", live, "--create-session")
    assert code == 2 and "HTTP 401" in err
    code, _, err = _push(capsys, path, "--server", "starcal:8000", "--create-session")
    assert code == 2 and "--server: " in err
