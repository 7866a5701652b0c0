"""Sightings: the ingest path (idempotent by ``client_id``), listing and exclusion flags.

Conventions as in :mod:`starcal.db.repo`: functions take an open session and never commit.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from datetime import UTC, datetime
from operator import attrgetter, itemgetter
from typing import Any

import orjson
from sqlalchemy import JSON, Boolean, String, cast, func, insert, literal, select, text
from sqlalchemy.orm import Session

from . import models as m
from .audit import update
from .base import UTCDateTime, utcnow

SIGHTING_COLUMNS = (
    "target", "utc", "azimuth_deg", "elevation_deg", "temperature_c", "pressure_hpa",
    "relative_humidity", "wavelength_um", "face",
)


#: a stored sighting's columns, in the order add_sightings builds (and answers) them
_ROW_KEYS = ("id", "session_id", "client_id", *SIGHTING_COLUMNS, "group_label", "pair_label", "raw",
             "created_by_id", "created_at", "excluded", "exclusion_reason", "excluded_by_id",
             "excluded_at")
_sighting_values = attrgetter("client_id", *SIGHTING_COLUMNS, "group", "pair")


def list_sightings(db: Session, session_id: int) -> Sequence[m.Sighting]:
    return db.scalars(select(m.Sighting).where(m.Sighting.session_id == session_id)
                      .order_by(m.Sighting.id)).all()


def add_sightings(db: Session, actor: Any, session: m.ObservationSession,
                  items: Sequence[tuple[Any, dict]]) -> list[tuple[Any, bool]]:
    """Store validated sightings ``(SightingIn, raw dict)``; returns (row, stored_now) each.

    A ``client_id`` already stored in the session (or repeated in the batch) is not stored
    again: its stored row comes back with ``stored_now`` False. New rows come back as dicts
    of the columns, stored ones as :class:`~starcal.db.models.Sighting`.

    PostgreSQL: one ``INSERT ... ON CONFLICT (session_id, client_id) DO NOTHING`` decides by
    the unique index itself, so no lookup plan depends on the table's statistics, and a
    concurrent request storing the same ``client_id`` is waited for, not failed. SQLite
    (one writer at a time) looks the client_ids up first. The caller retries the
    transaction on an IntegrityError all the same.

    Audit: one entry for the batch (entity ``sightings``, ``entity_id`` the first new id,
    ``after`` ``{"session_id", "count", "ids"}`` of every row stored now), none when nothing
    was new: the readings themselves are in each row's ``raw``.
    """
    now = utcnow()
    user_id = getattr(actor, "user_id", None)
    rows: list[dict] = []  # one per sighting to store: the first of each client_id
    slots: list[tuple[int, bool]] = []  # per item: (its row, whether it is the first)
    first: dict[str, int] = {}
    included = (user_id, now, False, None, None, None)  # created_by_id .. excluded_at
    for s, raw in items:
        if s.client_id and s.client_id in first:
            slots.append((first[s.client_id], False))
            continue
        if s.client_id:
            first[s.client_id] = len(rows)
        slots.append((len(rows), True))
        row = dict(zip(_ROW_KEYS, (None, session.id, *_sighting_values(s), raw, *(
            (user_id, now, True, s.exclusion_reason, user_id, now) if s.excluded else included)),
            strict=True))
        rows.append(row)
    conn = db.connection()  # Core bulk inserts: no ORM bookkeeping for thousands of rows
    table = m.Sighting.__table__
    if conn.dialect.name == "postgresql":
        inserted = _insert_json(conn, table, rows, assign_ids=True,
                                suffix=" ON CONFLICT (session_id, client_id) DO NOTHING RETURNING id")
        skipped = [r["client_id"] for r in rows if r["id"] not in inserted]
        stored = _stored_by_client_id(db, session.id, skipped)
    else:
        stored = _stored_by_client_id(db, session.id, list(first))
        new = [r for r in rows if r["client_id"] not in stored]
        _insert_sqlite(conn, table, new)
        inserted = {r["id"] for r in new}
    new_ids = [row["id"] for row in rows if row["id"] in inserted]
    if new_ids:  # one audit entry per batch: who, when, and every id it stored
        entry = {"at": now, "user_id": user_id, "username": getattr(actor, "username", "") or "system",
                 "api_key_id": getattr(actor, "api_key_id", None), "action": "create",
                 "entity": "sightings", "entity_id": new_ids[0], "before": None,
                 "after": {"session_id": session.id, "count": len(new_ids), "ids": new_ids}}
        conn.execute(insert(m.AuditEntry.__table__), [entry])
    out = []
    for i, is_first in slots:
        row = rows[i]
        if row["id"] in inserted:
            out.append((row, is_first))
        else:
            out.append((stored[row["client_id"]], False))
    return out


def _stored_by_client_id(db: Session, session_id: int, client_ids: list[str]) -> dict[str, m.Sighting]:
    """The session's stored rows among ``client_ids`` (one JSON array parameter, however
    many: the usual answer, none, costs no ORM work)."""
    if not client_ids:
        return {}
    sighting = m.Sighting.__table__
    given_json = literal(_json_text(sorted(set(client_ids))), String)
    if db.get_bind().dialect.name == "sqlite":
        given = select(func.json_each(given_json).table_valued("value").c.value)
    else:
        given = select(func.json_array_elements_text(cast(given_json, JSON)))
    ids = db.scalars(select(sighting.c.id).where(sighting.c.session_id == session_id,
                                                 sighting.c.client_id.in_(given))).all()
    if not ids:
        return {}
    return {row.client_id: row for row in db.scalars(select(m.Sighting).where(m.Sighting.id.in_(ids)))}


def _json_text(value: Any) -> str:
    """JSON text by orjson (one C pass); json.dumps for what orjson refuses (integers beyond
    64 bits), never NaN or Infinity (validation refused them already)."""
    try:
        return orjson.dumps(value).decode()
    except TypeError:
        return json.dumps(value, allow_nan=False)


def _sqlite_instant(v: datetime | None) -> str | None:
    """An instant as SQLAlchemy stores a DateTime on SQLite: naive UTC, microseconds."""
    if v is None:
        return None
    return v.astimezone(UTC).replace(tzinfo=None).isoformat(" ", "microseconds")


def _insert_sqlite(conn: Any, table: Any, rows: list[dict]) -> None:
    """SQLite bulk insert: one ``executemany`` of plain tuples, the values converted as the
    column types would (JSON text, naive UTC text, 0/1), ids assigned from the table's
    largest: the transaction began with ``BEGIN IMMEDIATE`` (db/session.py), so no other
    writer can take them meanwhile. Sets ``row["id"]``."""
    if not rows:
        return
    first = conn.exec_driver_sql(f'SELECT coalesce(max(id), 0) FROM "{table.name}"').scalar_one()
    for new_id, row in enumerate(rows, first + 1):
        row["id"] = new_id
    names = [c.name for c in table.columns if c.name in rows[0]]
    convert = []
    for i, name in enumerate(names):
        kind = table.c[name].type
        if isinstance(kind, UTCDateTime):
            convert.append((i, _sqlite_instant))
        elif isinstance(kind, JSON):
            convert.append((i, lambda v: None if v is None else _json_text(v)))
        elif isinstance(kind, Boolean):
            convert.append((i, lambda v: None if v is None else int(v)))
    cache: dict[Any, Any] = {}  # created_at, excluded_at: one instant per batch

    getter = itemgetter(*names)

    def values(row: dict) -> tuple:
        out = list(getter(row))
        for i, f in convert:
            v = out[i]
            if isinstance(v, datetime):
                t = cache.get(v)
                out[i] = t if t is not None else cache.setdefault(v, f(v))
            else:
                out[i] = f(v)
        return tuple(out)

    cols = ", ".join(f'"{name}"' for name in names)
    marks = ", ".join("?" for _ in names)
    conn.exec_driver_sql(f'INSERT INTO "{table.name}" ({cols}) VALUES ({marks})',
                         [values(row) for row in rows])


def _insert_json(conn: Any, table: Any, rows: list[dict], assign_ids: bool = False,
                 suffix: str = "") -> set[int]:
    """PostgreSQL bulk insert: one ``INSERT ... SELECT FROM json_populate_recordset`` whose
    only parameter is the rows as one JSON text (encoded by orjson in one pass, parsed by the
    server: no per-value adaptation in Python, and a short statement psycopg need not
    re-parse). Instants are written as UTC ISO 8601 (an instant in another zone is converted
    first: the server drops the offset on a ``timestamp`` column). ``assign_ids``: take ids
    from the sequence first and set ``row["id"]``; ``suffix`` (e.g. ``ON CONFLICT ...
    RETURNING id``) ends the statement. Returns the ids the statement returned."""
    if not rows:
        return set()
    if assign_ids:
        ids = conn.execute(text("SELECT nextval(CAST(:seq AS regclass)) FROM generate_series(1, :n)"),
                           {"seq": _serial_sequence(conn, table.name), "n": len(rows)}).scalars().all()
        for row, new_id in zip(rows, ids, strict=True):
            row["id"] = new_id
    names = [c.name for c in table.columns if c.name in rows[0]]
    times = [name for name in names if isinstance(table.c[name].type, UTCDateTime)]
    if names != list(rows[0]):
        rows = [{name: row[name] for name in names} for row in rows]
    for i, row in enumerate(rows):
        for name in times:
            v = row[name]
            if v is not None and v.tzinfo is not UTC:
                row = rows[i] = {**row, name: v.astimezone(UTC)}
    payload = orjson.dumps(rows).decode()
    cols = ", ".join(f'"{name}"' for name in names)
    result = conn.execute(text(f'INSERT INTO "{table.name}" ({cols}) SELECT {cols} FROM '
                               f'json_populate_recordset(NULL::"{table.name}", CAST(:rows AS json))'
                               f"{suffix}"), {"rows": payload})
    return set(result.scalars().all()) if "RETURNING" in suffix else set()


def _serial_sequence(conn: Any, table: str) -> str:
    """The table's id sequence (looked up once per connection, not once per row)."""
    cache = conn.info.setdefault("starcal_serial_sequences", {})
    if table not in cache:
        cache[table] = conn.execute(text("SELECT pg_get_serial_sequence(:t, 'id')"),
                                    {"t": table}).scalar_one()
    return cache[table]


def set_exclusion(db: Session, actor: Any, row: m.Sighting, excluded: bool,
                  reason: str | None) -> m.Sighting:
    """Flag (or unflag) a sighting; the reading itself is never touched."""
    return update(db, actor, row, {
        "excluded": excluded,
        "exclusion_reason": reason if excluded else None,
        "excluded_by_id": getattr(actor, "user_id", None),
        "excluded_at": utcnow(),
    }, action="exclude" if excluded else "include")

