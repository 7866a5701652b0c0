"""What every request and response body shares: strict inputs (unknown fields, NaN and
Infinity refused), ``from_attributes`` outputs, the value sets of roles, methods and statuses."""

from __future__ import annotations

import math
from datetime import datetime
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator
from pydantic_core import PydanticCustomError

from .. import methods

Role = Literal["observer", "supervisor", "admin"]
Method = Literal[methods.names()]  # the registry's (:mod:`starcal.methods`)
Status = Literal["draft", "submitted", "approved", "returned"]
InstrumentKind = Literal["phototheodolite", "total_station", "theodolite", "telescope", "other"]

Name = Field(min_length=1, max_length=200)


def _storable(value: Any) -> bool:
    """True when no string holds NUL or a lone surrogate and every float is finite: the
    quick walk (no field paths built) that every request body takes."""
    stack = [value]
    while stack:
        v = stack.pop()
        if isinstance(v, str):
            if "\x00" in v or (not v.isascii() and not _encodes(v)):
                return False
        elif isinstance(v, float):
            if not math.isfinite(v):
                return False
        elif isinstance(v, dict):
            stack.extend(v.keys())
            stack.extend(v.values())
        elif isinstance(v, list):
            stack.extend(v)
    return True


def _encodes(text: str) -> bool:
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        return False
    return True


def text_problem(value: Any, path: str = "") -> tuple[str, str] | None:
    """(field, message) for the first string holding NUL or a lone surrogate, or the first
    non-finite number (no database or JSON answer holds those), walking dicts and lists;
    None when everything is storable."""
    if _storable(value):
        return None
    return _first_problem(value, path)


def _first_problem(value: Any, path: str) -> tuple[str, str] | None:
    """The walk of :func:`text_problem` that names the field (only run when there is one)."""
    if isinstance(value, float) and not math.isfinite(value):
        return path, "must be a finite number (NaN and Infinity are not accepted)"
    if isinstance(value, str):
        if "\x00" in value:
            return path, "text must not contain NUL characters"
        try:
            value.encode("utf-8")
        except UnicodeEncodeError:
            return path, "text must be valid Unicode (a lone surrogate was sent)"
        return None
    if isinstance(value, dict):
        for k, v in value.items():
            found = _first_problem(k, path) or _first_problem(v, f"{path}.{k}" if path else str(k))
            if found:
                return found
    elif isinstance(value, list):
        for i, v in enumerate(value):
            found = _first_problem(v, f"{path}[{i}]")
            if found:
                return found
    return None


class Strict(BaseModel):
    """Request bodies: unknown fields refused, strict types (``true`` and ``"12.3"`` are not
    numbers), instants and dates as ISO 8601 text (:data:`UtcInstant`, :data:`CalendarDate`)."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, str_strip_whitespace=True,
                              strict=True)

    @model_validator(mode="before")
    @classmethod
    def _storable_text(cls, data: Any) -> Any:
        found = text_problem(data)
        if found:  # the error handler names ctx["field"] (inside this model) as the field
            raise PydanticCustomError("storable", "{message}", {"field": found[0], "message": found[1]})
        return data


class Out(BaseModel):
    model_config = ConfigDict(from_attributes=True)


def _aware(value: datetime | None) -> datetime | None:
    if value is not None and value.tzinfo is None:
        raise ValueError("give the time zone: UTC instants end in 'Z' or '+00:00'")
    return value


class HealthOut(BaseModel):
    status: Literal["ok", "degraded"]
    version: str
    database: str
    database_ok: bool

