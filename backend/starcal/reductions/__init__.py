"""Reductions: pure functions from an exchange :class:`~starcal.exchange.Document` to a report.

``reduce_document`` is the one entry point the CLI (``starcal reduce``) and the API
(``POST /api/v1/reductions``) share, so both give the same report for the same input.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from ..errors import InputError
from ..exchange import Document, parse_document, wants_skip_bad
from .common import ReductionContext

Reducer = Callable[[Document, ReductionContext], dict[str, Any]]


def _reducers() -> dict[str, Reducer]:
    from . import arc_length, equal_altitude, time_angle

    return {
        "arc_length": arc_length.reduce,
        "time_angle": time_angle.reduce,
        "equal_altitude": equal_altitude.reduce,
    }


def reduce_document(doc: Document | dict, context: ReductionContext | None = None) -> dict:
    """Reduce one exchange document; :class:`InputError` names what is wrong."""
    if not isinstance(doc, Document):
        doc = parse_document(doc, skip_bad=wants_skip_bad(doc))
    reducer = _reducers().get(doc.method)
    if reducer is None:
        raise InputError.of("reductions.unknown_method", "method", method=doc.method)
    return reducer(doc, context or ReductionContext())


__all__ = ["ReductionContext", "reduce_document"]
