"""A flood of sign-ins does not stall the server: password checks run on their own bounded
threads, off the event loop and the shared thread pool (a real uvicorn server, one event
loop, SQLite and PostgreSQL)."""

from __future__ import annotations

import threading
from concurrent.futures import ThreadPoolExecutor

import httpx
from live_server import serving, wait_for
from starcal.api import login

FLOOD = 48  # more than the shared thread pool's 40 threads


def test_health_answers_while_sign_ins_are_stuck(api, monkeypatch):
    release = threading.Event()
    lock = threading.Lock()
    running = {"now": 0, "max": 0}

    def stuck_check(user, password):  # stands in for an argon2 check that takes forever
        with lock:
            running["now"] += 1
            running["max"] = max(running["max"], running["now"])
        release.wait(120)
        with lock:
            running["now"] -= 1
        return False

    monkeypatch.setattr(login, "check_password", stuck_check)
    kept = api.app.state.sign_in
    api.app.state.sign_in = login.SignIn(api.settings)
    try:
        with serving(api.app, lifespan="off") as base:
            try:
                with ThreadPoolExecutor(FLOOD) as pool:
                    logins = [pool.submit(httpx.post, f"{base}/api/v1/auth/token", timeout=180,
                                          data={"username": f"flood-{i}", "password": "wrong-password"})
                              for i in range(FLOOD)]
                    wait_for(lambda: api.app.state.sign_in._pending == FLOOD, "every sign-in to be waiting")
                    health = httpx.get(f"{base}/api/v1/health", timeout=60)
                    me = httpx.get(f"{base}/api/v1/auth/me", headers=api.h("observer"), timeout=60)
                    assert health.status_code == 200 and me.status_code == 200
                    # the rest wait, holding no thread
                    assert running["max"] == api.settings.login_concurrency
                    release.set()
                    assert [f.result().status_code for f in logins] == [401] * FLOOD
            finally:
                release.set()  # before the server stops: no sign-in stays stuck
    finally:
        api.app.state.sign_in = kept


def test_too_many_waiting_sign_ins_are_refused(api, monkeypatch):
    """Past ``login_queue_max`` waiting sign-ins the answer is 429 at once (no queue growth)."""
    import asyncio

    from starcal.config import Settings

    release = threading.Event()
    monkeypatch.setattr(login, "check_password", lambda user, password: release.wait(120) and False)
    sign_in = login.SignIn(Settings(login_queue_max=2, login_concurrency=1))

    async def attempt(i: int):
        try:
            await sign_in.attempt(None, login.Attempt(f"q-{i}", "pw", "10.0.0.1"))
        except login.ApiError as exc:
            return exc.status
        return 200

    async def main():
        monkeypatch.setattr(login, "lookup", lambda db, name: None)
        monkeypatch.setattr(login, "_audit", lambda *args: None)
        tasks = [asyncio.create_task(attempt(i)) for i in range(2)]
        while sign_in._pending < 2:
            await asyncio.sleep(0.01)
        third = await attempt(3)
        release.set()
        return third, await asyncio.gather(*tasks)

    # on a thread of its own, as the server's loop would be: a loop another test of this worker
    # left running on the main thread (seen once in CI, source not found) cannot interfere
    with ThreadPoolExecutor(1) as own_loop:
        third, first_two = own_loop.submit(asyncio.run, main()).result(timeout=120)
    assert third == 429 and first_two == [401, 401]
