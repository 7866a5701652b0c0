"""Shared pieces of the browser tests: the ``starcal serve`` subprocess and Chromium settings.

Kept out of conftest.py so test helpers can import them by a unique module name.
"""

from __future__ import annotations

import io
import os
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager, nullcontext
from dataclasses import dataclass, field
from pathlib import Path

import httpx
import pytest
from sqlalchemy import create_engine, text
from starcal.db.scratch import postgres_problem, scratch_database

CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
    "--disable-component-update", "--no-first-run", "--disable-sync",
]
ADMIN_PASSWORD = "e2e-admin-password-1"
PORTRAIT = {"width": 768, "height": 1024}
LANDSCAPE = {"width": 1024, "height": 768}


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


#: the database engines the browser flows marked ``@pytest.mark.both_engines`` run on
ENGINES = ("sqlite", "postgresql")


@dataclass
class Server:
    """A running ``starcal serve`` subprocess, on ``database_url`` (None: the default SQLite
    file in ``data_dir``)."""

    data_dir: Path
    database_url: str | None = None
    port: int = field(default_factory=_free_port)
    proc: subprocess.Popen | None = None
    log_path: Path | None = None

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    @property
    def effective_database_url(self) -> str:
        """The database the server stores in (as ``Settings.effective_database_url``)."""
        return self.database_url or f"sqlite:///{(self.data_dir / 'starcal.sqlite3').resolve()}"

    def scalar(self, sql: str, **params):
        """One value read straight from the server's database (SQLAlchemy, not the API): the
        tests' proof that what the browser sent was stored on this engine, in this schema."""
        engine = create_engine(self.effective_database_url)
        try:
            with engine.connect() as conn:
                return conn.execute(text(sql), params).scalar()
        finally:
            engine.dispose()

    def env(self) -> dict:
        env = dict(os.environ)
        env.update({
            "STARCAL_DATA_DIR": str(self.data_dir),
            "STARCAL_ADMIN_PASSWORD": ADMIN_PASSWORD,
            "STARCAL_SECRET_KEY": "e2e-secret-key-0123456789abcdef0123",
            "STARCAL_CATALOG_MAX_MAG": "5.5",
            "STARCAL_HOST": "127.0.0.1",
            "STARCAL_PORT": str(self.port),
        })
        if self.database_url:
            env["STARCAL_DATABASE_URL"] = self.database_url
        else:
            env.pop("STARCAL_DATABASE_URL", None)
        return env

    def start(self, timeout_s: float = 120.0) -> None:
        self.log_path = self.data_dir / "server.log"
        log = open(self.log_path, "ab")  # noqa: SIM115 (closed with the process)
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "starcal.cli", "serve", "--port", str(self.port)],
            env=self.env(), stdout=log, stderr=subprocess.STDOUT,
        )
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                pytest.fail(f"starcal serve exited with {self.proc.returncode}:\n{self.log()}")
            try:
                if httpx.get(f"{self.url}/api/v1/health", timeout=2.0).status_code == 200:
                    return
            except httpx.HTTPError:
                pass
            time.sleep(0.25)
        self.stop()
        pytest.fail(f"starcal serve did not answer within {timeout_s:.0f} s:\n{self.log()}")

    def stop(self, crash: bool = False) -> None:
        """Terminate (or, with ``crash``, kill -9) the server."""
        if self.proc is not None and self.proc.poll() is None:
            if crash:
                self.proc.kill()
            else:
                self.proc.terminate()
            try:
                self.proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(timeout=5)
        self.proc = None

    def restart(self, crash: bool = False) -> None:
        """Stop (or kill) and start again on the same port and data (sessions, tokens survive)."""
        self.stop(crash=crash)
        self.start()

    def log(self) -> str:
        return self.log_path.read_text(errors="replace")[-4000:] if self.log_path else ""


@contextmanager
def running_server(engine: str, data_dir: Path) -> Iterator[Server]:
    """A started server on ``engine``: "sqlite" (the data directory's file) or "postgresql" (a
    new schema of STARCAL_TEST_DATABASE_URL from :func:`starcal.db.scratch.scratch_database`,
    unique per server, so xdist workers never share one; dropped after). ``starcal serve``
    migrates it at start as in production; ``GET /api/v1/health`` must then name ``engine``."""
    if engine == "postgresql" and (problem := postgres_problem()):
        pytest.fail(f"{problem}; set STARCAL_TEST_DATABASE_URL (the PostgreSQL e2e tests are required)")
    database = nullcontext() if engine == "sqlite" else scratch_database(engine, data_dir)
    with database as url:
        srv = Server(data_dir, database_url=url)
        srv.start()
        try:
            health = httpx.get(f"{srv.url}/api/v1/health", timeout=10).json()
            assert health["database"] == engine and health["database_ok"], health
            yield srv
        finally:
            srv.stop()


def wait_js(page, expression: str, timeout: float = 20_000) -> None:
    """Wait until the JavaScript ``expression`` is truthy in ``page`` (a hang guard of
    ``timeout`` ms). Unlike ``page.wait_for_function`` it compiles nothing in the page, so
    it works under the app's Content-Security-Policy (no eval): each poll is one
    ``page.evaluate``, which the DevTools protocol runs outside the policy."""
    from playwright.sync_api import Error

    deadline = time.monotonic() + timeout / 1000
    while True:
        try:
            if page.evaluate(expression):
                return
        except Error as exc:  # a navigation replaced the page's context: look again
            if "context was destroyed" not in str(exc) and "navigat" not in str(exc):
                raise
        assert time.monotonic() < deadline, f"timed out waiting for {expression}"
        time.sleep(0.05)


#: the PDF's typographic ligatures (ﬀ, ﬁ, ...) read back as the letters that were printed
LIGATURES = str.maketrans({"ﬀ": "ff", "ﬁ": "fi", "ﬂ": "fl", "ﬃ": "ffi", "ﬄ": "ffl", "ﬅ": "st", "ﬆ": "st"})


def pdf_text(pdf: bytes) -> tuple[str, int]:
    """The text of a printed PDF (whitespace collapsed, ligatures as letters) and its page count."""
    from pypdf import PdfReader

    reader = PdfReader(io.BytesIO(pdf))
    text = "\n".join(p.extract_text() for p in reader.pages)
    return " ".join(text.translate(LIGATURES).split()), len(reader.pages)
