"""A live ``starcal serve`` killed (SIGKILL) and restarted while a station pushes 50,000
frames through its spool: 0 lost, 0 duplicated, in order, read from the server's database.

The station keeps producing while the server is dead (those frames wait in the spool), on
SQLite and on PostgreSQL. Every wait is for a state, never for a time.
"""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import threading
import time

import httpx
import pytest
from sqlalchemy import create_engine, func, select
from starcal.client import Backoff, Station, StationClient, client_id
from starcal.db import models as m

N_FRAMES = 50_000
CHUNK = 500            # frames the station spools at a time
BATCH = 2_500          # frames per request when draining
ADMIN_PASSWORD = "kill-test-admin-1"
GUARD_S = 600          # a hung test fails after this; no assertion is about time


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Serve:
    def __init__(self, url: str, data_dir, port: int):
        self.env = {**os.environ, "STARCAL_DATABASE_URL": url, "STARCAL_DATA_DIR": str(data_dir),
                    "STARCAL_ADMIN_PASSWORD": ADMIN_PASSWORD, "STARCAL_CATALOG_MAX_MAG": "3.0"}
        self.base = f"http://127.0.0.1:{port}"
        self.port = port
        self.log = data_dir / "serve.log"
        self.proc: subprocess.Popen | None = None

    def start(self) -> None:
        self.log.parent.mkdir(parents=True, exist_ok=True)
        with open(self.log, "ab") as log:
            self.proc = subprocess.Popen([sys.executable, "-m", "starcal.cli", "serve", "--port",
                                          str(self.port)], env=self.env, stdout=log, stderr=log)
        wait_for(self._up, "starcal serve to answer")

    def _up(self) -> bool:
        assert self.proc.poll() is None, self.log.read_text(errors="replace")[-3000:]
        try:
            return httpx.get(f"{self.base}/api/v1/health", timeout=2).status_code == 200
        except httpx.HTTPError:
            return False

    def kill(self) -> None:
        self.proc.kill()  # SIGKILL: no shutdown, an open transaction is lost
        self.proc.wait()

    def stop(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(20)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()


def wait_for(cond, what: str) -> None:
    deadline = time.monotonic() + GUARD_S
    while not cond():
        if time.monotonic() > deadline:
            pytest.fail(f"gave up waiting for {what}")
        time.sleep(0.05)


def frame(k: int) -> dict:
    """Frame k of a 50 Hz stream (20 ms apart)."""
    t_ms = k * 20
    return {"target": ("Polaris", "Vega")[k // 1000 % 2],
            "utc": f"2024-05-01T{20 + t_ms // 3_600_000:02d}:{t_ms // 60_000 % 60:02d}:"
                   f"{t_ms // 1000 % 60:02d}.{t_ms % 1000:03d}Z",
            "azimuth_deg": 10.0 + k * 1e-5, "elevation_deg": 40.0 + (k % 50) * 1e-4,
            "temperature_c": 5.0, "pressure_hpa": 990.0}


def test_kill_and_restart_while_pushing(scratch_db, tmp_path):
    engine_kind, url = scratch_db
    server = Serve(url, tmp_path / "data", free_port())
    server.start()
    try:
        token = httpx.post(f"{server.base}/api/v1/auth/token",
                           data={"username": "admin", "password": ADMIN_PASSWORD}).json()["access_token"]
        admin = {"Authorization": f"Bearer {token}"}
        user = httpx.post(f"{server.base}/api/v1/users", headers=admin, json={
            "username": "station-pt3", "password": "station-pass-1", "role": "observer"}).json()
        key = httpx.post(f"{server.base}/api/v1/api-keys", headers=admin,
                         json={"name": "PT-3", "user_id": user["id"]}).json()["key"]
        client = StationClient(server.base, key, backoff=Backoff(attempts=4, first_s=0.05, max_s=0.5))
        session_id = client.create_session({"method": "time_angle", "title": "PT-3 frames"})["id"]
        station = Station(server.base, key, station="PT-3", spool=tmp_path / "pt3.spool", client=client)

        killed, restarted, produced = threading.Event(), threading.Event(), threading.Event()
        totals = {"sent": 0, "stored_now": 0, "already_stored": 0, "unreachable": 0}
        errors: list[BaseException] = []

        def produce() -> None:  # 40 % before the kill, 40 % while dead, 20 % after the restart
            try:
                for start in range(0, N_FRAMES, CHUNK):
                    if start == int(0.4 * N_FRAMES):
                        killed.wait()
                    if start == int(0.8 * N_FRAMES):
                        restarted.wait()
                    station.add(session_id, [(k, frame(k)) for k in range(start, start + CHUNK)])
            except BaseException as exc:  # reported by the main thread
                errors.append(exc)
            finally:
                produced.set()

        def drain() -> None:
            try:
                while not errors:
                    res = station.flush(batch=BATCH)
                    for k in ("sent", "stored_now", "already_stored"):
                        totals[k] += getattr(res, k)
                    totals["unreachable"] += res.unreachable is not None
                    if produced.is_set() and station.spool.pending() == 0:
                        return
                    if res.sent == 0:
                        time.sleep(0.02)
            except BaseException as exc:
                errors.append(exc)

        threads = [threading.Thread(target=produce), threading.Thread(target=drain)]
        for t in threads:
            t.start()
        sent = lambda: station.spool.count() - station.spool.pending()  # noqa: E731
        wait_for(lambda: errors or sent() >= int(0.2 * N_FRAMES), "a fifth of the frames to be stored")
        server.kill()
        killed.set()
        at_kill = sent()
        wait_for(lambda: errors or totals["unreachable"] > 0, "the station to find the server dead")
        wait_for(lambda: errors or station.spool.count() >= int(0.8 * N_FRAMES),
                 "the station to spool frames while the server is dead")
        spooled_while_dead = station.spool.pending()
        server.start()
        restarted.set()
        for t in threads:
            t.join(GUARD_S)
        assert not errors, errors
        assert not any(t.is_alive() for t in threads)
        station.close()
    finally:
        server.stop()

    assert at_kill < N_FRAMES and spooled_while_dead >= int(0.4 * N_FRAMES) and client.failures > 0
    assert totals["sent"] == totals["stored_now"] + totals["already_stored"] >= N_FRAMES
    db = create_engine(url)
    with db.connect() as conn:
        rows = conn.execute(select(m.Sighting.client_id).where(m.Sighting.session_id == session_id)
                            .order_by(m.Sighting.id)).scalars().all()
        n_distinct = conn.scalar(select(func.count(func.distinct(m.Sighting.client_id)))
                                 .where(m.Sighting.session_id == session_id))
    db.dispose()
    expected = [client_id("PT-3", k) for k in range(N_FRAMES)]
    assert len(rows) == n_distinct == N_FRAMES  # 0 duplicated
    assert rows == expected  # 0 lost, in the station's order
    print(f"{engine_kind}: {N_FRAMES} frames, killed after {at_kill} stored, {spooled_while_dead} "
          f"spooled while dead, {totals['already_stored']} resent and recognised, "
          f"{client.failures} failed attempts")
