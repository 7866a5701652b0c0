"""Every error answer has one shape: ``{"detail": [{"field", "message", "code", "params"}]}``.

``code`` is a key of :data:`starcal.messages.MESSAGES` and ``params`` fill its template, so a
client can answer in its own language; ``message`` is the English text.

:class:`ApiError` carries an HTTP status; :class:`~starcal.errors.InputError` is 422;
request validation errors are 422 with the offending field; an oversized body is 413.
A 5xx is a bug: the last-resort handler still answers JSON in the same shape.
"""

from __future__ import annotations

import logging
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from pydantic import BaseModel, Field
from sqlalchemy.exc import DataError, IntegrityError, OperationalError, StatementError
from starlette.exceptions import HTTPException as StarletteHTTPException

from ..errors import InputError, Problem
from ..exchange import field_path, pydantic_problem
from ..services.errors import ApiError, conflict, forbidden, not_found  # noqa: F401  (re-exported)

log = logging.getLogger("starcal.api")

#: Starlette's own HTTP errors (no such route, wrong method) by status
HTTP_CODES = {404: "http.not_found", 405: "http.method_not_allowed"}


class ErrorItem(BaseModel):
    field: str | None
    message: str = Field(description="English text of the code with its params filled in")
    code: str = Field(description="Stable message code (docs/api.md, Error codes)")
    params: dict[str, Any] = Field(description="Values the code's template names")


class ErrorBody(BaseModel):
    detail: list[ErrorItem]


def unauthorized(code: str = "auth.sign_in", /, **params: Any) -> ApiError:
    return ApiError.of(401, code, "Authorization", headers={"WWW-Authenticate": "Bearer"}, **params)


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
            if e.get("type") == "storable":  # schemas.Strict: a NUL, lone surrogate or NaN inside
                ctx = e.get("ctx") or {}
                inner = ctx.get("field")
                if inner:
                    where = f"{where}.{inner}" if where else inner
                problems.append(Problem.of(str(ctx.get("code")), where))
            else:
                problems.append(pydantic_problem(e, where))
        return _json(422, problems or [Problem.of("request.invalid_request")])

    @app.exception_handler(StarletteHTTPException)
    async def _http(_request: Request, exc: StarletteHTTPException) -> JSONResponse:
        problem = getattr(exc, "problem", None)
        if not isinstance(problem, Problem):  # Starlette's own: no route, wrong method
            code = HTTP_CODES.get(exc.status_code, "http.error")
            problem = Problem.of(code, None, status=exc.status_code, detail=str(exc.detail))
        return _json(exc.status_code, [problem], getattr(exc, "headers", None))

    @app.exception_handler(IntegrityError)
    async def _integrity(_request: Request, exc: IntegrityError) -> JSONResponse:
        log.info("integrity error: %s", exc.orig)
        return _json(409, [Problem.of("db.conflict")])

    @app.exception_handler(DataError)
    async def _data(_request: Request, exc: DataError) -> JSONResponse:
        log.info("data error: %s", exc.orig)
        return _json(422, [Problem.of("db.out_of_range")])

    @app.exception_handler(StatementError)
    async def _statement(_request: Request, exc: StatementError) -> JSONResponse:
        log.warning("statement error: %s", exc.orig)
        return _json(422, [Problem.of("db.not_storable")])

    @app.exception_handler(OverflowError)
    async def _overflow(_request: Request, exc: OverflowError) -> JSONResponse:
        return _json(422, [Problem.of("db.overflow", None, detail=str(exc))])

    @app.exception_handler(OperationalError)
    async def _operational(_request: Request, exc: OperationalError) -> JSONResponse:
        log.error("database unavailable: %s", exc.orig)
        return _json(503, [Problem.of("db.unavailable")], {"Retry-After": "1"})
