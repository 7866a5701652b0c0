"""Account rules the API and the CLI share: token revocation, the last admin, sign-in audit.

Like every ``starcal.db`` resource module, functions take an open session and never commit.
"""

from __future__ import annotations

import re
from typing import Any

from sqlalchemy import func, select
from sqlalchemy.orm import Session

from ..errors import InputError
from . import models as m
from .audit import audit, snapshot
from .base import utcnow
from .security import MIN_PASSWORD_LENGTH, hash_password

#: changes of a user that end every token issued before them
REVOKING_FIELDS = ("password_hash", "role", "active")


class LastAdminError(InputError):
    """The change would leave no active admin (the API answers 409, the CLI exits 2)."""


def revoke_tokens(user: m.User) -> None:
    """Every bearer token issued to ``user`` so far stops working (tokens carry the number)."""
    user.token_generation = (user.token_generation or 0) + 1


def active_admins(db: Session) -> int:
    return db.scalar(select(func.count()).select_from(m.User).where(
        m.User.role == "admin", m.User.active.is_(True))) or 0


def check_last_admin(db: Session, user: m.User, changes: dict[str, Any]) -> None:
    """Refuse demoting or deactivating the only active admin."""
    if user.role != "admin" or not user.active:
        return
    demoted = changes.get("role", "admin") != "admin"
    deactivated = changes.get("active", True) is False
    if (demoted or deactivated) and active_admins(db) <= 1:
        field = "role" if demoted else "active"
        raise LastAdminError(f"{user.username!r} is the last active admin: make another admin "
                             "first", field)


def update_user(db: Session, actor: Any, user: m.User, changes: dict[str, Any]) -> m.User:
    """Apply ``changes`` (``password`` is hashed); a password, role or activity change
    revokes the user's tokens; the last active admin stays an active admin."""
    changes = dict(changes)
    if "password" in changes:
        changes["password_hash"] = hash_password(changes.pop("password"))
    check_last_admin(db, user, changes)
    before = snapshot(user)
    revoking = any(k in changes and (k == "password_hash" or changes[k] != getattr(user, k))
                   for k in REVOKING_FIELDS)
    for key, value in changes.items():
        setattr(user, key, value)
    if revoking:
        revoke_tokens(user)
    db.flush()
    audit(db, actor, "update", user, before)
    return user


def sign_out(db: Session, actor: Any, user: m.User) -> None:
    before = snapshot(user)
    revoke_tokens(user)
    db.flush()
    audit(db, actor, "logout", user, before)


def audit_sign_in(db: Session, user_id: int | None, username: str, ok: bool, client: str | None,
                  reason: str = "") -> m.AuditEntry:
    """One audit row per sign-in attempt (success or failure), with the client address;
    ``user_id`` is None for a name no account has."""
    entry = m.AuditEntry(
        at=utcnow(), user_id=user_id, username=username[:64], api_key_id=None,
        action="login" if ok else "login_failed", entity="users", entity_id=user_id, before=None,
        after={"username": username[:200], "client": client, **({"reason": reason} if reason else {})},
    )
    db.add(entry)
    return entry


USERNAME_PATTERN = re.compile(r"[A-Za-z0-9_.@-]{1,64}")


def check_new_credentials(username: str | None, password: str | None) -> None:
    """The rules the API's schemas state, for callers without them (the CLI)."""
    if username is not None and not USERNAME_PATTERN.fullmatch(username):
        raise InputError("1 to 64 letters, digits or . _ @ -", "username")
    if password is not None and not MIN_PASSWORD_LENGTH <= len(password) <= 200:
        raise InputError(f"a password has {MIN_PASSWORD_LENGTH} to 200 characters", "password")
