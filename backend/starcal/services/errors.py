"""Refusals a service raises with the HTTP status the API answers them with.

They are :class:`~starcal.errors.InputError` (``{"detail": [{"field", "message"}]}``) with a
status; :mod:`starcal.api.errors` answers them. Defined here so services need not import api.
"""

from __future__ import annotations

from ..errors import InputError, Problem


class ApiError(InputError):
    """An input error with its HTTP status (401, 403, 404, 409, 413, 422)."""

    def __init__(self, status: int, message: str, field: str | None = None,
                 problems: list[Problem] | None = None, headers: dict | None = None):
        super().__init__(message, field, problems)
        self.status = status
        self.headers = headers


def not_found(what: str, ident: object, field: str | None = "id") -> ApiError:
    return ApiError(404, f"no {what} with id {ident}", field)


def conflict(message: str, field: str | None = None) -> ApiError:
    return ApiError(409, message, field)


def forbidden(message: str) -> ApiError:
    return ApiError(403, message, None)
