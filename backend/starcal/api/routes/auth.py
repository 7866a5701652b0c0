"""Accounts: sign-in (OAuth2 password → bearer JWT), users (admin) and station keys."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Depends, Request, Response
from fastapi.security import OAuth2PasswordRequestForm

from ...db import models as m
from ...schemas import (
    ApiKeyCreate,
    ApiKeyCreated,
    ApiKeyOut,
    PasswordChange,
    TokenOut,
    UserCreate,
    UserOut,
    UserPatch,
)
from ...services import accounts as service
from ..deps import Admin, AppSettings, CurrentUser, DbSession, Supervisor
from ..errors import ERROR_RESPONSES, ErrorBody
from ..login import Attempt
from ..params import PathId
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


@router.post("/auth/logout", status_code=204, response_model=None,
             responses={204: {"description": "Signed out"}})
def logout(who: CurrentUser, db: DbSession) -> Response:
    """End every bearer token of your account (on every device)."""
    service.sign_out(db, who)
    return Response(status_code=204)


@router.get("/auth/me", response_model=UserOut)
def me(who: CurrentUser, db: DbSession) -> m.User:
    return service.me(db, who)


@router.post("/auth/password", status_code=204, response_model=None,
             responses={204: {"description": "Password changed"}})
def change_password(body: PasswordChange, who: CurrentUser, db: DbSession) -> Response:
    """Change your own password (the current one is required); every earlier token ends."""
    service.change_password(db, who, body.current_password, body.new_password)
    return Response(status_code=204)


@router.get("/users", response_model=list[UserOut])
def list_users(who: Supervisor, db: DbSession) -> list[m.User]:
    return list(service.list_users(db))


@router.post("/users", response_model=UserOut, status_code=201)
def create_user(body: UserCreate, who: Admin, db: DbSession) -> m.User:
    return service.create_user(db, who, body.username, body.password, body.role, body.full_name)


@router.patch("/users/{user_id}", response_model=UserOut)
def patch_user(user_id: PathId, body: UserPatch, who: Admin, db: DbSession) -> m.User:
    return service.patch_user(db, who, user_id, body.model_dump(exclude_unset=True, exclude_none=True))


@router.get("/api-keys", response_model=list[ApiKeyOut])
def list_keys(who: Supervisor, db: DbSession) -> list[m.ApiKey]:
    return list(service.list_keys(db, who))


@router.post("/api-keys", response_model=ApiKeyCreated, status_code=201)
def create_key(body: ApiKeyCreate, who: Supervisor, db: DbSession) -> ApiKeyCreated:
    """A station key acting as ``user_id`` (default: you). The key is in this answer only."""
    row, key = service.create_key(db, who, body.user_id, body.name, body.scope)
    return ApiKeyCreated(**ApiKeyOut.model_validate(row).model_dump(), key=key)


@router.delete("/api-keys/{key_id}", response_model=ApiKeyOut)
def revoke_key(key_id: PathId, who: Supervisor, db: DbSession) -> m.ApiKey:
    """Revoke a station key (it stops working at once; the row stays for the audit trail)."""
    return service.revoke_key(db, who, key_id)
