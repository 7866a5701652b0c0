"""Browser end-to-end fixtures: a real ``starcal serve`` and Debian's Chromium via Playwright.

- ``server_url``: one ``starcal serve`` subprocess per test session on a free port, with a
  temporary SQLite data directory and STARCAL_ADMIN_PASSWORD (:data:`ADMIN_PASSWORD`).
- ``server``: the same as a :class:`Server` (``.url``, ``.data_dir``, ``.restart()``).
- ``@pytest.mark.both_engines``: the test runs twice, ``[sqlite]`` and ``[postgresql]``; in the
  latter ``server`` (and every fixture on it) is ``pg_server``: ``starcal serve`` on a fresh
  PostgreSQL schema (STARCAL_TEST_DATABASE_URL), migrated at start, started only when a test
  needs it, dropped at the end; one per xdist worker. Unreachable PostgreSQL fails, never skips.
  STARCAL_E2E_ENGINE=postgresql runs every other test on it as well (by hand).
- ``api_token(username, password)`` / ``admin_token``: bearer tokens; ``api_client``: an httpx
  client on the server signed in as admin; ``make_user(role)``: a fresh account and password.
- ``browser``: Chromium (/usr/bin/chromium, headless) for the whole session; ``new_context``
  makes contexts (viewport, locale, ...) that are closed after the test; ``page``: a page in a
  768×1024 (tablet portrait) context.

Chromium is required: a missing browser fails the tests (in CI and locally), never skips.
"""

from __future__ import annotations

import os
import shutil
import uuid
from contextlib import ExitStack
from pathlib import Path

import httpx
import pytest
from e2e_support import ADMIN_PASSWORD, CHROMIUM, CHROMIUM_ARGS, ENGINES, PORTRAIT, Server, running_server


@pytest.fixture(scope="session")
def servers(tmp_path_factory):
    """``servers(engine)``: this session's server on ``engine``, started at its first use (the
    PostgreSQL one only when a test asks for it), all stopped at the end of the session."""
    started: dict[str, Server] = {}
    with ExitStack() as stack:
        def get(engine: str) -> Server:
            if engine not in started:
                data = tmp_path_factory.mktemp(f"starcal-e2e-{engine}")
                started[engine] = stack.enter_context(running_server(engine, data))
            return started[engine]

        yield get


@pytest.fixture(scope="session")
def server(request, servers) -> Server:
    """The SQLite server (STARCAL_E2E_ENGINE=postgresql: the PostgreSQL one); in the
    ``[postgresql]`` run of a ``both_engines`` test, the PostgreSQL one (and so are
    ``server_url``, ``api_client``, ``make_user``, ... built on it)."""
    return servers(getattr(request, "param", os.environ.get("STARCAL_E2E_ENGINE") or "sqlite"))


@pytest.fixture(scope="session")
def pg_server(servers) -> Server:
    """The server on a fresh PostgreSQL schema of STARCAL_TEST_DATABASE_URL (started lazily)."""
    return servers("postgresql")


def pytest_generate_tests(metafunc):
    """``@pytest.mark.both_engines``: the test runs on SQLite and on PostgreSQL (``server``
    parametrised indirectly, ids ``[sqlite]`` / ``[postgresql]``)."""
    if metafunc.definition.get_closest_marker("both_engines"):
        pg = pytest.mark.postgres
        engines = [pytest.param(e, marks=pg if e == "postgresql" else ()) for e in ENGINES]
        metafunc.parametrize("server", engines, indirect=True)


@pytest.fixture(scope="session")
def server_url(server: Server) -> str:
    return server.url


@pytest.fixture(scope="session")
def api_token(server_url):
    def token(username: str = "admin", password: str = ADMIN_PASSWORD) -> str:
        r = httpx.post(f"{server_url}/api/v1/auth/token",
                       data={"username": username, "password": password}, timeout=30)
        assert r.status_code == 200, r.text
        return r.json()["access_token"]

    return token


@pytest.fixture(scope="session")
def admin_token(api_token) -> str:
    return api_token()


@pytest.fixture(scope="session")
def api_client(server_url, admin_token):
    with httpx.Client(base_url=server_url, headers={"Authorization": f"Bearer {admin_token}"},
                      timeout=60) as client:
        yield client


@pytest.fixture(scope="session")
def make_user(api_client):
    """Create an account with ``role``; returns (username, password)."""

    def make(role: str = "observer") -> tuple[str, str]:
        name = f"{role}-{uuid.uuid4().hex[:8]}"
        password = f"pw-{uuid.uuid4().hex}"
        r = api_client.post("/api/v1/users", json={"username": name, "password": password, "role": role})
        assert r.status_code == 201, r.text
        return name, password

    return make


@pytest.fixture(scope="session")
def browser():
    if not (Path(CHROMIUM).exists() or shutil.which("chromium")):
        pytest.fail(f"Chromium not found at {CHROMIUM}: install Debian's chromium (.ci/run does)")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True)
        yield b
        b.close()


@pytest.fixture
def new_context(browser, server_url):
    """Factory of browser contexts on the server (closed after the test)."""
    made = []
    refused: list[str] = []  # the app's pages run under its Content-Security-Policy

    def make(viewport: dict | None = None, locale: str = "en-US", **kw):
        ctx = browser.new_context(base_url=server_url, viewport=viewport or PORTRAIT, locale=locale,
                                  service_workers="allow", **kw)
        ctx.set_default_timeout(20_000)
        ctx.on("console", lambda msg: refused.append(msg.text)
               if "Content Security Policy" in msg.text else None)
        made.append(ctx)
        return ctx

    yield make
    for ctx in made:
        ctx.close()
    assert refused == [], f"the pages broke their Content-Security-Policy: {refused}"


@pytest.fixture
def page(new_context):
    return new_context().new_page()
