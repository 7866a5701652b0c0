"""``POST /api/v1/reductions`` (stateless: exchange document in, report out, same as
``starcal reduce``) and ``GET /api/v1/reductions`` (stored versions: the history query)."""

from __future__ import annotations

from datetime import date
from typing import Annotated, Any

from fastapi import APIRouter, Depends, Query, Request
from fastapi.responses import JSONResponse

from ...db.sessions import HistoryFilter
from ...schemas import Method, ReductionHistoryItem, Status
from ...services import reductions as service
from ..body import json_body
from ..deps import CurrentUser, DbSession
from ..errors import ERROR_RESPONSES
from ..params import QueryId

router = APIRouter(prefix="/api/v1/reductions", tags=["reductions"], responses=ERROR_RESPONSES)

_DOCUMENT_BODY = {
    "requestBody": {
        "required": True,
        "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Document"}}},
        "description": "An exchange document (format starcal-observations/1, docs/design.md §4)",
    }
}


@router.post("", response_model=dict[str, Any], openapi_extra=_DOCUMENT_BODY)
def reduce(request: Request, who: CurrentUser, db: DbSession,
           data: Annotated[Any, Depends(json_body)]) -> JSONResponse:
    """Reduce an exchange document; nothing is stored. The report equals ``starcal reduce``'s.

    ``options.pointing_model_id`` (arc length) applies a stored pointing model, as the
    inline ``options.pointing_model`` terms do; the report names the model."""
    return JSONResponse(service.reduce(request.app.state, db, data))


@router.get("", response_model=list[ReductionHistoryItem])
def history(
    who: CurrentUser, db: DbSession,
    instrument_id: QueryId = None, observer_id: QueryId = None, site_id: QueryId = None,
    campaign_id: QueryId = None, method: Method | None = None, status: Status | None = None,
    date_from: Annotated[date | None, Query(description="First UTC day (inclusive)")] = None,
    date_to: Annotated[date | None, Query(description="Last UTC day (inclusive)")] = None,
    latest_only: Annotated[bool, Query(description="Only each session's newest version")] = False,
    limit: Annotated[int, Query(ge=1, le=500)] = 100, offset: Annotated[int, Query(ge=0)] = 0,
) -> list[ReductionHistoryItem]:
    """Stored reductions, newest first, filtered through their sessions."""
    flt = HistoryFilter(instrument_id, observer_id, site_id, campaign_id, method, status, date_from, date_to)
    return service.history(db, flt, latest_only, limit, offset)
