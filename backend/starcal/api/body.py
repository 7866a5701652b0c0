"""Raw JSON bodies read strictly (routes that validate with the exchange models themselves).

NaN / Infinity literals are refused (they are not JSON), and so are duplicate keys and
over-long integers (:mod:`starcal.jsontext`); the size limit is enforced by
:class:`BodyLimit` before any of this runs (413, with or without Content-Length).
"""

from __future__ import annotations

import json
import re
from typing import Any

from fastapi import Request
from starlette.exceptions import HTTPException as StarletteHTTPException

from .. import jsontext
from ..errors import Problem
from ..schemas import text_problem
from .errors import ApiError

_CONSTANT = re.compile(rb'"([^"\\]{1,64})"\s*:\s*(-?Infinity|NaN)')


class _Constant(Exception):
    pass


def _no_constants(name: str) -> float:
    raise _Constant(name)


async def read_json(request: Request) -> Any:
    raw = await request.body()
    if not raw.strip():
        raise ApiError.of(422, "body.empty", None)
    try:
        data = jsontext.loads(raw, parse_constant=_no_constants)
    except _Constant as exc:
        hit = _CONSTANT.search(raw)
        field = hit.group(1).decode("utf-8", "replace") if hit else None
        raise ApiError.of(422, "body.non_finite_literal", field, args=exc.args[0]) from None
    except UnicodeDecodeError:
        raise ApiError.of(400, "body.not_utf8", None) from None
    except json.JSONDecodeError as exc:
        raise ApiError.of(422,
                          "body.json_syntax",
                          None,
                          problem=jsontext.syntax_problem(exc.msg),
                          lineno=exc.lineno,
                          colno=exc.colno) from None
    except RecursionError:
        raise ApiError.of(422, "body.too_deep", None) from None
    found = text_problem(data)
    if found:
        raise ApiError.of(422, found[1], found[0] or None)
    return data


class BodyTooLarge(StarletteHTTPException):
    """Raised while the body is received, so whoever reads it (FastAPI's body parser, a
    route's own reader) answers 413 through the app's error handler."""

    def __init__(self, max_bytes: int):
        self.problem = Problem.of("request.too_large", None, max_bytes=max_bytes)
        super().__init__(413, self.problem.message)


class BodyLimit:
    """ASGI middleware: bodies over ``max_bytes`` get 413 (Content-Length or counted, so a
    chunked body without Content-Length is cut off too)."""

    def __init__(self, app, max_bytes: int):
        self.app = app
        self.max_bytes = max_bytes

    async def __call__(self, scope, receive, send):
        if scope["type"] != "http":
            return await self.app(scope, receive, send)
        for name, value in scope.get("headers", ()):
            if name == b"content-length":
                try:
                    too_big = int(value) > self.max_bytes
                except ValueError:
                    too_big = False
                if too_big:
                    return await self._reject(send)
        seen = 0
        limit = self.max_bytes

        async def counted():
            nonlocal seen
            message = await receive()
            if message["type"] == "http.request":
                seen += len(message.get("body", b""))
                if seen > limit:
                    raise BodyTooLarge(limit)
            return message

        started = False

        async def tracking_send(message):
            nonlocal started
            if message["type"] == "http.response.start":
                started = True
            await send(message)

        try:
            await self.app(scope, counted, tracking_send)
        except BodyTooLarge:
            if not started:
                await self._reject(send)

    async def _reject(self, send) -> None:
        body = json.dumps({"detail": [BodyTooLarge(self.max_bytes).problem.to_dict()]}
                          ).encode()
        await send({"type": "http.response.start", "status": 413,
                    "headers": [(b"content-type", b"application/json"),
                                (b"content-length", str(len(body)).encode())]})
        await send({"type": "http.response.body", "body": body})


async def json_body(request: Request) -> Any:
    """:func:`read_json` as a dependency, so a route doing blocking work can be a plain ``def``
    (run in the threadpool) and still read its body strictly. Declare it after the
    credentials, so an unauthenticated request is refused before its body is read."""
    return await read_json(request)
