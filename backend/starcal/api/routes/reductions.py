"""``POST /api/v1/reductions`` (stateless: exchange document in, report out, same as
``starcal reduce``) and ``GET /api/v1/reductions`` (stored versions: the history query)."""

from __future__ import annotations

from datetime import date
from typing import Annotated, Any

from fastapi import APIRouter, Query, Request
from fastapi.responses import JSONResponse
from starlette.concurrency import run_in_threadpool

from ...db import repo
from ...exchange import parse_document, wants_skip_bad
from .. import stored_pointing_models as pointing_models
from ..body import read_json
from ..deps import CurrentUser, DbSession
from ..errors import ERROR_RESPONSES
from ..schemas import Method, QueryId, ReductionHistoryItem, Status
from ._common import end_lookups, reduction_context, run_reduction

router = APIRouter(prefix="/api/v1/reductions", tags=["reductions"], responses=ERROR_RESPONSES)

_DOCUMENT_BODY = {
    "requestBody": {
        "required": True,
        "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Document"}}},
        "description": "An exchange document (format starcal-observations/1, docs/design.md §4)",
    }
}


@router.post("", response_model=dict[str, Any], openapi_extra=_DOCUMENT_BODY)
async def reduce(request: Request, who: CurrentUser, db: DbSession) -> JSONResponse:
    """Reduce an exchange document; nothing is stored. The report equals ``starcal reduce``'s.

    ``options.pointing_model_id`` (arc length) applies a stored pointing model, as the
    inline ``options.pointing_model`` terms do; the report names the model."""
    data = await read_json(request)
    stored_model = pointing_models.apply_to_document(db, data)
    doc = parse_document(data, skip_bad=wants_skip_bad(data))
    ctx = reduction_context(request, db, None)
    end_lookups(db)
    report = await run_in_threadpool(run_reduction, doc, ctx)
    if stored_model is not None:
        pointing_models.record_in_report(report, stored_model)
    return JSONResponse(report)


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
    flt = repo.HistoryFilter(instrument_id, observer_id, site_id, campaign_id, method, status,
                             date_from, date_to)
    out = []
    for red, s in repo.list_reductions(db, flt, latest_only, limit, offset):
        base = {c.key: getattr(red, c.key) for c in red.__table__.columns}
        out.append(ReductionHistoryItem(
            **base, session_title=s.title, session_status=s.status, observer_id=s.observer_id,
            instrument_id=s.instrument_id, site_id=s.site_id, campaign_id=s.campaign_id,
            started_at=s.started_at))
    return out
