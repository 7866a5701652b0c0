"""Refusals a service raises with the HTTP status the API answers them with.

They are :class:`~starcal.errors.InputError` (``{"detail": [{"field", "message", "code",
"params"}]}``) with a status; :mod:`starcal.api.errors` answers them. Defined here so services
need not import api. ``ApiError.of(409, "sessions.approved", "id", id=3)`` names a code of
:mod:`starcal.messages` like every other refusal.
"""

from __future__ import annotations

from typing import Any

from ..errors import InputError, Problem


class ApiError(InputError):
    """An input error with its HTTP status (401, 403, 404, 409, 413, 422)."""

    def __init__(self, status: int, problems: list[Problem], headers: dict | None = None):
        super().__init__(problems)
        self.status = status
        self.headers = headers

    @classmethod
    # the HTTP status comes first: not a drop-in for InputError.of, so mypy's override check is moot
    def of(cls, status: int, code: str, where: str | None = None, /, *,  # type: ignore[override]
           headers: dict | None = None, **params: Any) -> ApiError:
        return cls(status, [Problem.of(code, where, **params)], headers)


def not_found(what: str, ident: object, field: str | None = "id") -> ApiError:
    """404 ``no {what} with id {id}``; ``what`` is one of :data:`starcal.messages.RECORD_KINDS`."""
    return ApiError.of(404, "record.not_found", field, what=what, id=ident)


def conflict(code: str, field: str | None = None, /, **params: Any) -> ApiError:
    return ApiError.of(409, code, field, **params)


def forbidden(code: str, /, **params: Any) -> ApiError:
    return ApiError.of(403, code, None, **params)
