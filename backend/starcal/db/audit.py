"""The audit trail: who wrote what, when, with before/after snapshots; generic audited writes.

``actor`` is any :class:`Actor` (``user_id``, ``username`` and ``api_key_id``, as
``starcal.api.deps.Principal`` has) or None for the system itself. Functions never commit.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from datetime import date, datetime
from typing import Any, Protocol, TypeVar

from sqlalchemy import select
from sqlalchemy.orm import Session

from . import models as m
from .base import Base, utcnow

#: a mapped row (any of :mod:`starcal.db.models`)
Row = TypeVar("Row", bound=Base)


class Actor(Protocol):
    """Who writes: an account (None: a command line tool), possibly through a station key."""

    @property
    def user_id(self) -> int | None: ...

    @property
    def username(self) -> str: ...

    @property
    def api_key_id(self) -> int | None: ...


def snapshot(obj: Any, exclude: Iterable[str] = ("password_hash", "key_hash", "content")) -> dict:
    """The row's columns as JSON-ready values (for the audit log's before/after)."""
    out: dict[str, Any] = {}
    skip = set(exclude)
    for col in obj.__table__.columns:
        if col.key in skip:
            continue
        v = getattr(obj, col.key)
        if isinstance(v, datetime | date):
            v = v.isoformat()
        elif isinstance(v, float) and not math.isfinite(v):
            v = None
        out[col.key] = v
    return out


def audit(db: Session, actor: Actor | None, action: str, obj: Any, before: dict | None = None,
          after: dict | None = None) -> m.AuditEntry:
    """Record one write: who (user, key), what (action, table, id), when, before/after."""
    db.flush()
    entry = m.AuditEntry(
        at=utcnow(),
        user_id=getattr(actor, "user_id", None),
        username=getattr(actor, "username", "") or "system",
        api_key_id=getattr(actor, "api_key_id", None),
        action=action,
        entity=obj.__tablename__,
        entity_id=getattr(obj, "id", None),
        before=before,
        after=after if after is not None else (snapshot(obj) if action != "delete" else None),
    )
    db.add(entry)
    return entry


def list_audit(db: Session, entity: str | None = None, entity_id: int | None = None,
               limit: int = 200, offset: int = 0) -> Sequence[m.AuditEntry]:
    q = select(m.AuditEntry).order_by(m.AuditEntry.id.desc())
    if entity:
        q = q.where(m.AuditEntry.entity == entity)
    if entity_id is not None:
        q = q.where(m.AuditEntry.entity_id == entity_id)
    return db.scalars(q.limit(limit).offset(offset)).all()


# --- generic create / update with audit -------------------------------------------------


def create(db: Session, actor: Actor | None, obj: Row) -> Row:
    db.add(obj)
    audit(db, actor, "create", obj)
    return obj


def update(db: Session, actor: Actor | None, obj: Row, changes: dict[str, Any],
           action: str = "update") -> Row:
    before = snapshot(obj)
    for key, value in changes.items():
        setattr(obj, key, value)
    db.flush()
    audit(db, actor, action, obj, before)
    return obj


def delete(db: Session, actor: Actor | None, obj: Row) -> m.AuditEntry:
    """Audit the deletion of ``obj`` (before: its columns) before the caller deletes it."""
    return audit(db, actor, "delete", obj, before=snapshot(obj))


def session_trail(db: Session, session_id: int) -> Sequence[m.AuditEntry]:
    """Audit entries of a session, its sightings and its reductions, oldest first."""
    from sqlalchemy import and_, or_

    A = m.AuditEntry
    sighting_ids = select(m.Sighting.id).where(m.Sighting.session_id == session_id)
    reduction_ids = select(m.Reduction.id).where(m.Reduction.session_id == session_id)
    return db.scalars(select(A).where(or_(
        and_(A.entity == "sessions", A.entity_id == session_id),
        and_(A.entity == "sightings", A.entity_id.in_(sighting_ids)),
        and_(A.entity == "reductions", A.entity_id.in_(reduction_ids)),
    )).order_by(A.at, A.id)).all()
