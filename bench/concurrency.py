"""Concurrent reductions against their serial answers: how many come back different.

Mixed documents from the independent generators (tests/generators/mixed_documents.py):
equal-altitude groups with very different ``eop`` overrides on different dates and one from
the bundled table, arc-length nights (compensated, classic, without a site) and a time-angle
night. Each is reduced once, alone (the serial answer), then many times from several threads
started together by a barrier; an answer is *wrong* when its JSON differs from the serial one
in any byte. Printed: wrong/total, the worst equal-altitude longitude error [″], and the time
per reduction in threads against one at a time (the naive way: a lock around every reduction).

    .venv/bin/python bench/concurrency.py            # in process, reduce_document in threads
    .venv/bin/python bench/concurrency.py --server   # also POST /api/v1/reductions to `starcal serve`
"""

from __future__ import annotations

import argparse
import json
import os
import socket
import subprocess
import sys
import tempfile
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from generators.mixed_documents import mixed_documents  # noqa: E402
from serving import wait_until_up
from starcal.reductions import reduce_document  # noqa: E402

ADMIN_PASSWORD = "bench-admin-password-1"


def documents() -> list[dict]:
    """tests/generators/mixed_documents.py, equal-altitude groups of 14 stars × 12 sightings."""
    return mixed_documents(n_stars=14, per_star=12, n_pairs=10)


def canonical(report: dict) -> str:
    return json.dumps(report, sort_keys=True)


def longitude_error_arcsec(report: dict, serial: dict) -> float:
    if report.get("method") != "equal_altitude":
        return 0.0
    return abs(report["longitude_deg"] - serial["longitude_deg"]) * 3600.0


def run_threads(reduce_one, docs: list[dict], serial: list[str], threads: int, rounds: int):
    """Every thread reduces every document ``rounds`` times, all started by one barrier."""
    barrier = threading.Barrier(threads)
    parsed = [json.loads(s) for s in serial]

    def worker(w: int) -> tuple[int, int, float]:
        barrier.wait()
        wrong = total = 0
        worst = 0.0
        for r in range(rounds):
            for j in range(len(docs)):
                i = (j + w + r) % len(docs)  # threads hold different documents at the same moment
                got = reduce_one(docs[i])
                total += 1
                if canonical(got) != serial[i]:
                    wrong += 1
                    worst = max(worst, longitude_error_arcsec(got, parsed[i]))
        return wrong, total, worst

    with ThreadPoolExecutor(threads) as pool:
        out = list(pool.map(worker, range(threads)))
    return sum(o[0] for o in out), sum(o[1] for o in out), max(o[2] for o in out)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def through_server(docs: list[dict], serial: list[str], threads: int, rounds: int) -> None:
    import httpx

    with tempfile.TemporaryDirectory() as data_dir:
        port = _free_port()
        env = {**os.environ, "STARCAL_DATA_DIR": data_dir, "STARCAL_ADMIN_PASSWORD": ADMIN_PASSWORD,
               "STARCAL_SECRET_KEY": "bench-secret-key-0123456789abcdef0123", "STARCAL_PORT": str(port),
               "STARCAL_HOST": "127.0.0.1"}
        env.pop("STARCAL_DATABASE_URL", None)
        log = open(Path(data_dir) / "server.log", "wb")  # noqa: SIM115 (closed below)
        proc = subprocess.Popen([sys.executable, "-m", "starcal.cli", "serve", "--port", str(port)],
                                env=env, stdout=log, stderr=subprocess.STDOUT)
        url = f"http://127.0.0.1:{port}"
        try:
            wait_until_up(proc, url, lambda: (Path(data_dir) / "server.log").read_text()[-3000:])
            token = httpx.post(f"{url}/api/v1/auth/token",
                               data={"username": "admin", "password": ADMIN_PASSWORD}).json()["access_token"]
            local = threading.local()

            def post(doc: dict) -> dict:
                if not hasattr(local, "client"):
                    local.client = httpx.Client(base_url=url, timeout=300,
                                                headers={"Authorization": f"Bearer {token}"})
                r = local.client.post("/api/v1/reductions", json=doc)
                r.raise_for_status()
                return r.json()

            # the server's serial answers (its catalog depth may differ from in-process defaults)
            served = [canonical(post(d)) for d in docs]
            same = sum(a == b for a, b in zip(served, serial, strict=True))
            wrong, total, worst = run_threads(post, docs, served, threads, rounds)
            print(f"  through starcal serve, {threads} client threads: {wrong}/{total} wrong "
                  f"(worst equal-altitude longitude error {worst:.3f}\"); serial server answers equal "
                  f"to in-process ones: {same}/{len(docs)}")
        finally:
            proc.terminate()
            proc.wait(timeout=30)
            log.close()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", type=int, default=4)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--server", action="store_true", help="also through a starcal serve subprocess")
    args = ap.parse_args()
    docs = documents()
    reduce_document(docs[0])  # warm: catalog, EOP tables
    t0 = time.perf_counter()
    serial = [canonical(reduce_document(d)) for d in docs]
    serial_s = time.perf_counter() - t0
    again = [canonical(reduce_document(d)) for d in docs]
    assert again == serial, "serial reductions are not reproducible"
    t0 = time.perf_counter()
    wrong, total, worst = run_threads(reduce_document, docs, serial, args.threads, args.rounds)
    threaded_s = time.perf_counter() - t0
    print(f"concurrent reductions, {len(docs)} mixed documents (equal altitude × 5 EOP/date, arc × 3, "
          "time angle)")
    print(f"  in process, {args.threads} threads × {args.rounds} rounds: {wrong}/{total} wrong "
          f"(worst equal-altitude longitude error {worst:.3f}\")")
    per_serial_s, per_threaded_s = serial_s / len(docs), threaded_s / total
    print(f"  wall time per reduction: one at a time (the naive fix, a lock around every reduction) "
          f"{per_serial_s * 1000:.0f} ms, in threads {per_threaded_s * 1000:.0f} ms "
          f"(ratio {per_serial_s / per_threaded_s:.2f}x)")
    if args.server:
        through_server(docs, serial, args.threads * 2, args.rounds)


if __name__ == "__main__":
    main()
