"""The route class every router uses: credentials first, then a strictly read JSON body.

FastAPI reads and parses a route's body before it resolves the route's dependencies, so
without this an anonymous caller could make the server parse any body, and a malformed
body would answer 422 before 401. :class:`StrictJsonRoute` therefore

- answers 401 before the body is read when a route needs a caller and the request carries
  no credentials, an invalid or expired token, or a malformed station key (the dependency
  then makes the full check: revocation, disabled accounts, key scope);
- parses JSON bodies with :func:`starcal.jsontext.loads` (duplicate keys and over-long
  integers refused naming the key; NaN / Infinity left for the model to refuse by name).
"""

from __future__ import annotations

from collections.abc import Callable, Coroutine
from typing import Any

from fastapi import APIRouter, Request, Response
from fastapi.dependencies.models import Dependant
from fastapi.routing import APIRoute, request_response
from starlette.exceptions import HTTPException as StarletteHTTPException

from .. import jsontext
from ..db.security import split_api_key
from ..errors import InputError, Problem
from .deps import current_principal
from .errors import unauthorized
from .security import read_token


class BodyProblem(StarletteHTTPException):
    """A body refused while it is parsed (FastAPI lets HTTP exceptions through its parser)."""

    def __init__(self, status: int, problem: Problem):
        super().__init__(status, problem.message)
        self.problem = problem


class StrictJsonRequest(Request):
    async def json(self) -> Any:
        if not hasattr(self, "_json"):
            body = await self.body()
            try:
                # NaN / Infinity are read as numbers so that the model refuses them by name
                self._json = jsontext.loads(body, parse_constant=float)
            except InputError as exc:
                raise BodyProblem(422, exc.problems[0]) from None
        return self._json


def _needs_caller(dependant: Dependant) -> bool:
    return any(d.call is current_principal or _needs_caller(d) for d in dependant.dependencies)


def credentials_problem(request: Request) -> str | None:
    """Why the request's credentials cannot be valid, as a message code (None: present and well-formed)."""
    key = request.headers.get("x-api-key")
    if key:
        return None if split_api_key(key.strip()) else "auth.key_unknown"
    scheme, _, token = request.headers.get("authorization", "").partition(" ")
    if scheme.lower() != "bearer" or not token:
        return "auth.sign_in"
    if read_token(request.app.state.secret_key, token.strip()) is None:
        return "auth.token_invalid"
    return None


class StrictJsonRoute(APIRoute):
    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        handler = super().get_route_handler()
        needs_caller = _needs_caller(self.dependant)

        async def strict_handler(request: Request) -> Response:
            if needs_caller:
                problem = credentials_problem(request)
                if problem:
                    raise unauthorized(problem)
            return await handler(StrictJsonRequest(request.scope, request.receive))

        return strict_handler


def harden_router(router: APIRouter) -> None:
    """Make every route of ``router`` a :class:`StrictJsonRoute` (call before including it,
    so a router module needs nothing of its own to be covered). FastAPI builds each
    included route's handler from ``get_route_handler``, which this class wraps."""
    for route in router.routes:
        if isinstance(route, APIRoute) and not isinstance(route, StrictJsonRoute):
            route.__class__ = StrictJsonRoute
            route.app = request_response(route.get_route_handler())
