"""Start-up wait shared by the benchmarks that run a real ``starcal serve`` process."""

from __future__ import annotations

import subprocess
import time
from collections.abc import Callable

import httpx


def wait_until_up(proc: subprocess.Popen, url: str, exit_text: Callable[[], str],
                  timeout_s: float = 120.0) -> None:
    """Return once ``url``/api/v1/health answers 200; exit naming the server's last words
    (``exit_text()``) if the process ends or does not answer within ``timeout_s``."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise SystemExit(f"starcal serve exited:\n{exit_text()}")
        try:
            if httpx.get(f"{url}/api/v1/health", timeout=2).status_code == 200:
                return
        except httpx.HTTPError:
            pass
        time.sleep(0.2)
    proc.kill()
    raise SystemExit(f"starcal serve did not answer within {timeout_s:g} s:\n{exit_text()}")
