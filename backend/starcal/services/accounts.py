"""Accounts and station keys: who may create, change or revoke which."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from sqlalchemy.orm import Session

from ..db import accounts, users
from ..db import models as m
from ..db.security import verify_password
from .common import commit
from .errors import ApiError, conflict, forbidden, not_found


def me(db: Session, who: Any) -> m.User:
    return users.get_user(db, who.user_id)


def sign_out(db: Session, who: Any) -> None:
    """End every bearer token of the caller's account (on every device)."""
    if who.via_key:
        raise forbidden("a station key does not sign out: a supervisor revokes it")
    accounts.sign_out(db, who, users.get_user(db, who.user_id))
    commit(db)


def change_password(db: Session, who: Any, current: str, new: str) -> None:
    """Change the caller's own password (the current one is required); every earlier token ends."""
    if who.via_key:
        raise forbidden("station keys cannot change passwords")
    user = users.get_user(db, who.user_id)
    if not verify_password(user.password_hash, current):
        raise ApiError(422, "the current password is wrong", "current_password")
    if new == current:
        raise ApiError(422, "choose a password different from the current one", "new_password")
    accounts.update_user(db, who, user, {"password": new})
    commit(db)


def list_users(db: Session) -> Sequence[m.User]:
    return users.list_users(db)


def create_user(db: Session, who: Any, username: str, password: str, role: str, full_name: str) -> m.User:
    if who.via_key:
        raise forbidden("station keys cannot manage accounts")
    if users.get_user_by_name(db, username) is not None:
        raise conflict(f"user {username!r} exists", "username")
    user = users.create_user(db, who, username, password, role, full_name)
    commit(db)
    return user


def patch_user(db: Session, who: Any, user_id: int, changes: dict[str, Any]) -> m.User:
    if who.via_key:
        raise forbidden("station keys cannot manage accounts")
    user = users.get_user(db, user_id)
    if user is None:
        raise not_found("user", user_id)
    try:
        accounts.update_user(db, who, user, changes)
    except accounts.LastAdminError as exc:
        raise ApiError(409, exc.problems[0].message, exc.problems[0].field) from None
    commit(db)
    return user


def list_keys(db: Session, who: Any) -> Sequence[m.ApiKey]:
    """Every key for an admin; a supervisor's own keys."""
    return users.list_api_keys(db, None if who.at_least("admin") else who.user_id)


def create_key(db: Session, who: Any, user_id: int | None, name: str, scope: str) -> tuple[m.ApiKey, str]:
    """A station key acting as ``user_id`` (default: the caller); (row, the key shown once)."""
    if who.via_key:
        raise forbidden("station keys cannot create keys")
    user = users.get_user(db, user_id or who.user_id)
    if user is None:
        raise not_found("user", user_id, "user_id")
    if user.id != who.user_id and not who.at_least("admin"):
        raise forbidden("only an admin may create a key for another account; create it for "
                        "yourself (leave out user_id) or ask an admin")
    row, key = users.create_api_key(db, who, user, name, scope)
    commit(db)
    return row, key


def revoke_key(db: Session, who: Any, key_id: int) -> m.ApiKey:
    """Revoke a station key (it stops working at once; the row stays for the audit trail)."""
    row = users.get_api_key(db, key_id)
    if row is None:
        raise not_found("station key", key_id)
    if not who.at_least("admin") and row.created_by_id != who.user_id:
        raise forbidden("only the supervisor who created a key (or an admin) may revoke it")
    users.revoke_api_key(db, who, row)
    commit(db)
    return row
