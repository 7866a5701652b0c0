"""Secrets at rest: argon2id password hashes and station API keys (only a SHA-256 kept).

A station key reads ``sk_<prefix>_<secret>``: the prefix finds the row, the SHA-256 of the
whole key (high-entropy, so a fast hash is right) proves it. The key is shown once.
"""

from __future__ import annotations

import hashlib
import hmac
import secrets

from argon2 import PasswordHasher
from argon2.exceptions import InvalidHashError, VerificationError

_HASHER = PasswordHasher()  # argon2id, RFC 9106 low-memory profile defaults

MIN_PASSWORD_LENGTH = 8


def hash_password(password: str) -> str:
    return _HASHER.hash(password)


def verify_password(password_hash: str, password: str) -> bool:
    try:
        return _HASHER.verify(password_hash, password)
    except (VerificationError, InvalidHashError):
        return False


def generate_password() -> str:
    return secrets.token_urlsafe(15)


def new_api_key() -> tuple[str, str, str]:
    """(key shown once, public prefix, sha256 hex of the key)."""
    prefix = secrets.token_hex(6)
    key = f"sk_{prefix}_{secrets.token_urlsafe(32)}"
    return key, prefix, hash_api_key(key)


def hash_api_key(key: str) -> str:
    return hashlib.sha256(key.encode("utf-8")).hexdigest()


def split_api_key(key: str) -> str | None:
    """The prefix of a well-formed key, else None."""
    parts = key.split("_", 2)
    if len(parts) != 3 or parts[0] != "sk" or len(parts[1]) != 12:
        return None
    return parts[1]


def same_hash(a: str, b: str) -> bool:
    return hmac.compare_digest(a.encode(), b.encode())


_DUMMY: dict[int, str] = {}


def dummy_hash() -> str:
    """A hash of a random secret with the current parameters: unknown users are verified
    against it, so a sign-in takes as long whether or not the name exists."""
    key = id(_HASHER)
    if key not in _DUMMY:
        _DUMMY.clear()
        _DUMMY[key] = _HASHER.hash(secrets.token_urlsafe(24))
    return _DUMMY[key]
