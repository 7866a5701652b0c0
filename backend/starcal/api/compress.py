"""gzip for every answer worth compressing, except the two that carry a secret (ASGI middleware).

The review pages' history answers are the sizeable part of a visit over a slow site link
(issue 13): on 5,000 sessions one instrument's five history answers are ~250 kB of JSON (1 s
at 2 Mbit/s), all instruments' pointing history 1.37 MB (5.5 s), and JSON of repeated keys and
numbers shrinks ~6× (bench/review_dashboard_load.py). One rule for every route: Starlette's
``GZipMiddleware`` compresses an answer of at least :data:`MINIMUM_SIZE` bytes for a client
whose ``Accept-Encoding`` names gzip (``Content-Encoding: gzip``; ``Vary: Accept-Encoding`` on
every answer that size, compressed or not), streamed answers chunk by chunk (CSV and JSON
exports too, without ``Content-Length``), and leaves alone answers that are already encoded
(``/vendor/*.js``, gzip once per process: :mod:`.vendor_js`), partial ones (206) and images,
fonts and archives. A gzip answer's strong ``ETag`` (the static files', ``/vendor/*.js``) is
made weak (``W/"…"``, as nginx does): its bytes differ from the plain answer's, so the
validator must not claim byte identity (RFC 9110 §8.8.1); ``If-None-Match`` compares weakly
(StaticFiles, :mod:`.vendor_js`) and still answers 304.

Not compressed: :data:`SECRET_ANSWERS`, the answers that show a credential (the bearer token of
a sign-in, a new station key). Compression beside input an attacker chooses lets the attacker
read a secret from answer sizes (BREACH); no other answer carries one — the bearer token and
the station key travel in request headers only.

:data:`COMPRESSLEVEL` was chosen by measuring (bench/review_dashboard_load.py, zlib on the
1.37 MB answer, best of 5): level 1 sends 284 kB for ~8 ms of CPU, level 6 226 kB for ~26 ms,
level 9 218 kB for ~52 ms. From 1 to 6 the 58 kB saved are 0.23 s at 2 Mbit/s for 18 ms of
CPU; from 6 to 9 the 8 kB saved (30 ms on the link) cost twice the CPU. Answers of 128 kB or
more are compressed in a worker thread (Starlette), so the event loop does not wait.
"""

from __future__ import annotations

from starlette.datastructures import MutableHeaders
from starlette.middleware.gzip import GZipMiddleware
from starlette.types import ASGIApp, Message, Receive, Scope, Send

#: zlib level: see the module's docstring for the measurement
COMPRESSLEVEL = 6
#: answers shorter than this go as they are (one TCP segment either way; gzip's header costs 18 bytes)
MINIMUM_SIZE = 1000
#: (method, path) of the answers that carry a credential: never compressed (BREACH)
SECRET_ANSWERS = frozenset({
    ("POST", "/api/v1/auth/token"),  # TokenOut.access_token
    ("POST", "/api/v1/api-keys"),  # ApiKeyCreated.key, shown this once
})


def carries_secret(method: str, path: str) -> bool:
    return (method.upper(), path.rstrip("/") or "/") in SECRET_ANSWERS


class Compress:
    """``GZipMiddleware`` for every HTTP answer except :data:`SECRET_ANSWERS`; a gzip answer's
    strong ETag made weak."""

    def __init__(self, app: ASGIApp, minimum_size: int = MINIMUM_SIZE, compresslevel: int = COMPRESSLEVEL):
        self.app = app
        self.gzip = GZipMiddleware(app, minimum_size=minimum_size, compresslevel=compresslevel)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http" or carries_secret(scope["method"], scope["path"]):
            return await self.app(scope, receive, send)

        async def weak_etag(message: Message) -> None:
            if message["type"] == "http.response.start":
                headers = MutableHeaders(raw=message.setdefault("headers", []))
                etag = headers.get("etag")
                if etag and not etag.startswith("W/") and headers.get("content-encoding") == "gzip":
                    headers["etag"] = f"W/{etag}"
            await send(message)

        await self.gzip(scope, receive, weak_etag)
