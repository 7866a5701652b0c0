"""Stored reduction versions of sessions: the next version, storing one (audited), listing."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from sqlalchemy import and_, func, select
from sqlalchemy.orm import Session

from . import models as m
from .audit import audit
from .base import utcnow
from .sessions import HistoryFilter


def list_reductions(db: Session, flt: HistoryFilter, latest_only: bool = False, limit: int = 100,
                    offset: int = 0) -> Sequence[tuple[m.Reduction, m.ObservationSession]]:
    """Stored reductions with their sessions, newest first (``latest_only``: one per session)."""
    r, s = m.Reduction, m.ObservationSession
    q = flt.apply(select(r, s).join(s, r.session_id == s.id))
    if latest_only:
        newest = select(r.session_id, func.max(r.version).label("v")).group_by(r.session_id).subquery()
        q = q.join(newest, and_(newest.c.session_id == r.session_id, newest.c.v == r.version))
    q = q.order_by(func.coalesce(s.started_at, s.created_at).desc(), r.id.desc())
    return [tuple(row) for row in db.execute(q.limit(limit).offset(offset)).unique().all()]



def next_reduction_version(db: Session, session_id: int) -> int:
    v = db.scalar(select(func.max(m.Reduction.version)).where(m.Reduction.session_id == session_id))
    return int(v or 0) + 1


def store_reduction(db: Session, actor: Any, session: m.ObservationSession, options: dict,
                    report: dict, sighting_ids: list[int]) -> m.Reduction:
    row = m.Reduction(
        session_id=session.id, version=next_reduction_version(db, session.id),
        method=session.method, options=options, provenance=report.get("provenance", {}),
        report=report, sighting_ids=sighting_ids,
        created_by_id=getattr(actor, "user_id", None), created_at=utcnow(),
    )
    db.add(row)
    db.flush()
    audit(db, actor, "create", row, after={"session_id": row.session_id, "version": row.version,
                                           "options": options, "sighting_ids": sighting_ids})
    return row


def session_reductions(db: Session, session_id: int) -> Sequence[m.Reduction]:
    return db.scalars(select(m.Reduction).where(m.Reduction.session_id == session_id)
                      .order_by(m.Reduction.version)).all()

