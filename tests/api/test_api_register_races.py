"""Concurrent writes to the registers on a real server (uvicorn, threads), both engines: many
"make default" switches at once leave exactly one default catalog; a site deleted while
sessions are being created on it is either deleted with none of them, or kept with all the
sessions that got it."""

from __future__ import annotations

import threading
from concurrent.futures import ThreadPoolExecutor

import httpx
import pytest
from live_server import serving

CSV = "hip,name,ra_deg,dec_deg,mag\n11767,Polaris,37.95456067,89.26410897,1.97\n"
CLIENTS = 6


@pytest.fixture(scope="module")
def server(api):
    with serving(api.app, limit_concurrency=200) as url:
        yield url


def test_concurrent_default_switches_leave_one_default(api, server):
    sup = api.h("supervisor")
    ids = []
    for k in range(CLIENTS):
        r = api.client.post("/api/v1/catalogs", json={"name": f"race_{k}", "format": "csv", "content": CSV},
                            headers=sup)
        assert r.status_code == 201, r.text
        ids.append(r.json()["id"])
    start = threading.Barrier(CLIENTS)

    def switch(k: int) -> list[int]:
        codes = []
        with httpx.Client(headers=sup, timeout=60) as http:
            start.wait()
            for i in range(4):
                target = ids[(k + i) % CLIENTS]
                r = http.patch(f"{server}/api/v1/catalogs/{target}", json={"is_default": True})
                codes.append(r.status_code)
        return codes

    with ThreadPoolExecutor(CLIENTS) as pool:
        codes = [c for got in pool.map(switch, range(CLIENTS)) for c in got]
    assert codes == [200] * len(codes)
    listed = api.client.get("/api/v1/catalogs", headers=sup).json()
    defaults = [c["id"] for c in listed if c["is_default"]]
    assert len(defaults) == 1 and defaults[0] in ids
    builtin = next(c["id"] for c in listed if c["source_format"] == "hipparcos2")
    r = api.client.patch(f"/api/v1/catalogs/{builtin}", json={"is_default": True}, headers=sup)
    assert r.status_code == 200, r.text


def test_a_delete_racing_new_references_is_all_or_nothing(api, server):
    sup, obs = api.h("supervisor"), api.h("observer")
    for attempt in range(3):
        site = api.client.post("/api/v1/sites", json={"name": f"Race {attempt}", "latitude_deg": 40.0,
                                                      "longitude_deg": 116.0}, headers=sup).json()
        start = threading.Barrier(CLIENTS + 1)

        def observe(_k: int, start=start, site_id=site["id"]) -> int:
            with httpx.Client(headers=obs, timeout=60) as http:
                start.wait()
                return http.post(f"{server}/api/v1/sessions",
                                 json={"method": "arc_length", "site_id": site_id}).status_code

        def delete(start=start, site_id=site["id"]) -> int:
            with httpx.Client(headers=sup, timeout=60) as http:
                start.wait()
                return http.delete(f"{server}/api/v1/sites/{site_id}").status_code

        with ThreadPoolExecutor(CLIENTS + 1) as pool:
            made = [pool.submit(observe, k) for k in range(CLIENTS)]
            deleted = pool.submit(delete)
            made_codes = [f.result() for f in made]
            deleted_code = deleted.result()
        sessions = [s for s in api.client.get("/api/v1/sessions", params={"site_id": site["id"]},
                                              headers=sup).json() if s["site_id"] == site["id"]]
        if deleted_code == 204:  # deleted first: no session points at it, the others were refused
            assert api.client.get(f"/api/v1/sites/{site['id']}", headers=sup).status_code == 404
            assert sessions == [] and set(made_codes) <= {201, 409, 422}
        else:  # kept: every session that was created refers to it, and the refusal counts them
            assert deleted_code == 409, deleted_code
            assert api.client.get(f"/api/v1/sites/{site['id']}", headers=sup).status_code == 200
            assert len(sessions) == made_codes.count(201) and made_codes.count(201) >= 1
