"""A request id for every request, and the JSON answer to an unexpected error.

:class:`RequestId` (pure ASGI middleware, outermost) takes the caller's ``X-Request-ID`` when
it is sane (1–128 characters of letters, digits and ``._:-``), else makes one (32 hex
digits), keeps it in :data:`starcal.logs.request_id` for every log record of the request and
returns it in the ``X-Request-ID`` response header. An exception nothing else handled is
logged with its traceback and answered ``500 {"detail": [...], "request_id": ...}`` as
JSON — never as text/plain.
"""

from __future__ import annotations

import json
import logging
import re
import uuid

from ..logs import request_id
from .headers import security_headers

HEADER = b"x-request-id"
SANE = re.compile(r"^[A-Za-z0-9._:-]{1,128}$")
log = logging.getLogger("starcal.api")


def incoming_or_new(headers: list[tuple[bytes, bytes]]) -> str:
    for name, value in headers:
        if name.lower() == HEADER:
            text = value.decode("latin-1").strip()
            if SANE.match(text):
                return text
            break
    return uuid.uuid4().hex


def error_body(rid: str) -> bytes:
    return json.dumps({
        "detail": [{"field": None, "message": "internal server error: the server logged it with this "
                    "request_id; please report it"}],
        "request_id": rid,
    }).encode()


class RequestId:
    def __init__(self, app) -> None:
        self.app = app

    async def __call__(self, scope, receive, send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        rid = incoming_or_new(scope.get("headers") or [])
        token = request_id.set(rid)
        started = False

        async def send_with_id(message) -> None:
            nonlocal started
            if message["type"] == "http.response.start":
                started = True
                headers = [(k, v) for k, v in message.get("headers", []) if k.lower() != HEADER]
                message = {**message, "headers": [*headers, (HEADER, rid.encode())]}
            await send(message)

        try:
            await self.app(scope, receive, send_with_id)
        except Exception:
            log.exception("unhandled error in %s %s", scope.get("method"), scope.get("path"))
            if started:  # too late for an answer of our own; the connection is cut
                raise
            body = error_body(rid)
            await send({"type": "http.response.start", "status": 500, "headers": [
                (b"content-type", b"application/json"), (b"content-length", str(len(body)).encode()),
                (HEADER, rid.encode()), *security_headers()]})
            await send({"type": "http.response.body", "body": body})
        finally:
            request_id.reset(token)
