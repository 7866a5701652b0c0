"""Sign-in: throttled, audited, constant-work password checks off the event loop.

- argon2 verification runs on its own ``login_concurrency`` threads (a dedicated executor):
  waiting sign-ins hold no thread of the shared pool and do not block the event loop, so
  a flood of them cannot stall ``/health`` or the other routes; more than
  ``login_queue_max`` sign-ins waiting at once are refused (429);
- an unknown (or disabled) user is verified against a dummy hash, so the answer takes as
  long as for a wrong password of a real user;
- failures back off per username and per client (:class:`~.throttle.Throttle`): 429 with
  Retry-After; every attempt past the throttle leaves an audit row.
"""

from __future__ import annotations

import asyncio
import math
import threading
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

from sqlalchemy.orm import Session
from starlette.concurrency import run_in_threadpool

from ..config import Settings
from ..db import accounts, users
from ..db.security import dummy_hash, verify_password
from .errors import ApiError
from .throttle import Throttle


@dataclass(frozen=True)
class Account:
    """What a sign-in needs of a user row, read before the transaction ends."""

    id: int
    username: str
    active: bool
    password_hash: str
    token_generation: int


def lookup(db: Session, username: str) -> Account | None:
    """The account named ``username``; the transaction ends before the slow password check,
    so a waiting sign-in holds no connection (PostgreSQL pool) and no writer lock (SQLite)."""
    user = users.get_user_by_name(db, username)
    found = None if user is None else Account(user.id, user.username, bool(user.active),
                                              user.password_hash, user.token_generation or 0)
    db.rollback()
    return found


def check_password(user: Account | None, password: str) -> bool:
    """True for an active user with this password; the same argon2 work either way."""
    if user is None or not user.active:
        verify_password(dummy_hash(), password)
        return False
    return verify_password(user.password_hash, password)


@dataclass
class Attempt:
    username: str
    password: str
    client: str | None

    def keys(self) -> list[tuple[str, str]]:
        keys = [("user", self.username.casefold())]
        if self.client:
            keys.append(("client", self.client))
        return keys


class SignIn:
    """One per app: the throttle and the threads that verify passwords."""

    def __init__(self, settings: Settings):
        self.throttle = Throttle({"user": settings.login_free_failures_per_user,
                                  "client": settings.login_free_failures_per_client},
                                 base_s=1.0, max_s=settings.login_max_backoff_s)
        self.executor = ThreadPoolExecutor(max_workers=settings.login_concurrency,
                                           thread_name_prefix="starcal-login")
        self.queue_max = settings.login_queue_max
        self._pending = 0
        self._lock = threading.Lock()

    async def attempt(self, db: Session, attempt: Attempt) -> Account:
        """The signed-in user, or :class:`ApiError` 401 (wrong) / 429 (throttled, busy)."""
        wait = self.throttle.retry_after(attempt.keys())
        if wait > 0:
            seconds = max(1, math.ceil(wait))
            raise ApiError(429, f"too many failed sign-ins: wait {seconds} s before trying again",
                           "username", headers={"Retry-After": str(seconds)})
        with self._lock:
            busy = self._pending >= self.queue_max
            self._pending += 0 if busy else 1
        if busy:
            raise ApiError(429, "too many sign-ins at once: try again in a few seconds",
                           "username", headers={"Retry-After": "2"})
        try:
            user = await run_in_threadpool(lookup, db, attempt.username)
            ok = await asyncio.get_running_loop().run_in_executor(
                self.executor, check_password, user, attempt.password)
        finally:
            with self._lock:
                self._pending -= 1
        if ok:
            self.throttle.succeeded(attempt.keys()[0])
        else:
            self.throttle.failed(attempt.keys())
        await run_in_threadpool(_audit, db, user, attempt, ok)
        if not ok:
            raise ApiError(401, "wrong username or password", "password",
                           headers={"WWW-Authenticate": "Bearer"})
        return user


def _audit(db: Session, user: Account | None, attempt: Attempt, ok: bool) -> None:
    reason = "" if ok else ("unknown user" if user is None else
                            "account disabled" if not user.active else "wrong password")
    accounts.audit_sign_in(db, user.id if user else None, user.username if user else attempt.username,
                           ok, attempt.client, reason)
    db.commit()
