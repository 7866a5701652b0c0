"""The canonical JSON of a record, and its SHA-256: what an approval pins.

Canonical: keys sorted at every level, no whitespace (``,`` and ``:`` separators), non-ASCII
characters as themselves, encoded UTF-8; NaN and infinities are refused (stored reports
hold ``null`` instead). Anyone can recompute the digest of a report fetched from
``GET /api/v1/sessions/{id}/reductions/{version}`` with the same five rules.
"""

from __future__ import annotations

import hashlib
import json
from typing import Any


def canonical_json(obj: Any) -> bytes:
    """``obj`` as canonical JSON bytes (sorted keys, no whitespace, UTF-8)."""
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), ensure_ascii=False,
                      allow_nan=False).encode("utf-8")


def sha256_of(obj: Any) -> str:
    """Hex SHA-256 of :func:`canonical_json` of ``obj``."""
    return hashlib.sha256(canonical_json(obj)).hexdigest()
