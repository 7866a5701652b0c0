"""Sightings: the ingest path (idempotent by ``client_id``), listing and exclusion flags.

Conventions as in every ``starcal.db`` resource module (see :mod:`starcal.db.users`): functions take
an open session and never commit.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from datetime import UTC, datetime
from operator import attrgetter, itemgetter
from typing import Any

import orjson
from sqlalchemy import JSON, Boolean, Float, Integer, String, cast, func, insert, literal, select, text
from sqlalchemy.exc import DBAPIError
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

    PostgreSQL: binary COPY into a temporary table, then one ``INSERT ... SELECT ... ON
    CONFLICT (session_id, client_id) DO NOTHING`` decides by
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
    session_id = session.id
    for s, raw in items:
        cid, target, utc, az, el, temp, pres, rh, wl, face, group, pair = _sighting_values(s)
        if cid:
            if cid in first:
                slots.append((first[cid], False))
                continue
            first[cid] = len(rows)
        slots.append((len(rows), True))
        ex = s.excluded
        # a dict display (one opcode for the keys), in _ROW_KEYS order
        rows.append({"id": None, "session_id": session_id, "client_id": cid, "target": target,
                     "utc": utc, "azimuth_deg": az, "elevation_deg": el, "temperature_c": temp,
                     "pressure_hpa": pres, "relative_humidity": rh, "wavelength_um": wl,
                     "face": face, "group_label": group, "pair_label": pair, "raw": raw,
                     "created_by_id": user_id, "created_at": now, "excluded": ex,
                     "exclusion_reason": s.exclusion_reason if ex else None,
                     "excluded_by_id": user_id if ex else None, "excluded_at": now if ex else None})
    conn = db.connection()  # Core bulk inserts: no ORM bookkeeping for thousands of rows
    table = m.Sighting.__table__
    if conn.dialect.name == "postgresql":
        inserted = _insert_copy(conn, table, rows,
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
        audit_table: Any = m.AuditEntry.__table__
        conn.execute(insert(audit_table), [entry])
    out: list[tuple[Any, bool]] = []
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
    return {str(row.client_id): row
            for row in db.scalars(select(m.Sighting).where(m.Sighting.id.in_(ids)))}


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
    convert: list[tuple[int, Any]] = []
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


def _copy_type(kind: Any) -> str:
    """The binary COPY type a column's value is sent as: instants as ``timestamptz`` (aware
    datetimes, made naive UTC by the INSERT), JSON as its text."""
    if isinstance(kind, UTCDateTime):
        return "timestamptz"
    if isinstance(kind, Boolean):
        return "bool"
    if isinstance(kind, Float):
        return "float8"
    if isinstance(kind, Integer):
        return "int4"
    return "text"  # String, Text, JSON (encoded here): the same bytes as text on the wire


def _insert_copy(conn: Any, table: Any, rows: list[dict], suffix: str = "") -> set[int]:
    """PostgreSQL bulk insert: ids from the table's sequence (one statement, set as
    ``row["id"]``), the rows by binary ``COPY`` into a temporary table, then one ``INSERT ...
    SELECT`` into ``table`` ending in ``suffix`` (e.g. ``ON CONFLICT ... RETURNING id``).

    Binary COPY sends each value in the server's own format (float8 bit for bit; instants as
    ``timestamptz``, which the INSERT turns into the column's naive UTC with ``AT TIME ZONE
    'UTC'``, whatever the session's time zone): the server parses no text but the ``raw``
    JSON (orjson-encoded), where the former one-JSON-parameter insert spent a third of its
    time in the JSON parser. Constraints (the unique index deciding ON CONFLICT, the foreign
    keys) apply at the final INSERT, exactly as before. The temporary table is dropped at once
    (and ON COMMIT DROP when the transaction fails first), so a second call in one
    transaction finds no leftover. Returns the ids the statement returned."""
    if not rows:
        return set()
    sequence = _serial_sequence(conn, table.name)
    dbapi_error = conn.dialect.loaded_dbapi.Error
    cursor = conn.connection.driver_connection.cursor()  # the session's own transaction
    try:
        return _copy_rows(cursor, sequence, table, rows, suffix)
    except dbapi_error as exc:  # as SQLAlchemy raises it (IntegrityError, ...): callers catch those
        raise DBAPIError.instance(None, None, exc, dbapi_error, dialect=conn.dialect) from exc
    finally:
        cursor.close()


def _copy_rows(cursor: Any, sequence: str, table: Any, rows: list[dict], suffix: str) -> set[int]:
    cursor.execute("SELECT nextval(%s::regclass) FROM generate_series(1, %s)", (sequence, len(rows)))
    for row, (new_id,) in zip(rows, cursor.fetchall(), strict=True):
        row["id"] = new_id
    columns = [c for c in table.columns if c.name in rows[0]]
    names = [c.name for c in columns]
    instants = {c.name for c in columns if isinstance(c.type, UTCDateTime)}
    json_at = [i for i, c in enumerate(columns) if isinstance(c.type, JSON)]
    cols = ", ".join(f'"{name}"' for name in names)
    staging = f'"starcal_{table.name}_in"'
    staged = ", ".join(f'"{n}"::timestamptz AS "{n}"' if n in instants else f'"{n}"' for n in names)
    cursor.execute(f'CREATE TEMPORARY TABLE {staging} ON COMMIT DROP AS SELECT {staged} '
                   f'FROM "{table.name}" WITH NO DATA')
    getter = itemgetter(*names)
    with cursor.copy(f"COPY {staging} ({cols}) FROM STDIN (FORMAT BINARY)") as copy:
        copy.set_types([_copy_type(c.type) for c in columns])
        for row in rows:
            out = list(getter(row))
            for i in json_at:
                if out[i] is not None:
                    out[i] = _json_text(out[i])
            copy.write_row(out)
    picked = ", ".join(f"\"{n}\" AT TIME ZONE 'UTC'" if n in instants else f'"{n}"' for n in names)
    cursor.execute(f'INSERT INTO "{table.name}" ({cols}) SELECT {picked} FROM {staging}{suffix}')
    inserted = {r[0] for r in cursor.fetchall()} if "RETURNING" in suffix else set()
    cursor.execute(f"DROP TABLE {staging}")
    return inserted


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

