"""20 station clients post sightings at once to a real server (uvicorn, threads): nothing is
lost, and batches retried — even by another client at the same moment — are stored once."""

from __future__ import annotations

import threading
from concurrent.futures import ThreadPoolExecutor

import httpx
import pytest
from live_server import serving
from sqlalchemy import select
from starcal.db import models as m

CLIENTS = 20
BATCHES = 4
PER_BATCH = 10


@pytest.fixture(scope="module")
def server(api):
    with serving(api.app, limit_concurrency=200) as url:
        yield url


def batch(client: int, b: int) -> list[dict]:
    return [{"target": "Vega" if i % 2 else "Polaris", "azimuth_deg": 10.0 + client + i / 100,
             "elevation_deg": 40.0 + b, "utc": f"2024-05-01T20:{client:02d}:{b * 10 + i:02d}.123456Z",
             "client_id": f"c{client}-b{b}-s{i}"} for i in range(PER_BATCH)]


def test_twenty_clients_at_once_nothing_lost_retries_once(api, server):
    sess = api.client.post("/api/v1/sessions", json={"method": "arc_length", "title": "busy night"},
                           headers=api.h("observer")).json()
    url = f"{server}/api/v1/sessions/{sess['id']}/sightings"
    start = threading.Barrier(CLIENTS)

    def station(k: int) -> dict[str, list[int]]:
        seen: dict[str, list[int]] = {}
        with httpx.Client(headers=api.h("observer"), timeout=60) as http:
            start.wait()
            for b in range(BATCHES):
                # own batch b, then (as a retry from another station) the neighbour's batch b
                for owner in (k, (k + 1) % CLIENTS):
                    r = http.post(url, json=batch(owner, b))
                    assert r.status_code in (200, 201), r.text
                    for row in r.json():
                        seen.setdefault(row["client_id"], []).append(row["id"])
        return seen

    with ThreadPoolExecutor(CLIENTS) as pool:
        results = list(pool.map(station, range(CLIENTS)))

    ids_by_client_id: dict[str, set[int]] = {}
    for seen in results:
        for cid, ids in seen.items():
            ids_by_client_id.setdefault(cid, set()).update(ids)
    expected = CLIENTS * BATCHES * PER_BATCH
    assert len(ids_by_client_id) == expected
    assert all(len(ids) == 1 for ids in ids_by_client_id.values())  # every answer: the one row
    with api.database.session() as s:
        rows = s.execute(select(m.Sighting.client_id, m.Sighting.id, m.Sighting.azimuth_deg)
                         .where(m.Sighting.session_id == sess["id"])).all()
        entries = s.scalars(select(m.AuditEntry).where(
            m.AuditEntry.entity == "sightings",
            m.AuditEntry.entity_id.in_([r.id for r in rows]))).all()
    assert len(rows) == expected
    assert {r.client_id: {r.id} for r in rows} == ids_by_client_id
    # one audit entry per batch that stored something, naming its ids: every stored
    # sighting in exactly one entry, none for the retries
    audited = [i for e in entries for i in e.after["ids"]]
    assert sorted(audited) == sorted(r.id for r in rows)
    assert all(e.after["count"] == len(e.after["ids"]) and e.entity_id == e.after["ids"][0]
               for e in entries)
    want = {s["client_id"]: s["azimuth_deg"] for k in range(CLIENTS) for b in range(BATCHES)
            for s in batch(k, b)}
    assert {r.client_id: r.azimuth_deg for r in rows} == want
