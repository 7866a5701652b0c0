"""Repository functions and table constraints on SQLite and PostgreSQL."""

from __future__ import annotations

import itertools
from datetime import UTC, date, datetime, timedelta

import numpy as np
import pytest
from sqlalchemy import func, select
from sqlalchemy.exc import IntegrityError
from starcal.astro.catalog import read_os_bsc
from starcal.astro.stars import default_catalog
from starcal.db import audit as adb
from starcal.db import catalogs, sightings
from starcal.db import models as m
from starcal.db import reductions as rdb
from starcal.db import sessions as sessions_db
from starcal.db.security import hash_password, verify_password
from starcal.db.sessions import HistoryFilter
from starcal.exchange import SightingIn

_n = itertools.count()


class Actor:
    def __init__(self, user: m.User):
        self.user_id, self.username, self.api_key_id = user.id, user.username, None


@pytest.fixture(scope="module")
def people(database):
    with database.session() as s:
        obs = adb.create(s, None, m.User(username="obs", role="observer", password_hash="x"))
        sup = adb.create(s, None, m.User(username="sup", role="supervisor", password_hash="x"))
        return Actor(obs), Actor(sup)


def new_session(s, actor, **kw) -> m.ObservationSession:
    return adb.create(s, actor, m.ObservationSession(method=kw.pop("method", "arc_length"),
                                                      observer_id=actor.user_id, options={}, **kw))


def test_sightings_round_trip_exactly(database, people):
    obs, _ = people
    raw = {"target": "Vega", "utc": "2024-05-01T20:00:00.123456Z", "azimuth_deg": 0.1 + 0.2,
           "elevation_deg": 45.000000000000014, "temperature_c": -3.25, "client_id": "a"}
    with database.session() as s:
        sess = new_session(s, obs)
        (row, stored), = sightings.add_sightings(s, obs, sess, [(SightingIn.model_validate(raw), raw)])
        assert stored
        sid = sess.id
    with database.session() as s:
        got = sightings.list_sightings(s, sid)[0]
        assert got.raw == raw
        assert got.azimuth_deg == 0.1 + 0.2 and got.elevation_deg == 45.000000000000014
        assert got.utc == datetime(2024, 5, 1, 20, 0, 0, 123456, tzinfo=UTC)
        assert got.utc.tzinfo is not None
        assert got.created_at.tzinfo is not None


def test_client_id_is_unique_per_session_in_the_database(database, people):
    obs, _ = people
    with database.session() as s:
        a, b = new_session(s, obs), new_session(s, obs)
        ids = (a.id, b.id)
    base = {"target": "Vega", "azimuth_deg": 1.0, "elevation_deg": 40.0, "raw": {}}
    with database.session() as s:  # the same client_id in two sessions, and NULLs, are fine
        s.add_all([m.Sighting(session_id=ids[0], client_id="x", **base),
                   m.Sighting(session_id=ids[1], client_id="x", **base),
                   m.Sighting(session_id=ids[0], client_id=None, **base),
                   m.Sighting(session_id=ids[0], client_id=None, **base)])
    with pytest.raises(IntegrityError), database.session() as s:
        s.add(m.Sighting(session_id=ids[0], client_id="x", **base))
        s.flush()
    with database.session() as s:
        assert s.scalar(select(func.count()).select_from(m.Sighting)
                        .where(m.Sighting.session_id == ids[0])) == 3


def test_add_sightings_dedupes_batch_and_stored(database, people):
    obs, _ = people
    rows = [{"target": "Vega", "azimuth_deg": float(i), "elevation_deg": 40.0, "client_id": f"c{i % 3}"}
            for i in range(5)]
    items = [(SightingIn.model_validate(r), r) for r in rows]
    with database.session() as s:
        sess = new_session(s, obs)
        out = sightings.add_sightings(s, obs, sess, items)
        assert [st for _, st in out] == [True, True, True, False, False]
        assert out[3][0]["id"] == out[0][0]["id"] and out[4][0]["id"] == out[1][0]["id"]
        again = sightings.add_sightings(s, obs, sess, items[:2])
        assert [st for _, st in again] == [False, False]
        assert [r.id for r, _ in again] == [out[0][0]["id"], out[1][0]["id"]]
        entries = s.scalars(select(m.AuditEntry).where(
            m.AuditEntry.entity == "sightings", m.AuditEntry.entity_id.in_([r["id"] for r, _ in out]))).all()
        assert len(entries) == 1  # one entry for the batch, none for the retry
        assert entries[0].entity_id == out[0][0]["id"] and entries[0].action == "create"
        assert entries[0].after == {"session_id": sess.id, "count": 3,
                                    "ids": [r["id"] for r, _ in out[:3]]}
        assert [r.azimuth_deg for r in sightings.list_sightings(s, sess.id)] == [0.0, 1.0, 2.0]


def test_exclusion_flags_never_touch_the_reading(database, people):
    obs, sup = people
    raw = {"target": "Deneb", "azimuth_deg": 33.3, "elevation_deg": 55.5}
    with database.session() as s:
        sess = new_session(s, obs)
        (row, _), = sightings.add_sightings(s, obs, sess, [(SightingIn.model_validate(raw), raw)])
        sighting = s.get(m.Sighting, row["id"])
        sightings.set_exclusion(s, sup, sighting, True, "star behind a cloud")
        sid = sighting.id
    with database.session() as s:
        got = s.get(m.Sighting, sid)
        assert (got.excluded, got.exclusion_reason, got.excluded_by_id) == (True, "star behind a cloud",
                                                                              sup.user_id)
        assert (got.azimuth_deg, got.elevation_deg, got.raw) == (33.3, 55.5, raw)
        entry = adb.list_audit(s, "sightings", sid)[0]
        assert entry.action == "exclude" and entry.username == "sup"
        assert entry.before["excluded"] is False and entry.after["excluded"] is True
        doc = sessions_db.session_document(s, s.get(m.ObservationSession, got.session_id), [got])
        assert doc["sightings"][0] == {**raw, "excluded": True, "exclusion_reason": "star behind a cloud"}


def test_session_document_fills_default_meteo_and_site(database, people):
    obs, _ = people
    with database.session() as s:
        site = adb.create(s, obs, m.Site(name=f"site-{next(_n)}", latitude_deg=30.5, longitude_deg=114.3,
                                          height_m=25.0))
        bp = adb.create(s, obs, m.BasePoint(name=f"bp-{next(_n)}", latitude_deg=30.51, longitude_deg=114.31))
        sess = new_session(s, obs, site_id=site.id, base_point_id=bp.id, temperature_c=8.0,
                           pressure_hpa=1010.0, eop={"dut1_s": -0.1})
        raw = [{"target": "Vega", "azimuth_deg": 1.0, "elevation_deg": 40.0, "temperature_c": 9.5},
               {"target": "Vega", "azimuth_deg": 2.0, "elevation_deg": 41.0}]
        sightings.add_sightings(s, obs, sess, [(SightingIn.model_validate(r), r) for r in raw])
        doc = sessions_db.session_document(s, sess, sightings.list_sightings(s, sess.id), {"faces": "both"})
    assert doc["site"] == {"latitude_deg": 30.5, "longitude_deg": 114.3, "height_m": 25.0,
                           "approximate": False}
    assert (doc["known_latitude_deg"], doc["known_longitude_deg"]) == (30.51, 114.31)
    assert doc["eop"] == {"dut1_s": -0.1} and doc["options"] == {"faces": "both"}
    assert [x["temperature_c"] for x in doc["sightings"]] == [9.5, 8.0]  # own value kept
    assert [x["pressure_hpa"] for x in doc["sightings"]] == [1010.0, 1010.0]


def test_catalog_round_trip_is_exact(database):
    cat = default_catalog(2.0)
    with database.session() as s:
        row = catalogs.store_catalog(s, None, cat, f"bright-{next(_n)}", "hipparcos2")
        back = catalogs.catalog_from_db(s, row.id)
    assert row.n_stars == len(cat) == len(back)
    for name in ("hip", "ra_rad", "dec_rad", "pmra_cosdec_masyr", "pmdec_masyr", "parallax_mas", "mag"):
        a, b = getattr(cat, name), getattr(back, name)
        np.testing.assert_allclose(b, a, rtol=2e-16, atol=0, err_msg=name)  # degrees ↔ radians only
    assert list(back.label) == list(cat.label)


def test_search_stars_by_name_hip_and_sky_box(database, data_dir):
    path = data_dir / "os-bright-star-catalog" / "os-bright-star-catalog-hip.utf8"
    text = path.read_text(encoding="utf-8")
    cat, _names = read_os_bsc(text, "osbsc")
    with database.session() as s:
        row = catalogs.store_catalog(s, None, cat, f"osbsc-{next(_n)}", "os-bsc")
        cid = row.id
        polaris = catalogs.search_stars(s, cid, q="Polaris")
        assert [x.hip for x in polaris] == [11767]
        assert [x.hip for x in catalogs.search_stars(s, cid, q="alpha UMi")] == [11767]  # names table
        assert [x.hip for x in catalogs.search_stars(s, cid, hip=32349)] == [32349]       # Sirius
        box = catalogs.search_stars(s, cid, ra_min_deg=350, ra_max_deg=10, dec_min_deg=-10, dec_max_deg=10,
                                limit=1000)
        assert box and all((x.ra_deg >= 350 or x.ra_deg <= 10) and -10 <= x.dec_deg <= 10 for x in box)
        ra, dec = np.degrees(cat.ra_rad), np.degrees(cat.dec_rad)
        want = int(np.sum(((ra >= 350) | (ra <= 10)) & (dec >= -10) & (dec <= 10)))
        assert len(box) == want
        bright = catalogs.search_stars(s, cid, mag_max=0.5, limit=1000)
        assert len(bright) == int(np.sum(cat.mag <= 0.5))
        assert [x.mag for x in bright] == sorted(x.mag for x in bright)  # brightest first


def test_history_filters_and_latest_versions(database, people):
    obs, sup = people
    t0 = datetime(2023, 6, 1, 21, tzinfo=UTC)
    with database.session() as s:
        inst = adb.create(s, sup, m.Instrument(kind="theodolite", serial=f"T-{next(_n)}"))
        sessions = [new_session(s, obs, instrument_id=inst.id, started_at=t0 + timedelta(days=d))
                    for d in (0, 1, 2)]
        for sess, versions in zip(sessions, (1, 2, 0), strict=True):
            for v in range(versions):
                rdb.store_reduction(s, obs, sess, {"v": v}, {"provenance": {"v": v}, "value": v}, [])
        ids = [x.id for x in sessions]
    with database.session() as s:
        flt = HistoryFilter(instrument_id=inst.id)
        assert [x.id for x in sessions_db.list_sessions(s, flt)] == ids[::-1]
        flt = HistoryFilter(instrument_id=inst.id, date_from=date(2023, 6, 2), date_to=date(2023, 6, 2))
        assert [x.id for x in sessions_db.list_sessions(s, flt)] == [ids[1]]
        all_red = rdb.list_reductions(s, HistoryFilter(instrument_id=inst.id))
        assert len(all_red) == 3
        latest = rdb.list_reductions(s, HistoryFilter(instrument_id=inst.id), latest_only=True)
        assert sorted((r.session_id, r.version) for r, _ in latest) == [(ids[0], 1), (ids[1], 2)]
        assert {r.provenance["v"] for r, _ in latest} == {0, 1}
        assert rdb.next_reduction_version(s, ids[1]) == 3


def test_check_constraints_refuse_bad_enums(database):
    for bad in (m.User(username=f"u{next(_n)}", role="wizard", password_hash="x"),
                m.Instrument(kind="sextant", serial=f"S{next(_n)}")):
        with pytest.raises(IntegrityError), database.session() as s:
            s.add(bad)
            s.flush()


def test_passwords_are_argon2id_and_verify():
    h = hash_password("correct horse battery")
    assert h.startswith("$argon2id$") and "correct" not in h
    assert verify_password(h, "correct horse battery")
    assert not verify_password(h, "correct horse battery!")
    assert not verify_password("not-a-hash", "x")


def test_bulk_json_text_reads_back_as_given():
    """The bulk inserts' JSON text: orjson, and json.dumps where orjson refuses (ints > 64 bits)."""
    import json

    for value in ({"a": 1.0000000000000002, "b": [1e-05, -0.0, "织女一"], "c": None},
                  {"n": 2**70, "x": 0.1}):
        assert json.loads(sightings._json_text(value)) == value
