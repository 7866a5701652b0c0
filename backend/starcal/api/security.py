"""Bearer tokens: HS256 JWTs signed with the server's secret (RFC 7519)."""

from __future__ import annotations

import secrets
from datetime import UTC, datetime, timedelta
from pathlib import Path

import jwt

from ..config import Settings

ALGORITHM = "HS256"


def secret_key(settings: Settings) -> str:
    """``STARCAL_SECRET_KEY``, else a key generated once and kept in the data directory."""
    if settings.secret_key:
        return settings.secret_key
    path = Path(settings.data_dir) / "secret_key"
    if path.exists():
        return path.read_text().strip()
    path.parent.mkdir(parents=True, exist_ok=True)
    key = secrets.token_urlsafe(48)
    tmp = path.with_suffix(".tmp")
    tmp.write_text(key)
    tmp.chmod(0o600)
    tmp.replace(path)
    return key


def make_token(key: str, user_id: int, username: str, ttl_s: int, generation: int = 0) -> str:
    """A token for the user's current ``generation`` (``users.token_generation``): bumping
    that number revokes every token minted before."""
    now = datetime.now(UTC)
    claims = {"sub": str(user_id), "name": username, "gen": int(generation), "iat": now,
              "exp": now + timedelta(seconds=ttl_s)}
    return jwt.encode(claims, key, algorithm=ALGORITHM)


def read_token(key: str, token: str) -> tuple[int, int] | None:
    """(user id, token generation) of a valid, unexpired token, else None."""
    try:
        claims = jwt.decode(token, key, algorithms=[ALGORITHM],
                            options={"require": ["exp", "sub", "gen"]})
        gen = claims["gen"]
        if not isinstance(gen, int) or isinstance(gen, bool):
            return None
        return int(claims["sub"]), gen
    except (jwt.PyJWTError, ValueError, KeyError, TypeError):
        return None
