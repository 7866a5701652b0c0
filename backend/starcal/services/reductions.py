"""Stateless reductions (an exchange document in, a report out: ``starcal reduce``'s) and the
listing of stored reduction versions."""

from __future__ import annotations

from typing import Any

from sqlalchemy.orm import Session

from ..db import reductions as store
from ..db.sessions import HistoryFilter
from ..exchange import parse_document, wants_skip_bad
from ..schemas import ReductionHistoryItem
from . import pointing_models
from .context import end_lookups, reduction_context, run_reduction


def prepare(state: Any, db: Session, data: Any) -> tuple[Any, Any, Any]:
    """The look-ups of a stateless reduction (stored model, catalog, EOP), their transaction
    ended: (document, context, stored model or None). The reduction itself is :func:`compute`."""
    stored_model = pointing_models.apply_to_document(db, data)
    doc = parse_document(data, skip_bad=wants_skip_bad(data))
    ctx = reduction_context(state, db, None)
    model_info = pointing_models.provenance(stored_model) if stored_model is not None else None
    end_lookups(db)
    return doc, ctx, model_info


def compute(doc: Any, ctx: Any, model_info: dict | None) -> dict:
    """Reduce; the report names the stored model used (no database access here)."""
    report = run_reduction(doc, ctx)
    if model_info is not None:
        pointing_models.record_info(report, model_info)
    return report


def reduce(state: Any, db: Session, data: Any) -> dict:
    """Reduce an exchange document; nothing is stored. The report equals ``starcal reduce``'s."""
    doc, ctx, model_info = prepare(state, db, data)
    return compute(doc, ctx, model_info)


def history(db: Session, flt: HistoryFilter, latest_only: bool, limit: int,
            offset: int) -> list[ReductionHistoryItem]:
    """Stored reductions, newest first, filtered through their sessions."""
    out = []
    for red, s in store.list_reductions(db, flt, latest_only, limit, offset):
        base = {c.key: getattr(red, c.key) for c in red.__table__.columns}
        out.append(ReductionHistoryItem(
            **base, session_title=s.title, session_status=s.status, observer_id=s.observer_id,
            instrument_id=s.instrument_id, site_id=s.site_id, campaign_id=s.campaign_id,
            started_at=s.started_at))
    return out
