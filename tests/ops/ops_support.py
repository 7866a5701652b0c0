"""Helpers of the operations tests: free ports, a server process started and stopped."""

from __future__ import annotations

import socket
import subprocess
import time
from pathlib import Path

import httpx

REPO = Path(__file__).resolve().parents[2]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_until_up(proc: subprocess.Popen, base: str, limit_s: float = 180) -> httpx.Response:
    """Poll /api/v1/health until it answers; fail with the server's output if it exits."""
    deadline = time.monotonic() + limit_s
    while True:
        if proc.poll() is not None:
            raise AssertionError(f"the server exited with {proc.returncode}:\n{proc.stdout.read()}")
        try:
            return httpx.get(f"{base}/api/v1/health", timeout=2)
        except httpx.HTTPError:
            if time.monotonic() > deadline:
                raise AssertionError("the server did not answer") from None
            time.sleep(0.3)


def stop(proc: subprocess.Popen) -> str:
    """Stop a server started by a test and return what it printed."""
    proc.terminate()
    try:
        out, _ = proc.communicate(timeout=20)
    except subprocess.TimeoutExpired:
        proc.kill()
        out, _ = proc.communicate(timeout=5)
    return out
