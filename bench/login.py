"""Sign-in benchmark: a real `starcal serve` process (SQLite), argon2id at the server's cost.

1. no username enumeration by timing: median sign-in time of a wrong password for a real
   user against that of an unknown user (goal: ratio ≈ 1);
2. a flood of 40 concurrent sign-ins (wrong passwords of 40 real users): /health latency
   sampled every 50 ms while it lasts (goal: p50 and max stay in milliseconds).

Run:  .venv/bin/python bench/login.py
The throttle is opened wide for the run (STARCAL_LOGIN_FREE_FAILURES_PER_*) so that every
attempt reaches the password check.
"""

from __future__ import annotations

import os
import statistics
import tempfile
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import httpx
from ingest import ADMIN_PASSWORD, start_server

N_USERS = 40


def add_users(url: str) -> None:
    from starcal.db import models as m
    from starcal.db.security import hash_password
    from starcal.db.session import Database

    db = Database(url)
    digest = hash_password("the-right-password-1")  # one hash, shared: users differ by name
    with db.session() as s:
        for i in range(N_USERS):
            s.add(m.User(username=f"bench-{i}", role="observer", password_hash=digest))
    db.dispose()


def sign_in(base: str, username: str) -> float:
    t0 = time.perf_counter()
    r = httpx.post(f"{base}/api/v1/auth/token", timeout=300,
                   data={"username": username, "password": "wrong-password-1"})
    assert r.status_code == 401, r.text
    return time.perf_counter() - t0


def timing(base: str, rounds: int = 15) -> tuple[float, float]:
    known, unknown = [], []
    for i in range(rounds):
        known.append(sign_in(base, f"bench-{i % N_USERS}"))
        unknown.append(sign_in(base, f"nobody-{i}"))
    return statistics.median(known), statistics.median(unknown)


def flood(base: str) -> tuple[float, float, float]:
    """(/health p50, max, the flood's duration), seconds."""
    done = threading.Event()
    samples: list[float] = []

    def probe() -> None:
        with httpx.Client(timeout=120) as c:
            while not done.is_set():
                t0 = time.perf_counter()
                c.get(f"{base}/api/v1/health")
                samples.append(time.perf_counter() - t0)
                time.sleep(0.05)

    prober = threading.Thread(target=probe)
    t0 = time.perf_counter()
    prober.start()
    with ThreadPoolExecutor(N_USERS) as pool:
        list(pool.map(lambda i: sign_in(base, f"bench-{i}"), range(N_USERS)))
    took = time.perf_counter() - t0
    done.set()
    prober.join()
    return statistics.median(samples), max(samples), took


def main() -> None:
    os.environ.update({"STARCAL_LOGIN_FREE_FAILURES_PER_USER": "1000000",
                       "STARCAL_LOGIN_FREE_FAILURES_PER_CLIENT": "1000000",
                       "STARCAL_LOGIN_QUEUE_MAX": "1000", "STARCAL_CATALOG_MAX_MAG": "3.0"})
    with tempfile.TemporaryDirectory() as tmp:
        url = f"sqlite:///{Path(tmp) / 'bench.sqlite3'}"
        proc, base = start_server(url, Path(tmp) / "data")
        try:
            add_users(url)
            httpx.post(f"{base}/api/v1/auth/token", data={"username": "admin",
                                                          "password": ADMIN_PASSWORD})  # warm
            k, u = timing(base)
            print(f"sign-in, wrong password: real user {k * 1e3:.1f} ms, unknown user "
                  f"{u * 1e3:.1f} ms (ratio {u / k:.2f})")
            p50, worst, took = flood(base)
            print(f"/health during {N_USERS} concurrent sign-ins ({took:.1f} s): "
                  f"p50 {p50 * 1e3:.1f} ms, max {worst * 1e3:.1f} ms")
        finally:
            proc.terminate()
            proc.wait(30)


if __name__ == "__main__":
    main()
