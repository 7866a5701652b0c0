"""Two `starcal serve` processes on one PostgreSQL database behave as one service: migrated
once (`--migrate-only`, then both with `--no-migrate`), a token signed by one is accepted by
the other because both read STARCAL_SECRET_KEY (each has its own, empty data directory), and
what one stores the other serves. A third process with another key refuses the token, so the
agreement is the shared key's doing. Their JSON access logs carry the request id."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import httpx
import pytest
from ops_support import free_port, stop, wait_until_up
from starcal.db.scratch import postgres_problem, scratch_database

PASSWORD = "replica-admin-password"


def env_for(url: str, data_dir, key: str) -> dict:
    env = {k: v for k, v in os.environ.items() if not k.startswith("STARCAL_")}
    env.update(STARCAL_DATABASE_URL=url, STARCAL_DATA_DIR=str(data_dir), STARCAL_SECRET_KEY=key,
               STARCAL_ADMIN_PASSWORD=PASSWORD, STARCAL_CATALOG_MAX_MAG="2.0", STARCAL_LOG_FORMAT="json",
               STARCAL_WARM_HISTORY_ON_START="false")
    return env


def start(env: dict) -> tuple[subprocess.Popen, str]:
    port = free_port()
    argv = [sys.executable, "-m", "starcal.cli", "serve", "--no-migrate", "--port", str(port)]
    proc = subprocess.Popen(argv, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    return proc, f"http://127.0.0.1:{port}"


@pytest.fixture(scope="module")
def database_url(tmp_path_factory):
    problem = postgres_problem()
    if problem:
        pytest.fail(f"{problem}; set STARCAL_TEST_DATABASE_URL (required, CI or not)")
    with scratch_database("postgresql", tmp_path_factory.mktemp("pg")) as url:
        yield url


def test_two_replicas_on_one_database_agree(database_url, tmp_path):
    migrate = subprocess.run([sys.executable, "-m", "starcal.cli", "serve", "--migrate-only"],
                             env=env_for(database_url, tmp_path / "m", "shared-key-for-replicas"),
                             capture_output=True, text=True, timeout=300)
    assert migrate.returncode == 0, migrate.stderr
    procs = {}
    try:
        for name, key in (("a", "shared-key-for-replicas"), ("b", "shared-key-for-replicas"),
                          ("other", "another-key")):
            procs[name] = start(env_for(database_url, tmp_path / name, key))
        for proc, base in procs.values():
            assert wait_until_up(proc, base).json()["database_ok"] is True
        (_, a), (_, b), (_, other) = procs["a"], procs["b"], procs["other"]

        token = httpx.post(f"{a}/api/v1/auth/token", data={"username": "admin", "password": PASSWORD})
        assert token.status_code == 200, token.text
        auth = {"Authorization": f"Bearer {token.json()['access_token']}"}
        me = httpx.get(f"{b}/api/v1/auth/me", headers={**auth, "X-Request-ID": "replica-b-me"})
        assert me.status_code == 200 and me.json()["username"] == "admin", me.text
        assert me.headers["x-request-id"] == "replica-b-me"
        assert httpx.get(f"{other}/api/v1/auth/me", headers=auth).status_code == 401

        site = httpx.post(f"{a}/api/v1/sites", headers=auth,
                          json={"name": "replica test site", "latitude_deg": 40.1, "longitude_deg": 116.2,
                                "height_m": 50.0})
        assert site.status_code == 201, site.text
        listed = httpx.get(f"{b}/api/v1/sites", headers=auth)
        assert site.json()["id"] in [s["id"] for s in listed.json()]
    finally:
        outputs = {name: stop(proc) for name, (proc, _) in procs.items()}
    records = [json.loads(line) for line in outputs["b"].splitlines() if line.startswith("{")]
    access = [r for r in records if r["logger"] == "uvicorn.access" and r["request_id"] == "replica-b-me"]
    assert len(access) == 1 and "/api/v1/auth/me" in access[0]["message"], records
    assert not any("Traceback" in out for out in outputs.values())
