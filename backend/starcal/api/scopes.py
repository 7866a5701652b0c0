"""What a station key may do: its scope narrows its account's rights, never widens them.

- ``read``: safe methods only (GET/HEAD), on whatever the account may read;
- ``ingest``: what a station needs to record a night: read plans, the time and catalogs,
  create its own sessions, read them and post sightings to them (the routes check "own");
- ``account``: everything the account may do (keys made before scopes existed).

Routes are named by method and path pattern, so a new route is closed to ``ingest`` keys
until it is listed here.
"""

from __future__ import annotations

import re

SCOPES = ("ingest", "read", "account")
SAFE_METHODS = frozenset({"GET", "HEAD", "OPTIONS"})

_ID = r"[0-9]+"
#: (method, path pattern) an ingest key may call
INGEST_ROUTES = tuple((method, re.compile(pattern)) for method, pattern in (
    ("GET", "/api/v1/auth/me"),
    ("GET", "/api/v1/time"),
    ("GET", "/api/v1/planner"),
    ("POST", "/api/v1/planner"),
    ("GET", "/api/v1/catalogs"),
    ("GET", f"/api/v1/catalogs/{_ID}"),
    ("GET", f"/api/v1/catalogs/{_ID}/stars"),
    ("GET", "/api/v1/sessions"),
    ("POST", "/api/v1/sessions"),
    ("GET", f"/api/v1/sessions/{_ID}"),
    ("GET", f"/api/v1/sessions/{_ID}/sightings"),
    ("POST", f"/api/v1/sessions/{_ID}/sightings"),
))


def refusal(scope: str, method: str, path: str) -> str | None:
    """Why a key of ``scope`` may not call ``method path`` (a message code), or None when it may."""
    method = "GET" if method == "HEAD" else method.upper()
    if scope == "account":
        return None
    if scope == "read":
        if method in SAFE_METHODS:
            return None
        return "scopes.read_only"
    path = path.rstrip("/") or "/"
    if scope == "ingest" and any(m == method and p.fullmatch(path) for m, p in INGEST_ROUTES):
        return None
    return "scopes.ingest_only"
