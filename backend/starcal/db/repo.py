"""Repository functions: every read and write the API and the CLI make, one transaction each.

Conventions: functions take an open :class:`~sqlalchemy.orm.Session` and never commit
(the caller commits once per request, so nothing is half stored); writes call
:func:`audit` with before/after snapshots. ``actor`` is any object with ``user_id``,
``username`` and ``api_key_id`` attributes (``starcal.api.deps.Principal``) or None
for the system itself.

History queries for the review pages: :func:`list_sessions` (filters by instrument,
observer, site, campaign, method, status and date range) and :func:`list_reductions`
(the same filters, joined through the session, newest first).
"""

from __future__ import annotations

import contextlib
import json
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from datetime import UTC, date, datetime, time, timedelta
from operator import attrgetter, itemgetter
from typing import Any

import numpy as np
import orjson
from sqlalchemy import (
    JSON,
    Boolean,
    Select,
    String,
    and_,
    cast,
    func,
    insert,
    literal,
    or_,
    select,
    text,
)
from sqlalchemy.orm import Session

from . import models as m
from .base import UTCDateTime, utcnow
from .security import hash_password, new_api_key

_ONE_DAY = timedelta(days=1)

# --- audit ------------------------------------------------------------------------------


def snapshot(obj: Any, exclude: Iterable[str] = ("password_hash", "key_hash", "content")) -> dict:
    """The row's columns as JSON-ready values (for the audit log's before/after)."""
    out: dict[str, Any] = {}
    skip = set(exclude)
    for col in obj.__table__.columns:
        if col.key in skip:
            continue
        v = getattr(obj, col.key)
        if isinstance(v, datetime | date):
            v = v.isoformat()
        elif isinstance(v, float) and not math.isfinite(v):
            v = None
        out[col.key] = v
    return out


def audit(db: Session, actor: Any, action: str, obj: Any, before: dict | None = None,
          after: dict | None = None) -> m.AuditEntry:
    """Record one write: who (user, key), what (action, table, id), when, before/after."""
    db.flush()
    entry = m.AuditEntry(
        at=utcnow(),
        user_id=getattr(actor, "user_id", None),
        username=getattr(actor, "username", "") or "system",
        api_key_id=getattr(actor, "api_key_id", None),
        action=action,
        entity=obj.__tablename__,
        entity_id=getattr(obj, "id", None),
        before=before,
        after=after if after is not None else (snapshot(obj) if action != "delete" else None),
    )
    db.add(entry)
    return entry


def list_audit(db: Session, entity: str | None = None, entity_id: int | None = None,
               limit: int = 200, offset: int = 0) -> Sequence[m.AuditEntry]:
    q = select(m.AuditEntry).order_by(m.AuditEntry.id.desc())
    if entity:
        q = q.where(m.AuditEntry.entity == entity)
    if entity_id is not None:
        q = q.where(m.AuditEntry.entity_id == entity_id)
    return db.scalars(q.limit(limit).offset(offset)).all()


# --- users and station keys -------------------------------------------------------------


def get_user_by_name(db: Session, username: str) -> m.User | None:
    return db.scalar(select(m.User).where(m.User.username == username))


def create_user(db: Session, actor: Any, username: str, password: str, role: str,
                full_name: str = "") -> m.User:
    user = m.User(username=username, password_hash=hash_password(password), role=role,
                  full_name=full_name, active=True, created_at=utcnow())
    db.add(user)
    audit(db, actor, "create", user)
    return user


def create_api_key(db: Session, actor: Any, user: m.User, name: str,
                   scope: str = "ingest") -> tuple[m.ApiKey, str]:
    """A new station key acting as ``user`` with ``scope``; returns (row, the key shown once)."""
    key, prefix, digest = new_api_key()
    row = m.ApiKey(name=name, prefix=prefix, key_hash=digest, user_id=user.id, scope=scope,
                   created_by_id=getattr(actor, "user_id", None), created_at=utcnow())
    db.add(row)
    audit(db, actor, "create", row)
    return row, key


def api_key_by_prefix(db: Session, prefix: str) -> m.ApiKey | None:
    return db.scalar(select(m.ApiKey).where(m.ApiKey.prefix == prefix))


def revoke_api_key(db: Session, actor: Any, row: m.ApiKey) -> m.ApiKey:
    before = snapshot(row)
    if row.revoked_at is None:
        row.revoked_at = utcnow()
    audit(db, actor, "revoke", row, before)
    return row


# --- generic create / update with audit -------------------------------------------------


def create(db: Session, actor: Any, obj: Any) -> Any:
    db.add(obj)
    audit(db, actor, "create", obj)
    return obj


def update(db: Session, actor: Any, obj: Any, changes: dict[str, Any], action: str = "update") -> Any:
    before = snapshot(obj)
    for key, value in changes.items():
        setattr(obj, key, value)
    db.flush()
    audit(db, actor, action, obj, before)
    return obj


# --- sessions and history ---------------------------------------------------------------


@dataclass
class HistoryFilter:
    """Filters shared by the session and reduction history queries (dates are UTC days)."""

    instrument_id: int | None = None
    observer_id: int | None = None
    site_id: int | None = None
    campaign_id: int | None = None
    method: str | None = None
    status: str | None = None
    date_from: date | None = None
    date_to: date | None = None

    def apply(self, q: Select) -> Select:
        s = m.ObservationSession
        for col, value in (
            (s.instrument_id, self.instrument_id), (s.observer_id, self.observer_id),
            (s.site_id, self.site_id), (s.campaign_id, self.campaign_id),
            (s.method, self.method), (s.status, self.status),
        ):
            if value is not None:
                q = q.where(col == value)
        when = func.coalesce(s.started_at, s.created_at)
        if self.date_from is not None:
            q = q.where(when >= datetime.combine(self.date_from, time(0), UTC))
        if self.date_to is not None:
            q = q.where(when < datetime.combine(self.date_to, time(0), UTC) + _ONE_DAY)
        return q


def list_sessions(db: Session, flt: HistoryFilter, limit: int = 100,
                  offset: int = 0) -> Sequence[m.ObservationSession]:
    s = m.ObservationSession
    q = flt.apply(select(s)).order_by(func.coalesce(s.started_at, s.created_at).desc(), s.id.desc())
    return db.scalars(q.limit(limit).offset(offset)).unique().all()


def list_reductions(db: Session, flt: HistoryFilter, latest_only: bool = False, limit: int = 100,
                    offset: int = 0) -> Sequence[tuple[m.Reduction, m.ObservationSession]]:
    """Stored reductions with their sessions, newest first (``latest_only``: one per session)."""
    r, s = m.Reduction, m.ObservationSession
    q = flt.apply(select(r, s).join(s, r.session_id == s.id))
    if latest_only:
        newest = select(r.session_id, func.max(r.version).label("v")).group_by(r.session_id).subquery()
        q = q.join(newest, and_(newest.c.session_id == r.session_id, newest.c.v == r.version))
    q = q.order_by(func.coalesce(s.started_at, s.created_at).desc(), r.id.desc())
    return [tuple(row) for row in db.execute(q.limit(limit).offset(offset)).unique().all()]


def session_counts(db: Session, session_ids: Sequence[int]) -> dict[int, tuple[int, int]]:
    """{session_id: (n_sightings, n_reductions)}."""
    if not session_ids:
        return {}
    out = {i: (0, 0) for i in session_ids}
    for sid, n in db.execute(select(m.Sighting.session_id, func.count()).where(
            m.Sighting.session_id.in_(session_ids)).group_by(m.Sighting.session_id)):
        out[sid] = (n, out[sid][1])
    for sid, n in db.execute(select(m.Reduction.session_id, func.count()).where(
            m.Reduction.session_id.in_(session_ids)).group_by(m.Reduction.session_id)):
        out[sid] = (out[sid][0], n)
    return out


# --- sightings --------------------------------------------------------------------------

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


# --- reductions -------------------------------------------------------------------------


def _known_from_base_point(doc: dict[str, Any], bp: dict[str, Any]) -> None:
    """``known_*`` from a base point; a geodetic one's deflection of the vertical goes into the
    site block, where the reduction reads it (a site stating its own deflection keeps it)."""
    doc["known_latitude_deg"] = bp["latitude_deg"]
    doc["known_longitude_deg"] = bp["longitude_deg"]
    if bp.get("deflection_xi_arcsec") is not None and "site" in doc:
        doc["site"].setdefault("deflection_xi_arcsec", bp["deflection_xi_arcsec"])
        doc["site"].setdefault("deflection_eta_arcsec", bp["deflection_eta_arcsec"])


def instrument_camera(db: Session, instrument_id: int | None) -> dict | None:
    """The instrument's tracking camera (for miss distances), None without one."""
    row = db.get(m.Instrument, instrument_id) if instrument_id is not None else None
    return dict(row.camera) if row is not None and row.camera else None


def session_document(db: Session, session: m.ObservationSession,
                     sightings: Sequence[m.Sighting], options: dict | None = None) -> dict:
    """The exchange document (docs/design.md §4) of a stored session: what ``reduce`` is given.

    A base point's coordinates become ``known_*``; a geodetic base point's deflection of the
    vertical goes into the site block (``site.deflection_*``), where the reduction reads it.
    Each sighting is its stored raw JSON with the exclusion flag of the row; the session's
    default meteo fills readings that carry none. A submitted or approved session's site,
    base point, EOP override, options and the instrument's camera (``camera``, for miss
    distances) come from the context frozen at submission
    (``frozen_context``), not from the register as it is now.
    """
    doc: dict[str, Any] = {"format": "starcal-observations/1", "method": session.method}
    frozen = session.frozen_context
    if frozen:
        if frozen.get("site"):
            site = frozen["site"]
            doc["site"] = {k: site[k] for k in ("latitude_deg", "longitude_deg", "height_m",
                                                "approximate") if k in site} \
                if frozen.get("site_id") is not None else dict(site)
        if frozen.get("base_point"):
            _known_from_base_point(doc, frozen["base_point"])
        if frozen.get("eop"):
            doc["eop"] = dict(frozen["eop"])
        doc["options"] = {**(frozen.get("options") or {}), **(options or {})}
    elif session.site_id is not None:
        site = db.get(m.Site, session.site_id)
        doc["site"] = {"latitude_deg": site.latitude_deg, "longitude_deg": site.longitude_deg,
                       "height_m": site.height_m, "approximate": site.approximate}
    elif session.site:
        doc["site"] = dict(session.site)
    if not frozen:
        if session.base_point_id is not None:
            bp = db.get(m.BasePoint, session.base_point_id)
            _known_from_base_point(doc, {k: getattr(bp, k) for k in (
                "latitude_deg", "longitude_deg", "deflection_xi_arcsec", "deflection_eta_arcsec")})
        if session.eop:
            doc["eop"] = dict(session.eop)
        doc["options"] = {**(session.options or {}), **(options or {})}
    camera = frozen.get("camera") if frozen else instrument_camera(db, session.instrument_id)
    if camera:
        doc["camera"] = dict(camera)  # the instrument's tracking camera, for miss distances
    defaults = {k: getattr(session, k) for k in
                ("temperature_c", "pressure_hpa", "relative_humidity", "wavelength_um")}
    rows = []
    for s in sightings:
        raw = {k: v for k, v in s.raw.items() if k not in ("excluded", "exclusion_reason")}
        for k, v in defaults.items():
            if raw.get(k) is None and v is not None:
                raw[k] = v
        raw["excluded"] = s.excluded
        if s.excluded and s.exclusion_reason:
            raw["exclusion_reason"] = s.exclusion_reason
        rows.append(raw)
    doc["sightings"] = rows
    return doc


def next_reduction_version(db: Session, session_id: int) -> int:
    v = db.scalar(select(func.max(m.Reduction.version)).where(m.Reduction.session_id == session_id))
    return int(v or 0) + 1


def store_reduction(db: Session, actor: Any, session: m.ObservationSession, options: dict,
                    report: dict, sighting_ids: list[int]) -> m.Reduction:
    row = m.Reduction(
        session_id=session.id, version=next_reduction_version(db, session.id),
        method=session.method, options=options, provenance=report.get("provenance", {}),
        report=report, sighting_ids=sighting_ids,
        created_by_id=getattr(actor, "user_id", None), created_at=utcnow(),
    )
    db.add(row)
    db.flush()
    audit(db, actor, "create", row, after={"session_id": row.session_id, "version": row.version,
                                           "options": options, "sighting_ids": sighting_ids})
    return row


def session_reductions(db: Session, session_id: int) -> Sequence[m.Reduction]:
    return db.scalars(select(m.Reduction).where(m.Reduction.session_id == session_id)
                      .order_by(m.Reduction.version)).all()


# --- pointing models --------------------------------------------------------------------


def create_pointing_model(db: Session, actor: Any, instrument: m.Instrument, *, name: str,
                          terms: dict, errors: dict | None = None, sky_rms_arcsec: float | None = None,
                          n_points: int | None = None, source: str = "manual",
                          fit_report: dict | None = None) -> m.PointingModel:
    """Store a pointing model for ``instrument`` (terms validated by the model class).

    The audit entry holds every column but ``fit_report`` (kept in the row itself, unchanged)."""
    row = m.PointingModel(
        instrument_id=instrument.id, name=name, terms=terms, errors=errors,
        sky_rms_arcsec=sky_rms_arcsec, n_points=n_points, source=source, fit_report=fit_report,
        created_by_id=getattr(actor, "user_id", None), created_at=utcnow(),
    )
    db.add(row)
    db.flush()
    audit(db, actor, "create", row, after={**snapshot(row, exclude=("fit_report",)),
                                           "fit_report": None if fit_report is None else "stored"})
    return row


def list_pointing_models(db: Session, instrument_id: int) -> Sequence[m.PointingModel]:
    """The instrument's stored models, newest first."""
    pm = m.PointingModel
    return db.scalars(select(pm).where(pm.instrument_id == instrument_id)
                      .order_by(pm.created_at.desc(), pm.id.desc())).all()


# --- catalogs ---------------------------------------------------------------------------

DEFAULT_CATALOG_NAME = "hipparcos2"


def default_catalog_row(db: Session) -> m.StarCatalog | None:
    return db.scalar(select(m.StarCatalog).where(m.StarCatalog.is_default.is_(True)))


def store_catalog(db: Session, actor: Any, cat: Any, name: str, source_format: str,
                  is_default: bool = False, description: str | None = None) -> m.StarCatalog:
    """Insert a :class:`starcal.astro.catalog.Catalog` and its stars (one bulk insert)."""
    row = m.StarCatalog(name=name, description=description or cat.description,
                        source_format=source_format, is_default=is_default, n_stars=len(cat),
                        created_at=utcnow())
    db.add(row)
    db.flush()
    ra = np.degrees(cat.ra_rad)
    dec = np.degrees(cat.dec_rad)

    def f(x) -> float | None:
        x = float(x)
        return x if math.isfinite(x) else None

    stars = [
        {"catalog_id": row.id, "hip": int(cat.hip[i]), "name": str(cat.label[i] or "")[:100],
         "ra_deg": float(ra[i]), "dec_deg": float(dec[i]),
         "pmra_cosdec_masyr": float(cat.pmra_cosdec_masyr[i]), "pmdec_masyr": float(cat.pmdec_masyr[i]),
         "parallax_mas": float(cat.parallax_mas[i]), "rv_kms": float(cat.rv_kms[i]),
         "mag": f(cat.mag[i]), "epoch_jd_tt": float(cat.epoch_jd_tt[i])}
        for i in range(len(cat))
    ]
    for start in range(0, len(stars), 5000):
        db.execute(m.Star.__table__.insert(), stars[start:start + 5000])
    audit(db, actor, "create", row)
    return row


def ensure_default_catalog(db: Session, max_mag: float) -> m.StarCatalog:
    """Load the default Hipparcos-2 catalog into the database once (first start)."""
    row = default_catalog_row(db)
    if row is not None:
        return row
    from ..astro.stars import default_catalog

    return store_catalog(db, None, default_catalog(max_mag), DEFAULT_CATALOG_NAME, "hipparcos2",
                         is_default=True)


def catalog_from_db(db: Session, catalog_id: int) -> Any:
    """The stored catalog as a :class:`starcal.astro.catalog.Catalog` (for reductions)."""
    from ..astro.catalog import Catalog

    cat = db.get(m.StarCatalog, catalog_id)
    rows = db.execute(select(
        m.Star.hip, m.Star.ra_deg, m.Star.dec_deg, m.Star.pmra_cosdec_masyr, m.Star.pmdec_masyr,
        m.Star.parallax_mas, m.Star.rv_kms, m.Star.mag, m.Star.epoch_jd_tt, m.Star.name,
    ).where(m.Star.catalog_id == catalog_id).order_by(m.Star.id)).all()
    cols = list(zip(*rows, strict=True)) if rows else [()] * 10

    def arr(i: int, dtype=float) -> np.ndarray:
        return np.array([np.nan if v is None else v for v in cols[i]], dtype=dtype)

    return Catalog(
        name=cat.name, hip=arr(0, np.int64), ra_rad=np.radians(arr(1)), dec_rad=np.radians(arr(2)),
        pmra_cosdec_masyr=arr(3), pmdec_masyr=arr(4), parallax_mas=arr(5), rv_kms=arr(6),
        mag=arr(7), epoch_jd_tt=arr(8), label=np.array(cols[9], dtype=object),
        description=cat.description,
    )


def search_stars(db: Session, catalog_id: int, *, q: str | None = None, hip: int | None = None,
                 ra_min_deg: float | None = None, ra_max_deg: float | None = None,
                 dec_min_deg: float | None = None, dec_max_deg: float | None = None,
                 mag_max: float | None = None, limit: int = 50, offset: int = 0) -> Sequence[m.Star]:
    """Stars by name (substring, or any name the names table resolves), HIP or sky box.

    ``ra_min_deg > ra_max_deg`` is a box across 0h.
    """
    st = m.Star
    query = select(st).where(st.catalog_id == catalog_id)
    if hip is not None:
        query = query.where(st.hip == hip)
    if q:
        conds = [func.lower(st.name).contains(q.lower(), autoescape=True)]
        from ..astro.names import resolve_hip
        from ..errors import InputError

        with contextlib.suppress(InputError):
            conds.append(st.hip == resolve_hip(q, "q"))
        query = query.where(or_(*conds))
    if ra_min_deg is not None and ra_max_deg is not None and ra_min_deg > ra_max_deg:
        query = query.where(or_(st.ra_deg >= ra_min_deg, st.ra_deg <= ra_max_deg))
    else:
        if ra_min_deg is not None:
            query = query.where(st.ra_deg >= ra_min_deg)
        if ra_max_deg is not None:
            query = query.where(st.ra_deg <= ra_max_deg)
    if dec_min_deg is not None:
        query = query.where(st.dec_deg >= dec_min_deg)
    if dec_max_deg is not None:
        query = query.where(st.dec_deg <= dec_max_deg)
    if mag_max is not None:
        query = query.where(st.mag <= mag_max)
    query = query.order_by(st.mag.is_(None), st.mag, st.id).limit(limit).offset(offset)
    return db.scalars(query).all()

