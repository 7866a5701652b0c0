"""Accounts: sign-in (OAuth2 password → bearer JWT), users (admin) and station keys."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Depends, Request, Response
from fastapi.security import OAuth2PasswordRequestForm
from sqlalchemy import select

from ...db import accounts, repo
from ...db import models as m
from ...db.security import verify_password
from ..deps import Admin, AppSettings, CurrentUser, DbSession, Supervisor, commit
from ..errors import ERROR_RESPONSES, ApiError, ErrorBody, conflict, forbidden, not_found
from ..login import Attempt
from ..schemas import (
    ApiKeyCreate,
    ApiKeyCreated,
    ApiKeyOut,
    PasswordChange,
    PathId,
    TokenOut,
    UserCreate,
    UserOut,
    UserPatch,
)
from ..security import make_token

router = APIRouter(prefix="/api/v1", tags=["accounts"], responses=ERROR_RESPONSES)


@router.post("/auth/token", response_model=TokenOut,
             responses={429: {"model": ErrorBody, "description": "Too many failed sign-ins"}})
async def token(request: Request, form: Annotated[OAuth2PasswordRequestForm, Depends()],
                db: DbSession, settings: AppSettings) -> TokenOut:
    """Sign in with username and password (form fields); answers a bearer token.

    Repeated failures back off per username and per client (429 with Retry-After)."""
    client = request.client.host if request.client else None
    user = await request.app.state.sign_in.attempt(db, Attempt(form.username, form.password, client))
    key = request.app.state.secret_key
    return TokenOut(access_token=make_token(key, user.id, user.username, settings.token_ttl_s,
                                            user.token_generation),
                    expires_in_s=settings.token_ttl_s)


@router.post("/auth/logout", status_code=204)
def logout(who: CurrentUser, db: DbSession) -> Response:
    """End every bearer token of your account (on every device)."""
    if who.via_key:
        raise forbidden("a station key does not sign out: a supervisor revokes it")
    accounts.sign_out(db, who, db.get(m.User, who.user_id))
    commit(db)
    return Response(status_code=204)


@router.get("/auth/me", response_model=UserOut)
def me(who: CurrentUser, db: DbSession) -> m.User:
    return db.get(m.User, who.user_id)


@router.post("/auth/password", status_code=204)
def change_password(body: PasswordChange, who: CurrentUser, db: DbSession) -> Response:
    """Change your own password (the current one is required); every earlier token ends."""
    if who.via_key:
        raise forbidden("station keys cannot change passwords")
    user = db.get(m.User, who.user_id)
    if not verify_password(user.password_hash, body.current_password):
        raise ApiError(422, "the current password is wrong", "current_password")
    if body.new_password == body.current_password:
        raise ApiError(422, "choose a password different from the current one", "new_password")
    accounts.update_user(db, who, user, {"password": body.new_password})
    commit(db)
    return Response(status_code=204)


@router.get("/users", response_model=list[UserOut])
def list_users(who: Supervisor, db: DbSession) -> list[m.User]:
    return list(db.scalars(select(m.User).order_by(m.User.id)))


@router.post("/users", response_model=UserOut, status_code=201)
def create_user(body: UserCreate, who: Admin, db: DbSession) -> m.User:
    if who.via_key:
        raise forbidden("station keys cannot manage accounts")
    if repo.get_user_by_name(db, body.username) is not None:
        raise conflict(f"user {body.username!r} exists", "username")
    user = repo.create_user(db, who, body.username, body.password, body.role, body.full_name)
    commit(db)
    return user


@router.patch("/users/{user_id}", response_model=UserOut)
def patch_user(user_id: PathId, body: UserPatch, who: Admin, db: DbSession) -> m.User:
    if who.via_key:
        raise forbidden("station keys cannot manage accounts")
    user = db.get(m.User, user_id)
    if user is None:
        raise not_found("user", user_id)
    changes = body.model_dump(exclude_unset=True, exclude_none=True)
    try:
        accounts.update_user(db, who, user, changes)
    except accounts.LastAdminError as exc:
        raise ApiError(409, exc.problems[0].message, exc.problems[0].field) from None
    commit(db)
    return user


@router.get("/api-keys", response_model=list[ApiKeyOut])
def list_keys(who: Supervisor, db: DbSession) -> list[m.ApiKey]:
    q = select(m.ApiKey).order_by(m.ApiKey.id)
    if not who.at_least("admin"):
        q = q.where(m.ApiKey.created_by_id == who.user_id)
    return list(db.scalars(q))


@router.post("/api-keys", response_model=ApiKeyCreated, status_code=201)
def create_key(body: ApiKeyCreate, who: Supervisor, db: DbSession) -> ApiKeyCreated:
    """A station key acting as ``user_id`` (default: you). The key is in this answer only."""
    if who.via_key:
        raise forbidden("station keys cannot create keys")
    user = db.get(m.User, body.user_id or who.user_id)
    if user is None:
        raise not_found("user", body.user_id, "user_id")
    if user.id != who.user_id and not who.at_least("admin"):
        raise forbidden("only an admin may create a key for another account; create it for "
                        "yourself (leave out user_id) or ask an admin")
    row, key = repo.create_api_key(db, who, user, body.name, body.scope)
    commit(db)
    return ApiKeyCreated(**ApiKeyOut.model_validate(row).model_dump(), key=key)


@router.delete("/api-keys/{key_id}", response_model=ApiKeyOut)
def revoke_key(key_id: PathId, who: Supervisor, db: DbSession) -> m.ApiKey:
    """Revoke a station key (it stops working at once; the row stays for the audit trail)."""
    row = db.get(m.ApiKey, key_id)
    if row is None:
        raise not_found("station key", key_id)
    if not who.at_least("admin") and row.created_by_id != who.user_id:
        raise forbidden("only the supervisor who created a key (or an admin) may revoke it")
    repo.revoke_api_key(db, who, row)
    commit(db)
    return row
