"""gzip for the session review page's data, ``GET /api/v1/review/sessions/{id}`` (ASGI middleware).

The bundle is the page's one sizeable network answer on a repeat visit (the service worker
gives everything else from its cache): ~25 kB of JSON for a night of 16 sightings, ~5 kB
gzip, ~80 ms less at 2 Mbit/s (issue 13, bench/review_first_load.py). Starlette's
``GZipMiddleware`` does the work (``Content-Encoding: gzip``, ``Vary: Accept-Encoding``, only
for clients that accept it and answers of at least ``minimum_size`` bytes). Only these answers:
they carry no secret (no token) that compression beside reflected input could reveal (BREACH),
and the other answers keep their measured cost.
"""

from __future__ import annotations

from starlette.middleware.gzip import GZipMiddleware

#: GET answers under this path are compressed
PREFIX = "/api/v1/review/sessions/"


class CompressReview:
    def __init__(self, app, minimum_size: int = 1000, compresslevel: int = 6):
        self.app = app
        self.gzip = GZipMiddleware(app, minimum_size=minimum_size, compresslevel=compresslevel)

    async def __call__(self, scope, receive, send):
        if scope["type"] == "http" and scope["method"] == "GET" and scope["path"].startswith(PREFIX):
            return await self.gzip(scope, receive, send)
        return await self.app(scope, receive, send)
