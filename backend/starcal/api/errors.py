"""Every error answer has one shape: ``{"detail": [{"field": ..., "message": ...}]}``.

:class:`ApiError` carries an HTTP status; :class:`~starcal.errors.InputError` is 422;
request validation errors are 422 with the offending field; an oversized body is 413.
A 5xx is a bug: the last-resort handler still answers JSON in the same shape.
"""

from __future__ import annotations

import logging

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from pydantic import BaseModel
from sqlalchemy.exc import DataError, IntegrityError, OperationalError, StatementError
from starlette.exceptions import HTTPException as StarletteHTTPException

from ..errors import InputError, Problem
from ..exchange import field_path, type_message
from ..services.errors import ApiError, conflict, forbidden, not_found  # noqa: F401  (re-exported)

log = logging.getLogger("starcal.api")


class ErrorItem(BaseModel):
    field: str | None
    message: str


class ErrorBody(BaseModel):
    detail: list[ErrorItem]


def unauthorized(message: str = "sign in: send a bearer token (POST /api/v1/auth/token) or a "
                 "station key in X-API-Key") -> ApiError:
    return ApiError(401, message, "Authorization", headers={"WWW-Authenticate": "Bearer"})


def _described(text: str) -> dict:
    return {"model": ErrorBody, "description": text}


#: error answers every router documents (so the OpenAPI schema tells the whole truth)
ERROR_RESPONSES: dict[int | str, dict] = {
    400: _described("Malformed request"),
    401: _described("No or invalid credentials"),
    403: _described("The signed-in role may not do this"),
    404: _described("No such record"),
    409: _described("Conflicts with the stored state (approved session, duplicate name)"),
    413: _described("Body larger than the server accepts"),
    422: _described("Invalid input; each problem names its field"),
}


def field_of(loc: tuple) -> str | None:
    """``("body", "sightings", 3, "utc")`` → ``sightings[3].utc``; query/path names stay bare."""
    parts = tuple(loc)
    if parts and parts[0] in ("body", "query", "path", "header", "cookie", "form"):
        parts = parts[1:]
    return field_path(parts) or None


def _message(err: dict) -> str:
    kind = err.get("type", "")
    if kind == "json_invalid":
        return "not valid JSON: " + str(err.get("ctx", {}).get("error", "syntax error"))
    if kind == "extra_forbidden":
        return "unknown field (check the spelling)"
    if kind == "finite_number":
        return "must be a finite number (NaN and Infinity are not accepted)"
    if kind == "missing":
        return "required"
    return type_message(err)


def _json(status: int, problems: list[Problem], headers: dict | None = None) -> JSONResponse:
    return JSONResponse({"detail": [p.to_dict() for p in problems]}, status_code=status,
                        headers=headers)


def install(app: FastAPI) -> None:
    @app.exception_handler(InputError)
    async def _input(_request: Request, exc: InputError) -> JSONResponse:
        status = getattr(exc, "status", 422)
        return _json(status, exc.problems, getattr(exc, "headers", None))

    @app.exception_handler(RequestValidationError)
    async def _validation(_request: Request, exc: RequestValidationError) -> JSONResponse:
        problems = []
        for e in exc.errors():
            where = field_of(tuple(e.get("loc", ())))
            inner = (e.get("ctx") or {}).get("field") if e.get("type") == "storable" else None
            if inner:
                where = f"{where}.{inner}" if where else inner
            problems.append(Problem(where, _message(e)))
        return _json(422, problems or [Problem(None, "invalid request")])

    @app.exception_handler(StarletteHTTPException)
    async def _http(_request: Request, exc: StarletteHTTPException) -> JSONResponse:
        return _json(exc.status_code, [Problem(getattr(exc, "field", None), str(exc.detail))],
                     getattr(exc, "headers", None))

    @app.exception_handler(IntegrityError)
    async def _integrity(_request: Request, exc: IntegrityError) -> JSONResponse:
        log.info("integrity error: %s", exc.orig)
        return _json(409, [Problem(None, "conflicts with a stored record (a name, serial or "
                                         "client_id already in use, or a reference to a missing record)")])

    @app.exception_handler(DataError)
    async def _data(_request: Request, exc: DataError) -> JSONResponse:
        log.info("data error: %s", exc.orig)
        return _json(422, [Problem(None, "a value is out of the range the database stores "
                                         "(a number too large, or text it cannot hold)")])

    @app.exception_handler(StatementError)
    async def _statement(_request: Request, exc: StatementError) -> JSONResponse:
        log.warning("statement error: %s", exc.orig)
        return _json(422, [Problem(None, "a value could not be stored: check numbers and text "
                                         "for out-of-range or unprintable content")])

    @app.exception_handler(OverflowError)
    async def _overflow(_request: Request, exc: OverflowError) -> JSONResponse:
        return _json(422, [Problem(None, f"a number is too large to look up or store ({exc})")])

    @app.exception_handler(OperationalError)
    async def _operational(_request: Request, exc: OperationalError) -> JSONResponse:
        log.error("database unavailable: %s", exc.orig)
        return _json(503, [Problem(None, "the database is busy or unavailable; retry shortly")],
                     {"Retry-After": "1"})
