"""Ingest benchmark: a real `starcal serve` process on SQLite and on PostgreSQL.

1. 10,000 sightings in batches of 100 over HTTP (goal ≥ 2,000 sightings/s on each engine),
   against the naive way (one sighting per request) as a ratio;
2. single-sighting POST latency with 20 concurrent clients: p50 and p99 (goal p99 < 50 ms).

Frames mode (``--frames``): station frames at station rates, 50,000 frames in batches of
10,000 per request (goal ≥ 20,000 frames/s on PostgreSQL, ≥ 10,000/s on SQLite), against
batches of 100 as a ratio, and the same frames through the station client's spool
(``starcal.client``: spooled locally, then drained), each checked stored exactly once. It
prints the CPU per frame of the server process, of its PostgreSQL backends (found by the
``application_name`` the server's URL is given) and of this client: the load of a shared
machine moves the wall-clock rate far more than these.

Run:  .venv/bin/python bench/ingest.py [--engines sqlite,postgresql] [--n 10000] [--frames]
PostgreSQL comes from STARCAL_TEST_DATABASE_URL (default the local `test` database); each
run uses a scratch schema (or SQLite file) that is dropped afterwards.
"""

from __future__ import annotations

import argparse
import json
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import httpx
from serving import wait_until_up
from starcal.db.scratch import postgres_problem, scratch_database

ADMIN_PASSWORD = "bench-admin-password"


def cpu_s(pid: int) -> float:
    """User + system CPU seconds of a process (Linux /proc), robust to a busy machine."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return float("nan")
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_server(url: str, data_dir: Path, workers: int = 1) -> tuple[subprocess.Popen, str]:
    port = free_port()
    env = {**os.environ, "STARCAL_DATABASE_URL": url, "STARCAL_DATA_DIR": str(data_dir),
           "STARCAL_ADMIN_PASSWORD": ADMIN_PASSWORD}
    code = ("import sys; from starcal.cli import main; "
            f"sys.exit(main(['serve', '--port', '{port}', '--workers', '{workers}']))")
    proc = subprocess.Popen([sys.executable, "-c", code], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)
    base = f"http://127.0.0.1:{port}"
    wait_until_up(proc, base, lambda: proc.stderr.read() if proc.stderr and proc.poll() is not None else "")
    return proc, base


def admin_headers(base: str) -> dict:
    """The bootstrap admin's bearer header for ``base``."""
    token = httpx.post(f"{base}/api/v1/auth/token",
                       data={"username": "admin", "password": ADMIN_PASSWORD}).json()["access_token"]
    return {"Authorization": f"Bearer {token}"}


def sighting(tag: str, i: int) -> dict:
    return {"target": ("Polaris", "Vega", "Arcturus", "Capella")[i % 4],
            "utc": f"2024-05-01T{20 + i // 36000 % 4:02d}:{i // 600 % 60:02d}:{i // 10 % 60:02d}"
                   f".{i % 10}00000Z",
            "azimuth_deg": (i * 7.3) % 360.0, "elevation_deg": 20.0 + (i % 600) / 10.0,
            "temperature_c": 12.5, "pressure_hpa": 1003.2, "client_id": f"{tag}-{i}"}


def new_session(http: httpx.Client, base: str, title: str) -> int:
    r = http.post(f"{base}/api/v1/sessions", json={"method": "arc_length", "title": title})
    r.raise_for_status()
    return r.json()["id"]


def latency(base: str, headers: dict, clients: int, per_client: int,
            rate_hz: float | None) -> tuple[list[float], float]:
    """Per-request latencies (s, sorted) of single-sighting POSTs by concurrent clients."""
    with httpx.Client(headers=headers) as http:
        sid = new_session(http, base, f"latency {rate_hz}")
    barrier = threading.Barrier(clients)

    def station(k: int) -> list[float]:
        out = []
        with httpx.Client(headers=headers, timeout=60) as c:
            c.get(f"{base}/api/v1/health")  # connect before the clock starts
            barrier.wait()
            t_next = time.perf_counter() + (k / clients / rate_hz if rate_hz else 0.0)
            for i in range(per_client):
                if rate_hz:
                    time.sleep(max(0.0, t_next - time.perf_counter()))
                    t_next += 1.0 / rate_hz
                t = time.perf_counter()
                r = c.post(f"{base}/api/v1/sessions/{sid}/sightings", json=sighting(f"c{k}-{rate_hz}", i))
                out.append(time.perf_counter() - t)
                assert r.status_code == 201, r.text
        return out

    t0 = time.perf_counter()
    with ThreadPoolExecutor(clients) as pool:
        lat = sorted(x for xs in pool.map(station, range(clients)) for x in xs)
    return lat, time.perf_counter() - t0


def p99(xs: list[float]) -> float:
    return statistics.quantiles(xs, n=100, method="inclusive")[98]


def run_engine(kind: str, n: int, batch: int, clients: int, per_client: int, rate_hz: float,
               workers: int = 1) -> dict:
    with tempfile.TemporaryDirectory() as tmp, scratch_database(kind, Path(tmp)) as url:
        proc, base = start_server(url, Path(tmp) / "data", workers)
        try:
            headers = admin_headers(base)
            with httpx.Client(headers=headers, timeout=60) as http:
                # warm-up (imports, pools, catalog) outside the timings
                warm = new_session(http, base, "warm-up")
                http.post(f"{base}/api/v1/sessions/{warm}/sightings",
                          json=[sighting("w", i) for i in range(batch)]).raise_for_status()

                sid = new_session(http, base, "batched")
                rows = [sighting("b", i) for i in range(n)]
                cpu0 = cpu_s(proc.pid)
                t0 = time.perf_counter()
                for start in range(0, n, batch):
                    r = http.post(f"{base}/api/v1/sessions/{sid}/sightings", json=rows[start:start + batch])
                    assert r.status_code == 201, r.text
                batched_s = time.perf_counter() - t0
                batched_cpu_s = cpu_s(proc.pid) - cpu0
                stored = http.get(f"{base}/api/v1/sessions/{sid}").json()["n_sightings"]
                assert stored == n, (stored, n)

                # the naive way: one sighting per request, sequential
                n_single = max(n // 20, 100)
                sid1 = new_session(http, base, "one by one")
                t0 = time.perf_counter()
                for i in range(n_single):
                    r = http.post(f"{base}/api/v1/sessions/{sid1}/sightings", json=sighting("s", i))
                    assert r.status_code == 201, r.text
                single_s = time.perf_counter() - t0

            # latency: `clients` concurrent stations posting single sightings, first paced
            # (each station sends one every 1/rate s, as field stations do), then flat out
            lat_paced, _ = latency(base, headers, clients, per_client, rate_hz)
            lat, lat_wall = latency(base, headers, clients, per_client, None)
        finally:
            proc.terminate()
            try:
                proc.wait(15)
            except subprocess.TimeoutExpired:
                proc.kill()
    return {
        "engine": kind,
        "workers": workers,
        "batched_sightings_per_s": n / batched_s,
        "server_cpu_ms_per_batch": 1000 * batched_cpu_s / (n / batch),
        "sightings_per_server_cpu_s": n / batched_cpu_s if batched_cpu_s > 0 else float("nan"),
        "single_sightings_per_s": n_single / single_s,
        "batch_vs_single_ratio": (n / batched_s) / (n_single / single_s),
        "paced_rate_per_client_hz": rate_hz,
        "paced_latency_p50_ms": 1000 * statistics.median(lat_paced),
        "paced_latency_p99_ms": 1000 * p99(lat_paced),
        "saturated_latency_p50_ms": 1000 * statistics.median(lat),
        "saturated_latency_p99_ms": 1000 * p99(lat),
        "saturated_requests_per_s": len(lat) / lat_wall,
        "latency_requests": len(lat),
    }


def frame(tag: str, k: int) -> dict:
    """Frame k of a 50 Hz stream (20 ms apart), as a phototheodolite's tracker sends them."""
    t_ms = k * 20
    return {"target": ("Polaris", "Vega")[k // 1000 % 2],
            "utc": f"2024-05-01T{20 + t_ms // 3_600_000:02d}:{t_ms // 60_000 % 60:02d}:"
                   f"{t_ms // 1000 % 60:02d}.{t_ms % 1000:03d}Z",
            "azimuth_deg": 10.0 + k * 1e-5, "elevation_deg": 40.0 + (k % 50) * 1e-4,
            "temperature_c": 5.0, "pressure_hpa": 990.0, "client_id": f"{tag}-{k}"}


def db_backend_cpu_s(url: str, application_name: str) -> float:
    """CPU seconds of the PostgreSQL backends serving ``application_name`` (this machine's
    /proc: the database runs here), 0 on SQLite (in the server's own process)."""
    if not url.startswith("postgresql"):
        return 0.0
    from sqlalchemy import create_engine, text

    engine = create_engine(url)
    try:
        with engine.connect() as conn:
            pids = conn.execute(text("SELECT pid FROM pg_stat_activity WHERE application_name = :a"),
                                {"a": application_name}).scalars().all()
    finally:
        engine.dispose()
    return sum(cpu_s(pid) for pid in pids)


def with_application_name(url: str, name: str) -> str:
    from sqlalchemy.engine import make_url

    if not url.startswith("postgresql"):
        return url
    return make_url(url).update_query_dict({"application_name": name}).render_as_string(hide_password=False)


def run_frames(kind: str, n: int, batch: int) -> dict:
    """Frames/s in batches of ``batch``, of 100 (the naive rate), and through the spool;
    CPU per frame of the server, of its database backends and of this client."""
    from starcal.client import Station

    app_name = f"starcal-bench-{os.getpid()}"
    with tempfile.TemporaryDirectory() as tmp, scratch_database(kind, Path(tmp)) as scratch_url:
        url = with_application_name(scratch_url, app_name)
        proc, base = start_server(url, Path(tmp) / "data")
        try:
            headers = admin_headers(base)
            with httpx.Client(headers=headers, timeout=300) as http:
                warm = new_session(http, base, "warm-up")
                http.post(f"{base}/api/v1/sessions/{warm}/sightings",
                          json=[frame("w", k) for k in range(batch)]).raise_for_status()
                rates = {}
                for label, size, count in (("big", batch, n), ("naive", 100, max(n // 10, 1000))):
                    sid = new_session(http, base, f"frames {label}")
                    rows = [frame(label, k) for k in range(count)]
                    cpu0, db0 = cpu_s(proc.pid), db_backend_cpu_s(url, app_name)
                    me0, t0 = time.process_time(), time.perf_counter()
                    for start in range(0, count, size):
                        r = http.post(f"{base}/api/v1/sessions/{sid}/sightings",
                                      json=rows[start:start + size])
                        assert r.status_code == 201, r.text
                    wall, cpu = time.perf_counter() - t0, cpu_s(proc.pid) - cpu0
                    me = time.process_time() - me0
                    db_cpu = db_backend_cpu_s(url, app_name) - db0
                    stored = http.get(f"{base}/api/v1/sessions/{sid}").json()["n_sightings"]
                    assert stored == count, (stored, count)
                    rates[label] = (count / wall, count / cpu if cpu > 0 else float("nan"),
                                    1e6 * cpu / count, 1e6 * db_cpu / count, 1e6 * me / count)
                user = http.post(f"{base}/api/v1/users", json={
                    "username": "station", "password": "station-pass-1", "role": "observer"}).json()
                key = http.post(f"{base}/api/v1/api-keys", json={"name": "bench",
                                                                 "user_id": user["id"]}).json()["key"]
                sid = http.post(f"{base}/api/v1/sessions", json={"method": "time_angle"},
                                headers={"X-API-Key": key}).json()["id"]
            t0 = time.perf_counter()
            with Station(base, key, station="bench", spool=Path(tmp) / "bench.spool") as st:
                for start in range(0, n, 500):  # the station spools 500 frames (10 s at 50 Hz) at a time
                    st.add(sid, [(k, {kk: v for kk, v in frame("s", k).items() if kk != "client_id"})
                                 for k in range(start, start + 500)])
                spooled = time.perf_counter() - t0
                res = st.flush(batch=batch)
            spool_wall = time.perf_counter() - t0
            assert res.sent == res.stored_now == n and res.pending == 0, res
        finally:
            proc.terminate()
            try:
                proc.wait(15)
            except subprocess.TimeoutExpired:
                proc.kill()
    return {"engine": kind, "frames": n, "batch": batch,
            "frames_per_s": rates["big"][0], "frames_per_server_cpu_s": rates["big"][1],
            "server_cpu_us_per_frame": rates["big"][2], "db_cpu_us_per_frame": rates["big"][3],
            "client_cpu_us_per_frame": rates["big"][4],
            "naive_batch100_frames_per_s": rates["naive"][0], "ratio": rates["big"][0] / rates["naive"][0],
            "spool_add_frames_per_s": n / spooled, "through_spool_frames_per_s": n / spool_wall}


def main_frames(args) -> int:
    results = []
    for kind in args.engines.split(","):
        if kind == "postgresql" and (problem := postgres_problem()):
            print(f"postgresql: {problem}", file=sys.stderr)
            return 1
        results.append(run_frames(kind, args.n, args.batch))
    print(f"frames in batches of {args.batch} (goals: >= 20000/s PostgreSQL, >= 10000/s SQLite); "
          f"load average {os.getloadavg()[0]:.1f}")
    print("CPU µs per frame: of the server process, of its PostgreSQL backends, of this client")
    print(f"{'engine':<11} {'frames/s':>9} {'/cpu-s':>8} {'µs srv':>7} {'µs db':>6} {'µs cli':>7} "
          f"{'batch100/s':>11} {'ratio':>6} {'spool add/s':>12} {'via spool/s':>12}")
    for r in results:
        print(f"{r['engine']:<11} {r['frames_per_s']:>9.0f} {r['frames_per_server_cpu_s']:>8.0f} "
              f"{r['server_cpu_us_per_frame']:>7.1f} {r['db_cpu_us_per_frame']:>6.1f} "
              f"{r['client_cpu_us_per_frame']:>7.1f} "
              f"{r['naive_batch100_frames_per_s']:>11.0f} {r['ratio']:>6.2f} "
              f"{r['spool_add_frames_per_s']:>12.0f} {r['through_spool_frames_per_s']:>12.0f}")
    print(json.dumps(results))
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--engines", default="sqlite,postgresql")
    ap.add_argument("--n", type=int, default=10_000, help="sightings ingested in batches")
    ap.add_argument("--batch", type=int, default=100)
    ap.add_argument("--clients", type=int, default=20)
    ap.add_argument("--per-client", type=int, default=50, help="single POSTs per concurrent client")
    ap.add_argument("--workers", type=int, default=1, help="server processes (starcal serve --workers)")
    ap.add_argument("--rate", type=float, default=5.0,
                    help="paced phase: sightings per second per client (default 5)")
    ap.add_argument("--frames", action="store_true",
                    help="frames mode: --n frames (default 50000) in batches of --batch (default 10000)")
    args = ap.parse_args()
    if args.frames:
        args.n = 50_000 if args.n == 10_000 else args.n
        args.batch = 10_000 if args.batch == 100 else args.batch
        return main_frames(args)
    results = []
    for kind in args.engines.split(","):
        if kind == "postgresql" and (problem := postgres_problem()):
            print(f"postgresql: {problem}", file=sys.stderr)
            return 1
        results.append(run_engine(kind, args.n, args.batch, args.clients, args.per_client, args.rate,
                                  args.workers))
    print(f"{args.workers} server process(es); {args.clients} clients; "
          f"paced = {args.rate:g} sightings/s each; saturated = back to back. "
          "Goals: >= 2000 sightings/s batched, p99 < 50 ms")
    print(f"{'engine':<11} {'batched/s':>10} {'/cpu-s':>7} {'single/s':>9} {'ratio':>6}"
          f" {'paced p50':>10} {'paced p99':>10}"
          f" {'sat. p50':>9} {'sat. p99':>9} {'sat. req/s':>10}")
    for r in results:
        print(f"{r['engine']:<11} {r['batched_sightings_per_s']:>10.0f}"
              f" {r['sightings_per_server_cpu_s']:>7.0f}"
              f" {r['single_sightings_per_s']:>9.0f}"
              f" {r['batch_vs_single_ratio']:>6.1f} {r['paced_latency_p50_ms']:>8.1f}ms"
              f" {r['paced_latency_p99_ms']:>8.1f}ms {r['saturated_latency_p50_ms']:>7.1f}ms"
              f" {r['saturated_latency_p99_ms']:>7.1f}ms {r['saturated_requests_per_s']:>10.0f}")
    print(json.dumps(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
