"""HTTP side of the station client: station-key auth and retries with exponential backoff.

A request is retried when the server cannot be reached (connection refused or reset,
timeouts) or answers 408, 429 or 5xx; any other 4xx is the input's fault and is raised at
once (:class:`Refused`, with the server's ``detail`` naming the field). The k-th retry waits
``min(max_s, first_s · factor^k)``, with "equal jitter" (a uniform draw in the upper half)
so stations reconnecting together spread out; ``Retry-After`` is honoured when longer.
"""

from __future__ import annotations

import random
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import httpx

#: answers worth retrying: the request may succeed later unchanged
RETRY_STATUS = frozenset({408, 429, 500, 502, 503, 504})


class ClientError(Exception):
    """Base of the station client's errors."""


class Unreachable(ClientError):
    """The server could not be reached (or kept failing) after every attempt."""


class Refused(ClientError):
    """The server refused the request (4xx): ``detail`` lists ``{"field", "message"}``."""

    def __init__(self, status: int, detail: list[dict]):
        self.status = status
        self.detail = detail
        text = "; ".join(f"{d.get('field')}: {d.get('message')}" if d.get("field") else str(d.get("message"))
                         for d in detail)
        super().__init__(f"HTTP {status}: {text}")


@dataclass(frozen=True)
class Backoff:
    """Retry schedule: ``attempts`` tries in all, waits ``first_s · factor^k`` capped at ``max_s``."""

    attempts: int = 8
    first_s: float = 0.25
    factor: float = 2.0
    max_s: float = 10.0
    jitter: bool = True

    def delay_s(self, k: int, rng: random.Random | None = None) -> float:
        """Wait before retry ``k`` (0-based)."""
        d = min(self.max_s, self.first_s * self.factor ** k)
        if self.jitter:
            d *= 0.5 + 0.5 * (rng or random).random()
        return d


def _detail(r: httpx.Response) -> list[dict]:
    try:
        body = r.json()
    except ValueError:
        return [{"field": None, "message": r.text[:500] or r.reason_phrase}]
    detail = body.get("detail") if isinstance(body, dict) else None
    if isinstance(detail, list):
        return [d if isinstance(d, dict) else {"field": None, "message": str(d)} for d in detail]
    return [{"field": None, "message": str(detail if detail is not None else body)}]


class StationClient:
    """The REST API as station software uses it, authenticated by a station key (``X-API-Key``).

    ``http`` may be any :class:`httpx.Client` (tests pass FastAPI's TestClient); ``sleep``
    is the wait between retries.
    """

    def __init__(self, server: str, api_key: str, *, backoff: Backoff | None = None,
                 timeout_s: float = 60.0, http: httpx.Client | None = None,
                 sleep: Callable[[float], None] = time.sleep):
        if not api_key or not api_key.strip():
            raise ValueError("api_key: give the station key (created by a supervisor, "
                             "POST /api/v1/api-keys)")
        self.server = server.rstrip("/")
        self.backoff = backoff or Backoff()
        self.sleep = sleep
        self._headers = {"X-API-Key": api_key.strip()}
        self._own = http is None
        self.http = http or httpx.Client(timeout=timeout_s)
        self.failures = 0  #: attempts that failed and were retried (for logs and tests)

    def close(self) -> None:
        if self._own:
            self.http.close()

    def __enter__(self) -> StationClient:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def request(self, method: str, path: str, json: Any = None) -> httpx.Response:
        """One API call with retries; the answer of the first attempt that is not retried."""
        url = f"{self.server}{path}"
        last = ""
        for k in range(self.backoff.attempts):
            if k:
                self.failures += 1
            try:
                r = self.http.request(method, url, json=json, headers=self._headers)
            except httpx.TransportError as exc:
                last = f"{type(exc).__name__}: {exc}"
            else:
                if r.status_code < 400:
                    return r
                if r.status_code not in RETRY_STATUS:
                    raise Refused(r.status_code, _detail(r))
                last = f"HTTP {r.status_code}"
                wait = self.backoff.delay_s(k)
                retry_after = r.headers.get("Retry-After", "")
                if retry_after.isdigit():
                    wait = max(wait, min(float(retry_after), self.backoff.max_s))
                if k + 1 < self.backoff.attempts:
                    self.sleep(wait)
                continue
            if k + 1 < self.backoff.attempts:
                self.sleep(self.backoff.delay_s(k))
        raise Unreachable(f"{self.server}: no answer after {self.backoff.attempts} attempts ({last})")

    def post_sightings(self, session_id: int, sightings: Sequence[dict]) -> list[dict]:
        """Store ``sightings`` (one batch, ≤ 10,000) in a session; the stored records, each with
        ``stored_now`` (False: that ``client_id`` was already stored)."""
        r = self.request("POST", f"/api/v1/sessions/{int(session_id)}/sightings", list(sightings))
        return r.json()

    def create_session(self, body: dict) -> dict:
        return self.request("POST", "/api/v1/sessions", body).json()

    def get(self, path: str) -> Any:
        return self.request("GET", path).json()
