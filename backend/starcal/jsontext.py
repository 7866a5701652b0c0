"""JSON text read strictly: a key given twice in one object is refused (not last-wins),
and so is an integer too long to be a reading (Python refuses to convert ints over 4,300
digits, and no measurement needs more than :data:`MAX_INT_DIGITS`).

Both errors name the key when it can be told from the text. NaN / Infinity literals are
the caller's choice (``parse_constant``): the exchange format reads them as numbers so that
validation refuses them by field name; the API refuses them outright.
"""

from __future__ import annotations

import json
import re
from collections.abc import Callable
from typing import Any

from .errors import InputError
from .messages import message_of

MAX_INT_DIGITS = 30


class _Duplicate(Exception):
    pass


class _LongInt(Exception):
    pass


def _pairs(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out = dict(pairs)
    if len(out) != len(pairs):
        seen: set[str] = set()
        for key, _ in pairs:
            if key in seen:
                raise _Duplicate(key)
            seen.add(key)
    return out


def _int(text: str) -> int:
    if len(text) > MAX_INT_DIGITS + 1 and len(text.lstrip("-")) > MAX_INT_DIGITS:
        raise _LongInt
    return int(text)


def _key_of_long_int(text: str | bytes) -> str | None:
    raw = text.encode("utf-8", "replace") if isinstance(text, str) else text
    hit = re.search(rb'"([^"\\]{1,64})"\s*:\s*-?\d{%d,}' % (MAX_INT_DIGITS + 1), raw)
    return hit.group(1).decode("utf-8", "replace") if hit else None


def loads(text: str | bytes, parse_constant: Callable[[str], Any] | None = None) -> Any:
    """``json.loads`` that refuses duplicate keys and over-long integers (InputError, 422).

    ``json.JSONDecodeError`` (and whatever ``parse_constant`` raises) pass through."""
    try:
        return json.loads(text, object_pairs_hook=_pairs, parse_int=_int, parse_constant=parse_constant)
    except _Duplicate as exc:
        key = exc.args[0]
        raise InputError.of("request.duplicate_key", key, key=key) from None
    except _LongInt:
        raise InputError.of("request.long_integer",
                            _key_of_long_int(text),
                            max_int_digits=MAX_INT_DIGITS) from None


#: Python's json error messages (json.decoder, _json.c) by their start → message code
SYNTAX_CODES = (
    ("Expecting value", "json.expecting_value"),
    ("Expecting property name", "json.expecting_property_name"),
    ("Expecting ':'", "json.expecting_colon"),
    ("Expecting ','", "json.expecting_comma"),
    ("Unterminated string", "json.unterminated_string"),
    ("Invalid control character", "json.control_character"),
    ("Invalid \\", "json.invalid_escape"),
    ("Extra data", "json.extra_data"),
    ("Illegal trailing comma", "json.trailing_comma"),
)


def syntax_problem(msg: str) -> dict[str, Any]:
    """What a ``json.JSONDecodeError`` message says, as a message to nest (``{"code", "params"}``):
    ``"Expecting ',' delimiter"`` → ``json.expecting_comma``; anything else ``json.syntax``."""
    code = next((c for start, c in SYNTAX_CODES if msg.startswith(start)), "json.syntax")
    return message_of(code)
