"""starcal.client against the app (TestClient), on SQLite and PostgreSQL: station-key auth,
deterministic client ids, retries with backoff, and the spool drained in order exactly once."""

from __future__ import annotations

import hashlib
import sqlite3
import uuid

import httpx
import pytest
from sqlalchemy import func, select
from starcal.client import NAMESPACE, Backoff, Refused, Spool, Station, StationClient, client_id
from starcal.db import models as m

SERVER = "http://testserver"  # the TestClient's base URL


def uuid5_by_hand(namespace: uuid.UUID, name: str) -> str:
    """RFC 9562 §5.5 from the definition: SHA-1 of namespace bytes + name, version 5, variant 10."""
    h = bytearray(hashlib.sha1(namespace.bytes + name.encode("utf-8")).digest()[:16])
    h[6] = (h[6] & 0x0F) | 0x50
    h[8] = (h[8] & 0x3F) | 0x80
    return str(uuid.UUID(bytes=bytes(h)))


def test_client_ids_are_uuid5_of_station_and_record():
    ns = uuid5_by_hand(uuid.NAMESPACE_URL, "urn:starcal:station-record")
    assert str(NAMESPACE) == ns
    assert client_id("PT-3", 1234) == uuid5_by_hand(NAMESPACE, "PT-3:1234")
    assert client_id("PT-3", "1234") == client_id("PT-3", 1234)
    assert client_id("PT-3", 1234) != client_id("PT-4", 1234) != client_id("PT-3", 1235)
    with pytest.raises(ValueError, match="station"):
        client_id(" ", 1)
    with pytest.raises(ValueError, match="record_id"):
        client_id("PT-3", "")


def test_backoff_schedule():
    b = Backoff(attempts=9, first_s=0.25, factor=2.0, max_s=10.0, jitter=False)
    assert [b.delay_s(k) for k in range(8)] == [0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 10.0, 10.0]
    j = Backoff(first_s=0.25, max_s=10.0)
    for k in range(8):
        d = j.delay_s(k)
        assert b.delay_s(k) / 2 <= d <= b.delay_s(k)


def _key(api) -> str:
    r = api.client.post("/api/v1/api-keys", json={"name": f"station {uuid.uuid4().hex[:6]}",
                                                   "user_id": api.users["observer"]},
                        headers=api.h("admin"))  # admins make keys for other accounts
    assert r.status_code == 201, r.text
    return r.json()["key"]


def _session(api, key: str) -> int:
    r = api.client.post("/api/v1/sessions", json={"method": "time_angle", "title": "frames"},
                        headers={"X-API-Key": key})
    assert r.status_code == 201, r.text
    return r.json()["id"]


def frame(k: int) -> dict:
    return {"target": ("Polaris", "Vega")[k % 2], "utc": f"2024-05-01T21:{k // 3000 % 60:02d}:"
            f"{k // 50 % 60:02d}.{k % 50 * 20:03d}Z", "azimuth_deg": 0.5 + k * 1e-4,
            "elevation_deg": 40.0 + (k % 7) * 1e-3}


def _stored(api, session_id: int) -> list[tuple[int, str]]:
    with api.database.session() as s:
        return list(s.execute(select(m.Sighting.id, m.Sighting.client_id)
                              .where(m.Sighting.session_id == session_id).order_by(m.Sighting.id)))


class Flaky:
    """An http client whose first ``fail`` requests find no server; then the app answers."""

    def __init__(self, inner, fail: int):
        self.inner, self.fail, self.calls = inner, fail, 0

    def request(self, *a, **kw):
        self.calls += 1
        if self.calls <= self.fail:
            raise httpx.ConnectError("connection refused")
        return self.inner.request(*a, **kw)

    def close(self):
        pass


def test_spool_drains_in_order_exactly_once(api, tmp_path):
    key = _key(api)
    sid = _session(api, key)
    spool_path = tmp_path / "pt3.spool"
    client = StationClient(SERVER, key, http=api.client)
    with Station(SERVER, key, station="PT-3", spool=spool_path, client=client) as st:
        assert st.add(sid, [(k, frame(k)) for k in range(2500)]) == 2500
        assert st.add(sid, [(k, frame(k)) for k in range(2490, 2500)]) == 0  # kept once locally
        res = st.flush(batch=1000)
        assert (res.sent, res.stored_now, res.already_stored, res.requests, res.pending) == \
            (2500, 2500, 0, 3, 0)
    rows = _stored(api, sid)
    expected = [client_id("PT-3", k) for k in range(2500)]
    assert [c for _, c in rows] == expected  # every frame once, in the station's order
    # power lost after the server stored but before the spool marked: all pending again
    with sqlite3.connect(spool_path) as db:
        db.execute("UPDATE spool SET sent_at = NULL, sighting_id = NULL")
    with Spool(spool_path) as sp:
        assert sp.pending() == 2500
        res = sp.drain(StationClient(SERVER, key, http=api.client), batch=700)
        assert (res.sent, res.stored_now, res.already_stored, res.requests) == (2500, 0, 2500, 4)
    assert _stored(api, sid) == rows
    # the raw JSON is stored exactly as the station built it
    with api.database.session() as s:
        raw = s.scalar(select(m.Sighting.raw).where(m.Sighting.client_id == expected[17]))
    assert raw == {**frame(17), "client_id": expected[17]}


def test_retries_through_an_outage_then_gives_up_keeping_the_rows(api, tmp_path):
    key = _key(api)
    sid = _session(api, key)
    waits: list[float] = []
    flaky = Flaky(api.client, fail=3)
    client = StationClient(SERVER, key, http=flaky, sleep=waits.append,
                           backoff=Backoff(attempts=5, first_s=0.1, jitter=False))
    with Station(SERVER, key, station="PT-4", spool=tmp_path / "s", client=client) as st:
        st.add(sid, [(k, frame(k)) for k in range(10)])
        res = st.flush()
        assert (res.sent, res.stored_now, res.pending, res.unreachable) == (10, 10, 0, None)
        assert client.failures == 3 and waits == [0.1, 0.2, 0.4]
        # the server stays away: the drain stops, the rows wait in the spool
        down = StationClient(SERVER, key, http=Flaky(api.client, fail=10**9), sleep=waits.append,
                             backoff=Backoff(attempts=3, jitter=False))
        st.add(sid, [(k, frame(k)) for k in range(10, 25)])
        res = st.spool.drain(down)
        assert res.sent == 0 and res.pending == 15 and "3 attempts" in res.unreachable
        assert len(_stored(api, sid)) == 10
        assert st.flush().sent == 15
    assert [c for _, c in _stored(api, sid)] == [client_id("PT-4", k) for k in range(25)]


def test_refusals_are_raised_with_the_field_and_keep_the_rows(api, tmp_path):
    key = _key(api)
    sid = _session(api, key)
    with Station(SERVER, key, station="PT-5", spool=tmp_path / "s",
                 client=StationClient(SERVER, key, http=api.client)) as st:
        st.add(sid, [(0, frame(0)), (1, {**frame(1), "target": "No Such Star"})])
        with pytest.raises(Refused) as exc:
            st.flush()
        assert exc.value.status == 422 and exc.value.detail[0]["field"] == "sightings[1].target"
        assert st.spool.pending() == 2 and _stored(api, sid) == []
        with pytest.raises(ValueError, match=r"records\[0\].client_id"):
            st.add(sid, [(5, {**frame(5), "client_id": "something-else"})])
    bad = StationClient(SERVER, "sk_000000000000_wrong", http=api.client)
    with pytest.raises(Refused) as exc:
        bad.post_sightings(sid, [frame(0)])
    assert exc.value.status == 401


def test_one_spool_several_sessions_in_arrival_order(api, tmp_path):
    key = _key(api)
    a, b = _session(api, key), _session(api, key)
    with Station(SERVER, key, station="PT-6", spool=tmp_path / "s",
                 client=StationClient(SERVER, key, http=api.client)) as st:
        st.add(a, [(k, frame(k)) for k in range(3)])
        st.add(b, [(k, frame(k)) for k in range(3, 5)])
        st.add(a, [(k, frame(k)) for k in range(5, 6)])
        res = st.flush(batch=100)
        assert (res.sent, res.requests) == (6, 3)  # a, then b, then a again: never reordered
    with api.database.session() as s:
        order = list(s.scalars(select(m.Sighting.session_id)
                               .where(m.Sighting.session_id.in_([a, b])).order_by(m.Sighting.id)))
        assert order == [a, a, a, b, b, a]
        assert s.scalar(select(func.count()).select_from(m.Sighting)
                        .where(m.Sighting.session_id.in_([a, b]))) == 6


def test_a_foreign_sqlite_file_is_not_a_spool(tmp_path):
    other = tmp_path / "other.sqlite3"
    with sqlite3.connect(other) as db:
        db.execute("CREATE TABLE things (x)")
    with pytest.raises(ValueError, match="not a StarCal spool"):
        Spool(other)
    text = tmp_path / "notes.txt"
    text.write_text("hello")
    with pytest.raises(ValueError, match="not an SQLite file"):
        Spool(text)
