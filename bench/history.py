"""Latency of the history queries on 10 years / 5,000 sessions (goal < 200 ms per query).

The synthetic history (tests/api/synthetic_history.py) has the shapes and sizes of real
reports: arc-length pairs, time-angle sightings, equal-altitude groups with stars and checks.
Each query goes through HTTP routing, auth, SQL, the computations and JSON encoding (FastAPI
TestClient), on SQLite and — when it answers — the local PostgreSQL.

- cold: the first call with an empty cache (the report scalars are read with the engine's
  JSON operators and memoised per immutable reduction row); `starcal serve` fills that
  cache in a background thread at start-up, timed at the end;
- warm: median of repeated calls (no JSON read at all);
- naive: what a plain ORM implementation does — load every matching reduction with its full
  report, parse it in Python, pick the numbers, same computations — and the ratio to warm.

    .venv/bin/python bench/history.py [--sessions 5000] [--no-postgres]
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
import uuid
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "api"))

import synthetic_history as synth  # noqa: E402
from fastapi import FastAPI  # noqa: E402
from fastapi.testclient import TestClient  # noqa: E402
from sqlalchemy import select, text  # noqa: E402
from starcal.api import errors  # noqa: E402
from starcal.api.routes import exports  # noqa: E402
from starcal.api.routes import history as history_routes  # noqa: E402
from starcal.api.security import make_token  # noqa: E402
from starcal.db import models as m  # noqa: E402
from starcal.db.base import Base  # noqa: E402
from starcal.db.session import Database  # noqa: E402
from starcal.services import history  # noqa: E402

PG_URL = "postgresql+psycopg://postgres@127.0.0.1:5432/test"
KEY = "bench-history-secret-key-0123456789abcdef"
QUERIES = [
    ("pointing, one instrument", "/api/v1/history/pointing?instrument_id=3"),
    ("pointing, all 12 instruments", "/api/v1/history/pointing"),
    ("pointing, observer + 2 years", "/api/v1/history/pointing?observer_id=5&from=2019-01-01&to=2020-12-31"),
    ("personal equation, all series", "/api/v1/history/personal-equation"),
    ("personal equation, one observer", "/api/v1/history/personal-equation?observer_id=7"),
    ("campaigns (pre/post), all", "/api/v1/history/campaigns"),
    ("expiry, all", "/api/v1/history/expiry"),
    ("summary (in spec?), one instrument", "/api/v1/history/summary?instrument_id=7"),
    ("summary, everything", "/api/v1/history/summary"),
    ("facets", "/api/v1/history/facets"),
    ("export history.csv, everything", "/api/v1/exports/history.csv"),
]


def naive_pointing_all(db: Database) -> int:
    """Every matching reduction's full report into Python, newest version picked there."""
    with db.sessionmaker() as s:
        rows = s.execute(select(m.ObservationSession, m.Reduction)
                         .join(m.Reduction, m.Reduction.session_id == m.ObservationSession.id)
                         .where(m.ObservationSession.status.in_(history.DEFAULT_STATUSES),
                                m.ObservationSession.method.in_(history.POINTING_METHODS))).all()
        newest: dict[int, tuple] = {}
        for sess, red in rows:
            if sess.id not in newest or red.version > newest[sess.id][1].version:
                newest[sess.id] = (sess, red)
        values = [(sess.started_at, red.report.get("pointing_error_arcsec")) for sess, red in newest.values()]
        history.reporting.control_limits(v for _, v in values if v is not None)
        return len(values)


def bench_engine(label: str, url: str, n_sessions: int, repeat: int) -> None:
    db = Database(url)
    Base.metadata.create_all(db.engine)
    t0 = time.perf_counter()
    synth.build(db.engine, n_sessions=n_sessions)
    build_s = time.perf_counter() - t0
    app = FastAPI()
    app.state.database = db
    app.state.secret_key = KEY
    errors.install(app)
    app.include_router(history_routes.router)
    app.include_router(exports.router)
    client = TestClient(app)
    client.headers["Authorization"] = "Bearer " + make_token(KEY, 1, "obs1", 3600)
    history.CACHE.clear()
    print(f"\n{label}: {n_sessions} sessions over 10 years (built in {build_s:.1f} s)")
    print(f"{'query':38s} {'cold ms':>8s} {'warm ms':>8s} {'p90 ms':>8s} {'cpu ms':>8s} {'bytes':>9s}"
          "  goal < 200 ms (warm)")
    worst = 0.0
    for name, path in QUERIES:
        t = time.perf_counter()
        r = client.get(path)
        cold = (time.perf_counter() - t) * 1000
        assert r.status_code == 200, r.text
        times, cpu = [], []
        for _ in range(repeat):
            t, c = time.perf_counter(), time.process_time()
            client.get(path)
            times.append((time.perf_counter() - t) * 1000)
            cpu.append((time.process_time() - c) * 1000)
        warm = statistics.median(times)
        p90 = sorted(times)[int(0.9 * (len(times) - 1))]
        worst = max(worst, warm)
        print(f"{name:38s} {cold:8.1f} {warm:8.1f} {p90:8.1f} {statistics.median(cpu):8.1f} "
              f"{len(r.content):9d}  {'ok' if warm < 200 else 'SLOW'}")
    times = []
    for _ in range(max(3, repeat // 3)):
        t = time.perf_counter()
        naive_pointing_all(db)
        times.append((time.perf_counter() - t) * 1000)
    naive = statistics.median(times)
    t = time.perf_counter()
    client.get("/api/v1/history/pointing")
    ours = (time.perf_counter() - t) * 1000
    print(f"naive ORM 'pointing, all' (full reports into Python, no HTTP): {naive:.0f} ms; "
          f"ours with HTTP + JSON: {ours:.0f} ms; ratio {naive / ours:.1f}x")
    print(f"worst warm query: {worst:.0f} ms")
    history.CACHE.clear()
    t = time.perf_counter()
    n = history.warm_cache(db)
    warm_s = time.perf_counter() - t
    t = time.perf_counter()
    client.get("/api/v1/history/pointing")
    first = (time.perf_counter() - t) * 1000
    print(f"start-up warm-up (a background thread of starcal serve): {n} sessions in {warm_s:.2f} s; "
          f"then the first 'pointing, all' takes {first:.0f} ms")
    client.close()
    db.dispose()


def main() -> None:
    load = os.getloadavg()[0]
    print(f"load average {load:.1f} on {os.cpu_count()} cores (wall times stretch on a shared machine; "
          "cpu ms is this process's CPU time)")
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sessions", type=int, default=5000)
    ap.add_argument("--repeat", type=int, default=15)
    ap.add_argument("--no-postgres", action="store_true")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        bench_engine("SQLite", f"sqlite:///{Path(tmp) / 'history.sqlite3'}", args.sessions, args.repeat)
    if args.no_postgres:
        return
    schema = f"bench_hist_{uuid.uuid4().hex[:8]}"
    try:
        admin = Database(PG_URL)
        with admin.engine.begin() as c:
            c.execute(text(f'CREATE SCHEMA "{schema}"'))
    except Exception as exc:  # the bench runs without a PostgreSQL server too
        print(f"\nPostgreSQL at {PG_URL} not reachable ({type(exc).__name__}): skipped")
        return
    try:
        bench_engine("PostgreSQL", f"{PG_URL}?options=-csearch_path%3D{schema}", args.sessions, args.repeat)
    finally:
        with admin.engine.begin() as c:
            c.execute(text(f'DROP SCHEMA "{schema}" CASCADE'))
        admin.dispose()


if __name__ == "__main__":
    main()
