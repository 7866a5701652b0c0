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

from typing import Literal

from fastapi import APIRouter, Query
from fastapi.responses import JSONResponse, Response

from ...schemas.views import HistoryExportOut, SessionExportOut
from ...services import exports as service
from ..deps import CurrentUser, DbSession
from ..errors import ERROR_RESPONSES
from ..filters import HistoryFilters
from ..params import PathId
from ..responses import CSV_DOC, CSVResponse, FastJSONResponse, csv_response

router = APIRouter(prefix="/api/v1/exports", tags=["exports"], responses=ERROR_RESPONSES)


@router.get("/sessions/{session_id}.json", response_model=SessionExportOut,
            summary="A session with sightings, all reductions and audit")
def session_json(session_id: PathId, who: CurrentUser, db: DbSession) -> JSONResponse:
    return JSONResponse(service.session_json(db, who, session_id), headers={
        "Content-Disposition": f'attachment; filename="starcal-session-{session_id}.json"'})


@router.get("/sessions/{session_id}.csv", summary="Sightings, results or rule checks of a session as CSV",
            response_class=CSVResponse, responses=CSV_DOC)
def session_csv(session_id: PathId, who: CurrentUser, db: DbSession,
                part: Literal["sightings", "results", "checks"] = "sightings") -> Response:
    text = service.session_csv(db, who, session_id, part)
    return csv_response(text, f"starcal-session-{session_id}-{part}.csv")


@router.get("/history.csv", summary="One row per session with its newest reduction's numbers (CSV)",
            response_class=CSVResponse, responses=CSV_DOC)
def history_csv(flt: HistoryFilters, db: DbSession, _who: CurrentUser) -> Response:
    return csv_response(service.history_csv(db, flt), "starcal-history.csv")


@router.get("/history.json", response_model=HistoryExportOut,
            summary="One row per session with its newest reduction's numbers (JSON)")
def history_json(flt: HistoryFilters, db: DbSession, _who: CurrentUser,
                 limit: int = Query(100_000, ge=1, le=100_000)) -> JSONResponse:
    return FastJSONResponse(service.history_json(db, flt, limit))
