"""POST /api/v1/reductions from many clients at once through a running server (uvicorn, its
thread pool): every answer equals the document's serial answer byte for byte (issue 11 §1).

The documents (tests/generators/mixed_documents.py) carry different ``eop`` overrides, dates
and methods; the server thread switches every 10 µs (it runs in this process), so the
reductions interleave inside every ERFA step. The serial answers are the same as
``reduce_document`` in process.
"""

from __future__ import annotations

import json
import sys
import threading
from concurrent.futures import ThreadPoolExecutor

import httpx
import pytest
from generators.mixed_documents import mixed_documents
from live_server import serving
from starcal.reductions import reduce_document
from starcal.services.common import jsonable

CLIENTS = 8
ROUNDS = 3


@pytest.fixture(scope="module")
def server(api):
    with serving(api.app) as url:
        yield url


@pytest.fixture
def fine_thread_switching():
    before = sys.getswitchinterval()
    sys.setswitchinterval(1e-5)
    yield
    sys.setswitchinterval(before)


def _canonical(report: dict) -> str:
    return json.dumps(report, sort_keys=True)


def test_concurrent_posts_equal_their_serial_answers(api, server, fine_thread_switching):
    docs = mixed_documents()
    headers = api.h("observer")
    with httpx.Client(base_url=server, headers=headers, timeout=300) as http:
        serial = [_canonical(http.post("/api/v1/reductions", json=d).raise_for_status().json())
                  for d in docs]
    assert serial == [_canonical(jsonable(reduce_document(d))) for d in docs]
    barrier = threading.Barrier(CLIENTS)

    def client(k: int) -> list[tuple[int, str]]:
        out = []
        with httpx.Client(base_url=server, headers=headers, timeout=300) as http:
            barrier.wait()
            for r in range(ROUNDS):
                for j in range(len(docs)):
                    i = (j + k + r) % len(docs)  # the clients post different documents at once
                    resp = http.post("/api/v1/reductions", json=docs[i])
                    assert resp.status_code == 200, resp.text
                    out.append((i, _canonical(resp.json())))
        return out

    with ThreadPoolExecutor(CLIENTS) as pool:
        results = [row for rows in pool.map(client, range(CLIENTS)) for row in rows]
    assert len(results) == CLIENTS * ROUNDS * len(docs)
    wrong = [i for i, got in results if got != serial[i]]
    assert wrong == [], f"{len(wrong)}/{len(results)} concurrent answers differ ({sorted(set(wrong))})"
