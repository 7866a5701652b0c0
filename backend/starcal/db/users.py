"""Accounts and station keys: look-ups and the writes that create or revoke them (audited).

Conventions of every ``starcal.db`` resource module: functions take an open
:class:`~sqlalchemy.orm.Session` and never commit (the caller commits once per request, so
nothing is half stored); writes call :func:`~starcal.db.audit.audit`. ``actor`` is any
object with ``user_id``, ``username`` and ``api_key_id`` (``starcal.api.deps.Principal``)
or None for the system itself.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from . import models as m
from .audit import audit, snapshot
from .base import utcnow
from .security import hash_password, new_api_key


def get_user(db: Session, user_id: int) -> m.User | None:
    return db.get(m.User, user_id)


def list_users(db: Session) -> Sequence[m.User]:
    return db.scalars(select(m.User).order_by(m.User.id)).all()


def get_user_by_name(db: Session, username: str) -> m.User | None:
    return db.scalar(select(m.User).where(m.User.username == username))


def create_user(db: Session, actor: Any, username: str, password: str, role: str,
                full_name: str = "") -> m.User:
    user = m.User(username=username, password_hash=hash_password(password), role=role,
                  full_name=full_name, active=True, created_at=utcnow())
    db.add(user)
    audit(db, actor, "create", user)
    return user


def create_api_key(db: Session, actor: Any, user: m.User, name: str,
                   scope: str = "ingest") -> tuple[m.ApiKey, str]:
    """A new station key acting as ``user`` with ``scope``; returns (row, the key shown once)."""
    key, prefix, digest = new_api_key()
    row = m.ApiKey(name=name, prefix=prefix, key_hash=digest, user_id=user.id, scope=scope,
                   created_by_id=getattr(actor, "user_id", None), created_at=utcnow())
    db.add(row)
    audit(db, actor, "create", row)
    return row, key


def api_key_by_prefix(db: Session, prefix: str) -> m.ApiKey | None:
    return db.scalar(select(m.ApiKey).where(m.ApiKey.prefix == prefix))


def revoke_api_key(db: Session, actor: Any, row: m.ApiKey) -> m.ApiKey:
    before = snapshot(row)
    if row.revoked_at is None:
        row.revoked_at = utcnow()
    audit(db, actor, "revoke", row, before)
    return row



def get_api_key(db: Session, key_id: int) -> m.ApiKey | None:
    return db.get(m.ApiKey, key_id)


def list_api_keys(db: Session, created_by_id: int | None = None) -> Sequence[m.ApiKey]:
    """Every station key (``created_by_id``: only those that user created), oldest first."""
    q = select(m.ApiKey).order_by(m.ApiKey.id)
    if created_by_id is not None:
        q = q.where(m.ApiKey.created_by_id == created_by_id)
    return db.scalars(q).all()
