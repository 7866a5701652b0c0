"""Accounts and station keys."""

from __future__ import annotations

from datetime import datetime
from typing import Literal

from pydantic import BaseModel, Field

from ..ranges import MAX_ID
from .common import Out, Role, Strict

# --- accounts ---------------------------------------------------------------------------


class TokenOut(BaseModel):
    access_token: str
    token_type: Literal["bearer"] = "bearer"
    expires_in_s: int


class UserOut(Out):
    id: int
    username: str
    full_name: str
    role: Role
    active: bool
    created_at: datetime


class UserCreate(Strict):
    username: str = Field(min_length=1, max_length=64, pattern=r"^[A-Za-z0-9_.@-]+$")
    password: str = Field(min_length=8, max_length=200)
    role: Role = "observer"
    full_name: str = Field(default="", max_length=200)


class UserPatch(Strict):
    password: str | None = Field(default=None, min_length=8, max_length=200)
    role: Role | None = None
    full_name: str | None = Field(default=None, max_length=200)
    active: bool | None = None


class PasswordChange(Strict):
    current_password: str = Field(min_length=1, max_length=200)
    new_password: str = Field(min_length=8, max_length=200)


KeyScope = Literal["ingest", "read", "account"]


class ApiKeyCreate(Strict):
    name: str = Field(min_length=1, max_length=100, description="What the key is for (station name)")
    user_id: int | None = Field(default=None, ge=1, le=MAX_ID,
                                description="Account the key acts as; default: you (admins only "
                                "may name another account)")
    scope: KeyScope = Field(default="ingest", description="ingest: plans, catalogs and sightings "
                            "in its own sessions; read: read only; account: all the account may do")


class ApiKeyOut(Out):
    id: int
    name: str
    prefix: str
    user_id: int
    created_at: datetime
    last_used_at: datetime | None
    revoked_at: datetime | None
    scope: KeyScope


class ApiKeyCreated(ApiKeyOut):
    key: str = Field(description="The key itself: shown this once, only its hash is stored")

