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
from dataclasses import dataclass, field
from pathlib import Path

import httpx
import pytest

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


@dataclass
class Server:
    """A running ``starcal serve`` subprocess."""

    data_dir: Path
    port: int = field(default_factory=_free_port)
    proc: subprocess.Popen | None = None
    log_path: Path | None = None

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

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
