"""Dependencies every router uses: the database session, the caller, roles.

Usage in a router::

    from ..deps import DbSession, CurrentUser, require_role, Principal

    @router.post("/things")
    def create(body: ThingIn, db: DbSession, who: Principal = Depends(require_role("supervisor"))):
        ...
        db.commit()          # one commit per request: nothing is half stored

- :data:`DbSession`: a SQLAlchemy session for this request; rolled back unless the route
  commits (use :func:`commit` to map a constraint violation to 409).
- :data:`CurrentUser`: the signed-in :class:`Principal` (bearer JWT from
  ``POST /api/v1/auth/token`` or a station key in ``X-API-Key``); 401 without credentials.
- :func:`require_role` (``"observer"`` < ``"supervisor"`` < ``"admin"``): 403 below it.
- :data:`AppSettings`: the :class:`~starcal.config.Settings` the app was built with.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass
from datetime import timedelta
from typing import Annotated

from fastapi import Depends, Request
from fastapi.security import APIKeyHeader, OAuth2PasswordBearer
from sqlalchemy.orm import Session

from ..config import Settings
from ..db import models as m
from ..db import users
from ..db.base import utcnow
from ..db.security import hash_api_key, same_hash, split_api_key
from .errors import forbidden, unauthorized
from .scopes import refusal
from .security import read_token

ROLE_RANK = {"observer": 1, "supervisor": 2, "admin": 3}


@dataclass(frozen=True)
class Principal:
    """Who is calling: an account, possibly through one of its station keys."""

    user_id: int
    username: str
    role: str
    api_key_id: int | None = None
    #: a station key's scope (:mod:`starcal.api.scopes`); None for a signed-in person
    scope: str | None = None

    def at_least(self, role: str) -> bool:
        return ROLE_RANK.get(self.role, 0) >= ROLE_RANK[role]

    @property
    def via_key(self) -> bool:
        return self.api_key_id is not None

    @property
    def own_work_only(self) -> bool:
        """True for an ``ingest`` station key: it writes its own account's sessions only."""
        return self.scope == "ingest"


def get_settings(request: Request) -> Settings:
    return request.app.state.settings


def get_db(request: Request) -> Iterator[Session]:
    with request.app.state.database.sessionmaker() as session:
        try:
            yield session
        finally:
            session.rollback()


DbSession = Annotated[Session, Depends(get_db)]
AppSettings = Annotated[Settings, Depends(get_settings)]

oauth2_scheme = OAuth2PasswordBearer(tokenUrl="/api/v1/auth/token", auto_error=False)
api_key_scheme = APIKeyHeader(name="X-API-Key", auto_error=False,
                              description="Station key (shown once when created)")


def _end_lookup(db: Session) -> None:
    """SQLite: end the credential lookup's transaction, so the writer queue is not held while
    the body is parsed and validated (PostgreSQL needs no such care)."""
    if db.get_bind().dialect.name == "sqlite":
        db.rollback()


def current_principal(
    request: Request,
    db: DbSession,
    token: Annotated[str | None, Depends(oauth2_scheme)] = None,
    api_key: Annotated[str | None, Depends(api_key_scheme)] = None,
) -> Principal:
    """The caller, from a bearer token or a station key; 401 otherwise."""
    if api_key:
        prefix = split_api_key(api_key.strip())
        row = users.api_key_by_prefix(db, prefix) if prefix else None
        if row is None or row.revoked_at is not None or not same_hash(row.key_hash, hash_api_key(
                api_key.strip())):
            raise unauthorized("station key unknown or revoked: ask a supervisor for a new one")
        if not row.user.active:
            raise unauthorized("the account of this station key is disabled")
        why = refusal(row.scope, request.method, request.url.path)
        if why:
            raise forbidden(why)
        now = utcnow()
        if row.last_used_at is None or now - row.last_used_at > timedelta(minutes=5):
            row.last_used_at = now
            db.commit()
        who = Principal(row.user.id, row.user.username, row.user.role, row.id, row.scope)
        _end_lookup(db)
        return who
    if token:
        claims = read_token(request.app.state.secret_key, token)
        user = db.get(m.User, claims[0]) if claims is not None else None
        if user is None or not user.active or user.token_generation != claims[1]:
            raise unauthorized("token invalid, expired or signed out: sign in again")
        who = Principal(user.id, user.username, user.role)
        _end_lookup(db)
        return who
    raise unauthorized()


CurrentUser = Annotated[Principal, Depends(current_principal)]


def require_role(role: str) -> Callable[..., Principal]:
    """A dependency admitting callers whose role is at least ``role`` (403 otherwise)."""
    if role not in ROLE_RANK:
        raise ValueError(f"unknown role {role!r}")

    def dependency(who: CurrentUser) -> Principal:
        if not who.at_least(role):
            raise forbidden(f"this needs the {role} role; you are signed in as {who.role}")
        return who

    dependency.__name__ = f"require_{role}"
    return dependency


Supervisor = Annotated[Principal, Depends(require_role("supervisor"))]
Admin = Annotated[Principal, Depends(require_role("admin"))]


def commit(db: Session) -> None:
    """Commit the request's one transaction (IntegrityError → 409 by the app's handler)."""
    db.commit()
