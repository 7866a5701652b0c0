"""Reductions: pure functions from an exchange :class:`~starcal.exchange.Document` to a report.

``reduce_document`` is the one entry point the CLI (``starcal reduce``) and the API
(``POST /api/v1/reductions``) share, so both give the same report for the same input.
"""

from __future__ import annotations

from typing import Any

from .. import methods
from ..errors import InputError
from ..exchange import Document, parse_document, wants_skip_bad
from .common import ReductionContext


def reduce_document(doc: Document | dict[str, Any],
                    context: ReductionContext | None = None) -> dict[str, Any]:
    """Reduce one exchange document with its method's reducer (the registry,
    :mod:`starcal.methods`, as the API does); :class:`InputError` names what is wrong."""
    if not isinstance(doc, Document):
        doc = parse_document(doc, skip_bad=wants_skip_bad(doc))
    spec = methods.get(doc.method)
    if spec is None:
        raise InputError.of("reductions.unknown_method", "method", method=doc.method)
    return spec.reduce(doc, context or ReductionContext())


__all__ = ["ReductionContext", "reduce_document"]
