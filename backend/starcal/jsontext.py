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
        raise InputError(f"the key {key!r} is given twice in one JSON object: send each field "
                         "once", key) from None
    except _LongInt:
        raise InputError(f"a number has more than {MAX_INT_DIGITS} digits: send readings as "
                         "ordinary numbers", _key_of_long_int(text)) from None
