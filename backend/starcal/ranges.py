"""Constants and validated ranges shared by the exchange format, the API schemas and the
database: each declared once, units in the name (``*_DEG``, ``*_M``, ``*_ARCSEC``)."""

from __future__ import annotations

#: database ids (32-bit on every engine)
MAX_ID = 2_147_483_647
