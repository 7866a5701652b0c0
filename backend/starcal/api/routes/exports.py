"""Exports: a session and its results as JSON or CSV, and the history table as CSV or JSON.

- ``GET /api/v1/exports/sessions/{id}.json``: session, names, sightings, every reduction
  version in full, audit trail (the review bundle plus all versions).
- ``GET /api/v1/exports/sessions/{id}.csv?part=sightings|results|checks``: the sightings as
  entered (with exclusion flags and reasons), the newest reduction's per-item rows (arc-length
  pairs, time-angle sightings, equal-altitude groups, pointing-model residuals) or its checks.
- ``GET /api/v1/exports/history.csv`` / ``history.json``: one row per session with the summary
  numbers of its newest reduction, with the history filters.

CSV is RFC 4180 (``csv`` module, CRLF), UTF-8 with a BOM so spreadsheet programs read 中文.
Text cells that a spreadsheet would run as a formula (starting with = + - @ tab or CR) get a
leading ``'`` (OWASP CSV injection); numbers are written as numbers.
"""

from __future__ import annotations

import csv
import io
import json
from typing import Literal

from fastapi import APIRouter, Depends, Query
from fastapi.responses import JSONResponse, Response
from sqlalchemy.orm import Session

from ...db import repo
from ..deps import CurrentUser, DbSession, current_principal, get_db
from ..errors import ERROR_RESPONSES, ApiError
from ..schemas import PathId, ReductionOut
from . import history
from .review import session_bundle


class CSVResponse(Response):
    media_type = "text/csv"


_CSV_DOC = {200: {"content": {"text/csv": {"schema": {"type": "string"}}},
                  "description": "RFC 4180 CSV, UTF-8 with BOM"}}

router = APIRouter(prefix="/api/v1/exports", tags=["exports"], responses=ERROR_RESPONSES)

SIGHTING_COLUMNS = ("id", "client_id", "target", "utc", "azimuth_deg", "elevation_deg", "temperature_c",
                    "pressure_hpa", "relative_humidity", "wavelength_um", "face", "group", "pair",
                    "excluded", "exclusion_reason", "excluded_by_id", "excluded_at", "created_at")
#: where each method's per-item rows live in a report, in order of preference
RESULT_LISTS = ("pairs", "sightings", "groups", "residuals")
HISTORY_COLUMNS = ("session_id", "at", "method", "status", "observer_id", "observer", "instrument_id",
                   "instrument", "site_id", "site", "grade", "reduction_version", *history._REPORT_NUMBERS)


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


def _csv_response(text: str, filename: str) -> Response:
    return CSVResponse("\ufeff" + text, media_type="text/csv; charset=utf-8",
                    headers={"Content-Disposition": f'attachment; filename="{filename}"'})


def result_rows(report: dict) -> tuple[str, list[dict]]:
    """The report's per-item list (first of RESULT_LISTS present), scalar columns only."""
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


@router.get("/sessions/{session_id}.json", summary="A session with sightings, all reductions and audit")
def session_json(session_id: PathId, who: CurrentUser, db: DbSession) -> JSONResponse:
    bundle = session_bundle(db, session_id, who)
    bundle["reductions"] = [ReductionOut.model_validate(r).model_dump(mode="json")
                            for r in repo.session_reductions(db, session_id)]
    bundle["format"] = "starcal-session-export/1"
    return JSONResponse(bundle, headers={
        "Content-Disposition": f'attachment; filename="starcal-session-{session_id}.json"'})


@router.get("/sessions/{session_id}.csv", summary="Sightings, results or rule checks of a session as CSV",
            response_class=CSVResponse, responses=_CSV_DOC)
def session_csv(session_id: PathId, who: CurrentUser, db: DbSession,
                part: Literal["sightings", "results", "checks"] = "sightings") -> Response:
    bundle = session_bundle(db, session_id, who)
    if part == "sightings":
        text = to_csv(SIGHTING_COLUMNS, bundle["sightings"])
    else:
        red = bundle["reduction"]
        if red is None:
            raise ApiError(409, f"session {session_id} has no stored reduction yet: reduce it first", "part")
        if part == "checks":
            checks = red["report"].get("checks") or []
            text = to_csv(columns_of(checks) or ["rule", "value", "limit", "unit", "passed"], checks)
        else:
            _key, items = result_rows(red["report"])
            text = to_csv(columns_of(items), items)
    return _csv_response(text, f"starcal-session-{session_id}-{part}.csv")


def _history_rows(db: Session, flt: history.Filters) -> list[tuple]:
    """One tuple per session in HISTORY_COLUMNS order."""
    rows = history.load_rows(db, flt)
    nm = history.names(db, rows)
    obs, ins, sites = nm["observers"], nm["instruments"], nm["sites"]
    numbers = list(history._REPORT_NUMBERS)
    return [(r.session_id, r.at.isoformat(), r.method, r.status, r.observer_id, obs.get(str(r.observer_id)),
             r.instrument_id, ins.get(str(r.instrument_id)), r.site_id, sites.get(str(r.site_id)), r.grade,
             r.version, *(r.values.get(k) for k in numbers)) for r in rows]


@router.get("/history.csv", summary="One row per session with its newest reduction's numbers (CSV)",
            response_class=CSVResponse, responses=_CSV_DOC)
def history_csv(flt: history.Filters = Depends(history.filters_dep), db: Session = Depends(get_db),
                _who=Depends(current_principal)) -> Response:
    return _csv_response(to_csv(HISTORY_COLUMNS, _history_rows(db, flt)), "starcal-history.csv")


@router.get("/history.json", summary="One row per session with its newest reduction's numbers (JSON)")
def history_json(flt: history.Filters = Depends(history.filters_dep), db: Session = Depends(get_db),
                 _who=Depends(current_principal),
                 limit: int = Query(100_000, ge=1, le=100_000)) -> JSONResponse:
    rows = [dict(zip(HISTORY_COLUMNS, r, strict=True)) for r in _history_rows(db, flt)[:limit]]
    return history.FastJSONResponse({"format": "starcal-history-export/1", "filters": flt.as_dict(),
                                     "n": len(rows), "columns": list(HISTORY_COLUMNS), "rows": rows})
