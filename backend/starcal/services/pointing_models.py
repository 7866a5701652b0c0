"""Applying a pointing model stored per instrument by reference (``pointing_model_id``).

Shared by the routers that reduce or correct readings (sessions, reductions, pointing) and by
the pointing-models router itself; routers do not import each other, so this lives here.
"""

from __future__ import annotations

from typing import Any

from sqlalchemy.orm import Session

from ..db import models as m
from ..db.pointing_models import get_pointing_model
from ..ranges import MAX_ID
from .errors import ApiError

#: the option (reduce) and body field (correct) naming a stored model
OPTION = "pointing_model_id"


def resolve(db: Session, ident: Any, field: str, instrument_id: int | None = None) -> m.PointingModel:
    """The stored model ``ident`` (422 naming ``field`` when unknown, or when it belongs to an
    instrument other than ``instrument_id``; None: any instrument)."""
    if isinstance(ident, bool) or not isinstance(ident, int) or not 1 <= ident <= MAX_ID:
        raise ApiError(422, "give the id of a stored pointing model (a positive integer; "
                            "GET /api/v1/instruments/{id}/pointing-models lists them)", field)
    row = get_pointing_model(db, ident)
    if row is None:
        raise ApiError(422, f"no pointing model with id {ident}", field)
    if instrument_id is not None and row.instrument_id != instrument_id:
        raise ApiError(422, f"pointing model {ident} ({row.name!r}) belongs to instrument "
                            f"{row.instrument_id}, not to this session's instrument {instrument_id}: "
                            "use a model fitted for this instrument", field)
    return row


def provenance(row: m.PointingModel) -> dict[str, Any]:
    """What a report records of the stored model it used."""
    return {"id": row.id, "name": row.name, "instrument_id": row.instrument_id, "source": row.source,
            "created_at": row.created_at.isoformat(), "terms": dict(row.terms)}


def apply_to_options(db: Session, session: m.ObservationSession, given: dict[str, Any],
                     merged: dict[str, Any]) -> m.PointingModel | None:
    """Resolve ``pointing_model_id`` of a reduction's options into ``pointing_model`` terms.

    ``given``: the options sent for this version; ``merged``: the session's options with them
    (changed in place: ``pointing_model`` set to the stored terms; an id the session's options
    hold gives way to an inline ``pointing_model`` sent for this version).
    """
    field = f"options.{OPTION}"
    if given.get(OPTION) is not None and given.get("pointing_model") is not None:
        raise ApiError(422, "give pointing_model_id (a stored model) or pointing_model "
                            "({term: arcsec}), not both", field)
    if given.get("pointing_model") is not None and OPTION not in given:
        merged.pop(OPTION, None)
    if merged.get(OPTION) is None:
        merged.pop(OPTION, None)
        return None
    if session.method != "arc_length":
        raise ApiError(422, f"a stored pointing model is applied in arc-length reductions; this "
                            f"session's method is {session.method!r}", field)
    row = resolve(db, merged[OPTION], field, session.instrument_id)
    merged["pointing_model"] = dict(row.terms)
    return row


def apply_to_document(db: Session, data: Any) -> m.PointingModel | None:
    """``options.pointing_model_id`` of a stateless exchange document (``POST
    /api/v1/reductions``) resolved into ``options.pointing_model`` terms, in place; the
    document names no instrument, so any stored model may be used."""
    options = data.get("options") if isinstance(data, dict) else None
    if not isinstance(options, dict) or options.get(OPTION) is None:
        if isinstance(options, dict):
            options.pop(OPTION, None)
        return None
    field = f"options.{OPTION}"
    if options.get("pointing_model") is not None:
        raise ApiError(422, "give pointing_model_id (a stored model) or pointing_model "
                            "({term: arcsec}), not both", field)
    if data.get("method") != "arc_length":
        raise ApiError(422, f"a stored pointing model is applied in arc-length reductions; this "
                            f"document's method is {data.get('method')!r}", field)
    row = resolve(db, options.pop(OPTION), field)
    options["pointing_model"] = dict(row.terms)
    return row


def record_in_report(report: dict[str, Any], row: m.PointingModel) -> dict[str, Any]:
    """The report of a reduction made with a stored model says which one (id, name)."""
    return record_info(report, provenance(row))


def record_info(report: dict[str, Any], info: dict[str, Any]) -> dict[str, Any]:
    """:func:`record_in_report` with the model's :func:`provenance` read already."""
    if isinstance(report.get("pointing_model"), dict):
        report["pointing_model"]["stored_model"] = info
    if isinstance(report.get("options"), dict):
        report["options"][OPTION] = info["id"]
    if isinstance(report.get("provenance"), dict):
        report["provenance"]["pointing_model"] = info
    return report
