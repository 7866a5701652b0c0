"""Vendored JavaScript files served gzip-compressed: plotly.min.js (4.8 MB, the plotly
package's full bundle) and the files of ``frontend/vendor/`` (plotly-basic.min.js, the official
partial bundle the review pages load: 1.19 MB, 0.39 MB gzip).

The file is compressed once per process, in a background thread started with the app (so
start-up does not wait), and kept in memory with its ETag. Clients that accept gzip get the
compressed bytes with ``Content-Encoding: gzip``; every answer carries ``Vary:
Accept-Encoding``, the ETag (weak, ``W/"…"``, on the gzip bytes) and ``Cache-Control``;
``If-None-Match`` answers 304. (The app's :mod:`.compress` leaves these answers as they are.)
"""

from __future__ import annotations

import gzip
import hashlib
import threading
from dataclasses import dataclass
from pathlib import Path

from fastapi import FastAPI, Request, Response

CACHE_CONTROL = "public, max-age=86400"  # a day, then revalidated by ETag (the URL has no version)


@dataclass(frozen=True)
class Compressed:
    raw: bytes
    gz: bytes
    etag: str


_lock = threading.Lock()
_done: dict[tuple[str, int, int], Compressed] = {}
_workers: dict[tuple[str, int, int], threading.Thread] = {}


def _key(path: Path) -> tuple[str, int, int]:
    st = path.stat()
    return str(path), st.st_size, st.st_mtime_ns


def _compress(key: tuple[str, int, int]) -> None:
    raw = Path(key[0]).read_bytes()
    gz = gzip.compress(raw, compresslevel=9, mtime=0)
    etag = '"' + hashlib.sha256(raw).hexdigest()[:32] + '"'
    with _lock:
        _done[key] = Compressed(raw, gz, etag)


def precompress(path: Path) -> None:
    """Start compressing ``path`` in the background (once per process and file version)."""
    key = _key(path)
    with _lock:
        if key in _done or key in _workers:
            return
        worker = threading.Thread(target=_compress, args=(key,), name="precompress-js", daemon=True)
        _workers[key] = worker
    worker.start()


def compressed(path: Path) -> Compressed:
    key = _key(path)
    precompress(path)
    with _lock:
        worker = _workers.get(key)
    if worker is not None:
        worker.join()
    if key not in _done:  # the worker failed: compress here, so the error is raised and seen
        _compress(key)
    return _done[key]


def js_response(path: Path, request: Request) -> Response:
    c = compressed(path)
    headers = {"Cache-Control": CACHE_CONTROL, "ETag": c.etag, "Vary": "Accept-Encoding"}
    # weak comparison (RFC 9110 §13.1.2): the gzip answer's ETag is W/"…" (its bytes differ)
    if c.etag in [t.strip().removeprefix("W/") for t in request.headers.get("if-none-match", "").split(",")]:
        return Response(status_code=304, headers=headers)
    accepts = request.headers.get("accept-encoding", "")
    if "gzip" in [part.split(";")[0].strip() for part in accepts.split(",")]:
        return Response(c.gz, media_type="application/javascript",
                        headers={**headers, "ETag": f"W/{c.etag}", "Content-Encoding": "gzip"})
    return Response(c.raw, media_type="application/javascript", headers=headers)


def add_routes(app: FastAPI, frontend: Path) -> list[str]:
    """``GET /vendor/<name>`` for every ``frontend/vendor/*.js`` (compressed in the background
    now); call before the frontend's static mount, which would serve them uncompressed."""
    paths = []
    for js in sorted((frontend / "vendor").glob("*.js")):
        precompress(js)
        app.add_api_route(f"/vendor/{js.name}", _endpoint(js), methods=["GET"], include_in_schema=False)
        paths.append(f"/vendor/{js.name}")
    return paths


def _endpoint(js: Path):
    def vendored(request: Request) -> Response:
        return js_response(js, request)

    vendored.__name__ = f"vendor_{js.stem.replace('.', '_').replace('-', '_')}"
    return vendored
