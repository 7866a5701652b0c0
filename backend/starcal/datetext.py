"""Why an ISO 8601 date or instant was refused, as a message code to nest (``type.date`` and
``type.datetime``'s ``reason``), not pydantic's English.

pydantic-core parses dates and datetimes with the ``speedate`` crate and reports its error text
in ``ctx["error"]``; :data:`REASON_CODES` maps each text that StarCal's inputs can meet (found by
trying inputs against pydantic 2.14 / pydantic-core 2.50: numbers and numeric strings are refused
before parsing, so the Unix-timestamp texts never occur) to a code. A text not in the table gives
no reason (the caller then answers ``type.date_format`` / ``type.datetime_format``).

In lax mode a datetime that fails to parse is parsed once more as a date, and pydantic reports
the date's error: ``2024-01-01T25:00:00Z`` says "unexpected extra characters" (the date part was
fine, the time followed). :func:`reason_of` then parses the text as a strict datetime to find the
time part's own reason ("hour value is outside expected range of 0-23").
"""

from __future__ import annotations

import json
from datetime import datetime
from typing import Any

from pydantic import TypeAdapter, ValidationError

from .messages import message_of

#: speedate's error texts → message code (the nested ``reason``)
REASON_CODES: dict[str, str] = {
    "input is too short": "datetime.too_short",
    "unexpected extra characters at the end of the input": "datetime.extra_characters",
    "invalid date separator, expected `-`": "datetime.date_separator",
    "invalid datetime separator, expected `T`, `t`, `_` or space": "datetime.date_time_separator",
    "invalid time separator, expected `:`": "datetime.time_separator",
    "invalid character in year": "datetime.year_character",
    "invalid character in month": "datetime.month_character",
    "invalid character in day": "datetime.day_character",
    "invalid character in hour": "datetime.hour_character",
    "invalid character in minute": "datetime.minute_character",
    "invalid character in second": "datetime.second_character",
    "second fraction digits missing after `.`": "datetime.fraction_missing",
    "invalid timezone sign": "datetime.offset_sign",
    "invalid timezone hour": "datetime.offset_hour",
    "invalid timezone minute": "datetime.offset_minute",
    "timezone minute value is outside expected range of 0-59": "datetime.offset_minute_range",
    "timezone offset must be less than 24 hours": "datetime.offset_range",
    "month value is outside expected range of 1-12": "datetime.month_range",
    "day value is outside expected range": "datetime.day_range",
    "hour value is outside expected range of 0-23": "datetime.hour_range",
    "minute value is outside expected range of 0-59": "datetime.minute_range",
    "second value is outside expected range of 0-59": "datetime.second_range",
    "year 0 is out of range": "datetime.year_zero",
}

_EXTRA = "unexpected extra characters at the end of the input"
_STRICT_DATETIME: TypeAdapter[datetime] = TypeAdapter(datetime)


def _datetime_error(text: str) -> str | None:
    """speedate's reason for refusing ``text`` as a datetime (strict: no fallback to a date)."""
    try:
        _STRICT_DATETIME.validate_json(json.dumps(text), strict=True)
    except ValidationError as exc:
        errors = exc.errors(include_url=False)
        return str((errors[0].get("ctx") or {}).get("error", "")) if errors else None
    return None


def reason_of(kind: str, error: Any, text: Any) -> dict[str, Any] | None:
    """The nested reason (``{"code", "params"}``) of a pydantic date/datetime error of type
    ``kind`` with ``ctx["error"]`` ``error`` on input ``text``; None when speedate's text is
    not one of :data:`REASON_CODES`."""
    why = str(error or "")
    if kind == "datetime_from_date_parsing" and why == _EXTRA and isinstance(text, str):
        why = _datetime_error(text) or why  # the date part parsed: the time part's own reason
    code = REASON_CODES.get(why)
    return message_of(code) if code else None
