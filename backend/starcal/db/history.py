"""History queries of the supervisor review: each counted session with its newest reduction's
numbers, read in SQL.

Each session counts with its newest reduction version (a ``NOT EXISTS`` on the
``(session_id, version)`` index that reads index columns only). The numbers are read from the
stored report in SQL — ``json_extract`` on SQLite; on PostgreSQL the ``json`` column is cast to
``jsonb`` once per row in a materialised CTE — so only a handful of scalars per session travel
to Python. Which numbers: the history quantities of every method of the registry
(:mod:`starcal.methods`). Stored reductions never change, so those scalars are memoised per
engine and a repeated query reads no JSON at all. The statistics on these rows live in
:mod:`starcal.services.history`.
"""

from __future__ import annotations

import threading
import weakref
from collections import OrderedDict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from datetime import UTC, date, datetime, time
from typing import Any

from sqlalchemy import Float, String, cast, exists, func, select, type_coerce
from sqlalchemy import Row as SqlRow
from sqlalchemy.dialects.postgresql import JSONB
from sqlalchemy.orm import Session, aliased

from .. import methods
from ..standards import control as robust
from .base import UTCDateTime
from .models import SESSION_STATUSES, Campaign, Instrument, ObservationSession, Reduction, Site, User

#: Sessions counted by default: returned and draft sessions are not calibrations.
DEFAULT_STATUSES = ("submitted", "approved")
#: the methods whose results are personal equations (graded by a rule set)
PE_METHODS = methods.of_kind("personal_equation")

#: report keys read per reduction (name → JSON path in the report): every method's history
#: numbers, from the registry
REPORT_NUMBERS = {name: (name,) for name in methods.report_numbers()}
REPORT_STRINGS = {
    "report_grade": ("grade",),
    "rule_set_grade": ("rule_set", "grade"),
}


# --- the one query ---------------------------------------------------------------------------

def session_time():
    """When a session happened: its start, else its creation (as the sessions listing orders)."""
    S = ObservationSession
    return func.coalesce(S.started_at, S.created_at, type_=UTCDateTime)


@dataclass
class Filters:
    date_from: date | None = None
    date_to: date | None = None
    instrument_id: list[int] | None = None
    observer_id: list[int] | None = None
    site_id: list[int] | None = None
    grade: int | None = None
    method: Sequence[str] | None = None
    status: Sequence[str] | None = None
    min_reference: int = robust.DEFAULT_MIN_REFERENCE

    def reference(self) -> Filters:
        """The approved sessions of the same instruments and methods, whatever the other filters."""
        return Filters(instrument_id=self.instrument_id, method=self.method, status=["approved"])

    def where(self) -> list:
        S = ObservationSession
        when = session_time()
        cond = [S.status.in_(self.status or DEFAULT_STATUSES)]
        if self.date_from:
            cond.append(when >= datetime.combine(self.date_from, time.min, UTC))
        if self.date_to:
            cond.append(when <= datetime.combine(self.date_to, time.max, UTC))
        if self.instrument_id:
            cond.append(S.instrument_id.in_(self.instrument_id))
        if self.observer_id:
            cond.append(S.observer_id.in_(self.observer_id))
        if self.site_id:
            cond.append(S.site_id.in_(self.site_id))
        if self.method:
            cond.append(S.method.in_(self.method))
        return cond

    def as_dict(self) -> dict:
        return {k: (v.isoformat() if isinstance(v, date) else v) for k, v in self.__dict__.items()}



class Row:
    """One counted session with its newest reduction's numbers (``values``)."""

    __slots__ = ("session_id", "at", "method", "status", "observer_id", "instrument_id", "site_id",
                 "campaign_id", "campaign_phase", "reduction_id", "version", "values", "grade", "_base")

    def __init__(self, session_id, at, method, status, observer_id, instrument_id, site_id, campaign_id,
                 campaign_phase, reduction_id, version, values):
        self.session_id, self.at, self.method, self.status = session_id, at, method, status
        self.observer_id, self.instrument_id, self.site_id = observer_id, instrument_id, site_id
        self.campaign_id, self.campaign_phase = campaign_id, campaign_phase
        self.reduction_id, self.version, self.values = reduction_id, version, values
        self.grade = next((values[k] for k in ("report_grade", "rule_set_grade", "option_grade",
                                               "session_grade") if values.get(k)), None)
        self._base = None

    def base(self) -> dict:
        if self._base is None:
            self._base = {"session_id": self.session_id, "at": self.at.isoformat(), "method": self.method,
                          "status": self.status, "observer_id": self.observer_id,
                          "instrument_id": self.instrument_id, "site_id": self.site_id,
                          "reduction_version": self.version, "grade": self.grade}
        return dict(self._base)


def _utc(value) -> datetime:
    """A timestamp read as text (SQLite) or as a datetime (PostgreSQL) → aware UTC."""
    if isinstance(value, str):
        value = datetime.fromisoformat(value)
    return value.replace(tzinfo=UTC) if value.tzinfo is None else value.astimezone(UTC)


class _SummaryCache:
    """Per engine: (reduction id, session id, version) → extracted scalars.

    A stored reduction never changes (a correction is a new version), so its scalars can be
    kept for the engine's lifetime; entries die with the engine (weak keys).
    """

    def __init__(self, size: int = 200_000):
        self.size = size
        self.data: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
        self.lock = threading.Lock()

    def _of(self, engine) -> OrderedDict:
        store = self.data.get(engine)
        if store is None:
            store = self.data[engine] = OrderedDict()
        return store

    def get_many(self, engine, keys: Iterable[tuple]) -> dict[tuple, dict]:
        with self.lock:
            store = self._of(engine)
            return {k: store[k] for k in keys if k in store}

    def put_many(self, engine, items: dict[tuple, dict]) -> None:
        with self.lock:
            store = self._of(engine)
            store.update(items)
            while len(store) > self.size:
                store.popitem(last=False)

    def clear(self) -> None:
        with self.lock:
            self.data.clear()


CACHE = _SummaryCache()


def _extract(db: Session, ids: list[int]) -> Sequence[SqlRow[*tuple[Any, ...]]]:
    """(reduction id, report scalars…, grades…) for ``ids``, read in SQL from the JSON report.

    PostgreSQL stores ``json`` as text and would reparse it for every ``->>``: the report is
    cast to ``jsonb`` once per row in a materialised CTE. SQLite keeps the parsed JSON of a
    row across its ``json_extract`` calls.
    """
    R, S = Reduction, ObservationSession
    if db.get_bind().dialect.name == "postgresql":
        docs = (select(R.id.label("id"), cast(R.report, JSONB).label("doc"),
                       cast(R.options, JSONB).label("opt"), R.session_id.label("session_id"))
                .where(R.id.in_(ids)).cte("docs").prefix_with("MATERIALIZED"))
        doc, opt = docs.c.doc, docs.c.opt

        def at(col, path):
            return col[path[0]] if len(path) == 1 else col[path]

        pg_cols = [docs.c.id]
        pg_cols += [at(doc, p).astext.cast(Float).label(n) for n, p in REPORT_NUMBERS.items()]
        pg_cols += [at(doc, p).astext.label(n) for n, p in REPORT_STRINGS.items()]
        pg_cols += [opt["grade"].astext.label("option_grade"),
                    S.options["grade"].as_string().label("session_grade")]
        return db.execute(select(*pg_cols).join(S, S.id == docs.c.session_id)).all()

    def at_r(path):
        return R.report[path[0]] if len(path) == 1 else R.report[path]

    cols = [R.id]
    cols += [at_r(p).as_float().label(n) for n, p in REPORT_NUMBERS.items()]
    cols += [at_r(p).as_string().label(n) for n, p in REPORT_STRINGS.items()]
    cols += [R.options["grade"].as_string().label("option_grade"),
             S.options["grade"].as_string().label("session_grade")]
    return db.execute(select(*cols).join(S, S.id == R.session_id).where(R.id.in_(ids))).all()


def _grade_number(v) -> int | None:
    if v is None:
        return None
    s = str(v).strip().lower().replace("grade", "").strip()
    return int(s) if s in ("1", "2") else None


def warm_cache(database) -> int:
    """Read every session's newest report summary once into :data:`CACHE` (a background
    thread at start-up), so the first history query after a restart answers like the next
    (cold 0.5 s → warm on 5,000 sessions); returns the number of sessions read."""
    with database.session() as db:
        return len(load_rows(db, Filters(status=list(SESSION_STATUSES))))


def load_rows(db: Session, flt: Filters) -> list[Row]:
    """Sessions matching ``flt`` with their newest reduction's numbers, oldest first."""
    S, R = ObservationSession, Reduction
    newer = aliased(Reduction)
    # newest version per session: NOT EXISTS on the (session_id, version) unique index
    when = session_time()
    # timestamps as text on SQLite (parsed by datetime.fromisoformat, much faster than the
    # generic result processor); PostgreSQL hands datetimes through unchanged
    # only columns of the (session_id, version) index are read from reductions: the report
    # column sits before the others in the row and is long (overflow pages)
    q = (select(S.id, type_coerce(when, String), S.method, S.status, S.observer_id, S.instrument_id,
                S.site_id, S.campaign_id, S.campaign_phase, R.id, R.version)
         .join(R, R.session_id == S.id)
         .where(~exists().where(newer.session_id == R.session_id, newer.version > R.version))
         .where(*flt.where())
         .order_by(when, S.id))
    base = db.execute(q).all()
    engine = db.get_bind()
    keys = {r[9]: (r[9], r[0], r[10]) for r in base}
    cached = CACHE.get_many(engine, keys.values())
    missing = [rid for rid, k in keys.items() if k not in cached]
    fresh: dict[tuple, dict] = {}
    n_num = len(REPORT_NUMBERS)
    names_num = list(REPORT_NUMBERS)
    names_grade = [*REPORT_STRINGS, "option_grade", "session_grade"]
    for i in range(0, len(missing), 900):
        for rec in _extract(db, missing[i:i + 900]):
            vals = dict(zip(names_num, rec[1:1 + n_num], strict=True))
            vals.update(zip(names_grade, map(_grade_number, rec[1 + n_num:]), strict=True))
            fresh[keys[rec[0]]] = vals
    if fresh:
        CACHE.put_many(engine, fresh)
        cached.update(fresh)
    rows = [Row(r[0], _utc(r[1]), r[2], r[3], r[4], r[5], r[6], r[7], r[8], r[9], r[10], cached[keys[r[9]]])
            for r in base]
    if flt.grade:  # a grade is a personal-equation requirement: pointing results have none
        rows = [r for r in rows if r.method not in PE_METHODS or r.grade == flt.grade]
    return rows



#: the instrument columns that limit the series of the pointing methods, and the rule set and grade
#: of the personal equation
LIMIT_COLUMNS = (*dict.fromkeys(c for _, ser in methods.pointing_series().values()
                                for c in (ser.abs_limit_column, ser.sigma_limit_column, ser.rms_limit_column)
                                if c), "pe_rule_set", "pe_grade")


def instrument_limits(db: Session, ids: Iterable[int | None]) -> dict[int, dict]:
    """Instrument id → its specification columns (None where no limit is set)."""
    ids = sorted({i for i in ids if i})
    if not ids:
        return {}
    cols = [getattr(Instrument, c) for c in LIMIT_COLUMNS]
    return {r[0]: dict(zip(LIMIT_COLUMNS, r[1:], strict=True))
            for r in db.execute(select(Instrument.id, *cols).where(Instrument.id.in_(ids)))}


def names(db: Session, rows: Sequence[Row]) -> dict[str, dict[str, str]]:
    """Display names of the instruments, observers and sites the rows mention: ``{"instruments":
    {id: name}, "observers": …, "sites": …}`` keyed by the id as text (JSON object keys)."""
    ins = {r.instrument_id for r in rows if r.instrument_id}
    obs = {r.observer_id for r in rows}
    sit = {r.site_id for r in rows if r.site_id}
    out: dict[str, dict[str, str]] = {"instruments": {}, "observers": {}, "sites": {}}
    if ins:
        for i, kind, model, serial in db.execute(select(Instrument.id, Instrument.kind, Instrument.model,
                                                        Instrument.serial).where(Instrument.id.in_(ins))):
            out["instruments"][str(i)] = f"{model or kind} {serial}".strip()
    if obs:
        for i, u, full in db.execute(select(User.id, User.username, User.full_name).where(User.id.in_(obs))):
            out["observers"][str(i)] = full or u
    if sit:
        for i, n in db.execute(select(Site.id, Site.name).where(Site.id.in_(sit))):
            out["sites"][str(i)] = n
    return out



def campaign_titles(db: Session, ids: Iterable[int]) -> dict[int, str]:
    ids = list(ids)
    if not ids:
        return {}
    return dict(db.execute(select(Campaign.id, Campaign.name).where(Campaign.id.in_(ids))).all())


def facet_counts(db: Session) -> list[tuple[int | None, int, int | None, int]]:
    """``(instrument_id, observer_id, site_id, n sessions)`` of every combination that has sessions."""
    S = ObservationSession
    rows = db.execute(select(S.instrument_id, S.observer_id, S.site_id, func.count())
                      .group_by(S.instrument_id, S.observer_id, S.site_id))
    return [(instrument_id, observer_id, site_id, n) for instrument_id, observer_id, site_id, n in rows]
