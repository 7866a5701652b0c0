"""``options.skip_bad_sightings``: reduce the valid sightings, list the ones left out.

Without the option any bad sighting fails the whole reduction (nothing is reduced from
half-valid input). With it, sightings that the parse refused (``doc.skipped``) or that
:func:`~.common.prepare` refuses (unknown star, below 5°, no UTC where one is needed) are
left out and listed in the report's ``skipped``; a problem that is not one sighting's
(the site, the options) still fails.
"""

from __future__ import annotations

from ..errors import InputError
from ..exchange import Document
from .common import Readings, ReductionContext, prepare


def _sighting_of(field: str | None) -> tuple[int, str] | None:
    """(k, the rest of the field) of a field ``sightings[k]...``; None for any other field."""
    if not field or not field.startswith("sightings[") or "]" not in field:
        return None
    end = field.index("]")
    return int(field[len("sightings["):end]), field[end + 1:]


def renumber(exc: InputError, doc: Document) -> InputError:
    """Problems named by the position in the submitted document (after a lenient parse)."""
    for p in exc.problems:
        hit = _sighting_of(p.field)
        if hit is not None:
            p.field = f"sightings[{doc.source_index(hit[0])}]{hit[1]}"
    return exc


def prepare_skipping(
    doc: Document, ctx: ReductionContext, *, need_utc: bool
) -> tuple[Document, Readings, list[dict]]:
    """(document actually reduced, its readings, skipped sightings)."""
    skipped = doc.skipped
    try:
        return doc, prepare(doc, ctx, need_utc=need_utc), skipped
    except InputError as exc:
        hits = [(_sighting_of(p.field), p.message) for p in exc.problems]
        if not doc.options.get("skip_bad_sightings") or any(hit is None for hit, _ in hits):
            raise renumber(exc, doc) from None
        per_sighting = [(hit[0], hit[1], message) for hit, message in hits if hit is not None]
    kept = doc.model_copy(deep=True)
    for k in {k for k, _rest, _message in per_sighting}:
        kept.sightings[k].excluded = True
        kept.sightings[k].exclusion_reason = "skipped: " + "; ".join(
            message for j, _rest, message in per_sighting if j == k)
    skipped = skipped + [
        {"sighting": doc.source_index(k), "field": f"sightings[{doc.source_index(k)}]{rest}",
         "message": message}
        for k, rest, message in per_sighting
    ]
    try:
        readings = prepare(kept, ctx, need_utc=need_utc)
    except InputError as exc:
        raise renumber(exc, kept) from None
    return kept, readings, sorted(skipped, key=lambda s: s["sighting"])
