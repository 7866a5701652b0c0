"""Exports: a session and its results as JSON or CSV, and the history table as CSV or JSON.

CSV is RFC 4180 (``csv`` module, CRLF), UTF-8 with a BOM so spreadsheet programs read 中文.
Text cells that a spreadsheet would run as a formula (starting with = + - @ tab or CR) get a
leading ``'`` (OWASP CSV injection); numbers are written as numbers.
"""

from __future__ import annotations

import csv
import io
import json
from typing import Any

from sqlalchemy.orm import Session

from .. import methods
from ..db import history as q
from . import reports
from .errors import ApiError
from .review import session_bundle

SIGHTING_COLUMNS = ("id", "client_id", "target", "utc", "azimuth_deg", "elevation_deg", "temperature_c",
                    "pressure_hpa", "relative_humidity", "wavelength_um", "face", "group", "pair",
                    "excluded", "exclusion_reason", "excluded_by_id", "excluded_at", "created_at")
#: where each method's per-item rows live in a report, in order of preference (the registry's)
RESULT_LISTS = methods.result_lists()
HISTORY_COLUMNS = ("session_id", "at", "method", "status", "observer_id", "observer", "instrument_id",
                   "instrument", "site_id", "site", "grade", "reduction_version", *q.REPORT_NUMBERS)
CHECK_COLUMNS = ["rule", "value", "limit", "unit", "passed"]

#: a text cell starting with one of these is a formula to a spreadsheet (OWASP CSV injection)
_FORMULA_START = ("=", "+", "-", "@", "\t", "\r")


def neutral(text: str) -> str:
    """Text a spreadsheet shows as text: a leading formula character gets a ``'`` before it."""
    return "'" + text if text.startswith(_FORMULA_START) else text


def _cell(v) -> str:
    if isinstance(v, str):
        return neutral(v)
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, list | dict):
        return json.dumps(v, ensure_ascii=False, separators=(",", ":"))
    return str(v)


def to_csv(columns: list[str] | tuple[str, ...], rows: list[dict] | list[tuple]) -> str:
    """RFC 4180 CSV of dicts (picked by column) or of scalar tuples (in column order)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\r\n")
    w.writerow(columns)
    for r in rows:
        if isinstance(r, dict):
            w.writerow([_cell(r.get(c)) for c in columns])
        else:  # history tuples hold only numbers, strings and None (written as "")
            w.writerow([neutral(v) if isinstance(v, str) else v for v in r])
    return buf.getvalue()


def result_rows(report: dict) -> tuple[str, list[dict]]:
    """The report's per-item list: its method's (the registry's ``result_list``, read from the
    typed report), else the first of RESULT_LISTS present."""
    spec = methods.get(report.get("method"))
    if spec is not None and spec.result_list:
        items = getattr(reports.parse(report), spec.result_list)
        if items:
            return spec.result_list, list(items)
    for key in RESULT_LISTS:
        items = report.get(key)
        if isinstance(items, list) and items and all(isinstance(i, dict) for i in items):
            return key, items
    return "", []


def columns_of(items: list[dict]) -> list[str]:
    cols: list[str] = []
    for it in items:
        for k in it:
            if k not in cols:
                cols.append(k)
    return cols


def session_json(db: Session, who: Any, session_id: int) -> dict:
    """Session, names, sightings, every reduction version in full, audit trail."""
    bundle = session_bundle(db, session_id, who, all_versions=True)
    bundle["format"] = "starcal-session-export/1"
    return bundle


def session_csv(db: Session, who: Any, session_id: int, part: str) -> str:
    """The sightings as entered, the newest reduction's per-item rows, or its rule checks."""
    bundle = session_bundle(db, session_id, who)
    if part == "sightings":
        return to_csv(SIGHTING_COLUMNS, bundle["sightings"])
    red = bundle["reduction"]
    if red is None:
        raise ApiError(409, f"session {session_id} has no stored reduction yet: reduce it first", "part")
    if part == "checks":
        checks = _checks(red["report"])
        return to_csv(columns_of(checks) or CHECK_COLUMNS, checks)
    _key, items = result_rows(red["report"])
    return to_csv(columns_of(items), items)


def _checks(report: dict) -> list[dict]:
    """The rule checks of a report (typed when its method is registered), as JSON dicts."""
    if methods.get(report.get("method")) is None:
        return report.get("checks") or []
    typed = reports.parse(report).checks or []
    return [c.model_dump(mode="json", exclude_unset=True) for c in typed]


def history_rows(db: Session, flt: q.Filters) -> list[tuple]:
    """One tuple per session in HISTORY_COLUMNS order."""
    rows = q.load_rows(db, flt)
    nm = q.names(db, rows)
    obs, ins, sites = nm["observers"], nm["instruments"], nm["sites"]
    numbers = list(q.REPORT_NUMBERS)
    return [(r.session_id, r.at.isoformat(), r.method, r.status, r.observer_id, obs.get(str(r.observer_id)),
             r.instrument_id, ins.get(str(r.instrument_id)), r.site_id, sites.get(str(r.site_id)), r.grade,
             r.version, *(r.values.get(k) for k in numbers)) for r in rows]


def history_csv(db: Session, flt: q.Filters) -> str:
    return to_csv(HISTORY_COLUMNS, history_rows(db, flt))


def history_json(db: Session, flt: q.Filters, limit: int) -> dict:
    rows = [dict(zip(HISTORY_COLUMNS, r, strict=True)) for r in history_rows(db, flt)[:limit]]
    return {"format": "starcal-history-export/1", "filters": flt.as_dict(),
            "n": len(rows), "columns": list(HISTORY_COLUMNS), "rows": rows}
