"""Observation sessions, their sightings and their stored reduction versions.

Rules: observers write their own sessions, supervisors any; only supervisors approve or
return a submitted session; an approved session (sightings, reductions) is immutable (409).
Status: draft → submitted → approved | returned; returned → submitted (or draft) again.
"""

from __future__ import annotations

from datetime import date
from typing import Annotated, Any

from fastapi import APIRouter, Depends, Query, Request, Response

from ...db.sessions import HistoryFilter
from ...schemas import (
    ExclusionIn,
    Method,
    ReduceIn,
    ReductionOut,
    SessionCreate,
    SessionOut,
    SessionPatch,
    SightingOut,
    Status,
)
from ...services import sessions as service
from ..body import json_body
from ..deps import CurrentUser, DbSession
from ..errors import ERROR_RESPONSES
from ..params import PathId, QueryId

router = APIRouter(prefix="/api/v1/sessions", tags=["sessions"], responses=ERROR_RESPONSES)


# --- sessions ---------------------------------------------------------------------------


@router.post("", response_model=SessionOut, status_code=201)
def create_session(body: SessionCreate, who: CurrentUser, db: DbSession) -> SessionOut:
    return service.create_session(db, who, body.model_dump(exclude_unset=True))


@router.get("", response_model=list[SessionOut])
def list_sessions(
    who: CurrentUser, db: DbSession,
    instrument_id: QueryId = None, observer_id: QueryId = None, site_id: QueryId = None,
    campaign_id: QueryId = None, method: Method | None = None, status: Status | None = None,
    date_from: Annotated[date | None, Query(description="First UTC day (inclusive)")] = None,
    date_to: Annotated[date | None, Query(description="Last UTC day (inclusive)")] = None,
    limit: Annotated[int, Query(ge=1, le=500)] = 100, offset: Annotated[int, Query(ge=0)] = 0,
) -> list[SessionOut]:
    """Sessions newest first; the history filters of the review pages."""
    flt = HistoryFilter(instrument_id, observer_id, site_id, campaign_id, method, status, date_from, date_to)
    return service.list_sessions(db, flt, limit, offset)


@router.get("/{session_id}", response_model=SessionOut)
def get_session(session_id: PathId, who: CurrentUser, db: DbSession) -> SessionOut:
    return service.get_session(db, session_id)


@router.patch("/{session_id}", response_model=SessionOut)
def patch_session(session_id: PathId, body: SessionPatch, who: CurrentUser, db: DbSession) -> SessionOut:
    """Edit fields (owner or supervisor, not once approved) or move the status."""
    return service.patch_session(db, who, session_id, body.model_dump(exclude_unset=True))


@router.get("/{session_id}/document", response_model=dict[str, Any])
def session_document(session_id: PathId, who: CurrentUser, db: DbSession) -> dict:
    """The session as an exchange document (docs/design.md §4): what ``starcal reduce`` accepts."""
    return service.document(db, session_id)


# --- sightings --------------------------------------------------------------------------

_SIGHTING_SCHEMA = {"$ref": "#/components/schemas/SightingIn"}
_SIGHTINGS_BODY = {
    "requestBody": {
        "required": True,
        "content": {"application/json": {"schema": {"anyOf": [
            _SIGHTING_SCHEMA, {"type": "array", "items": _SIGHTING_SCHEMA, "maxItems": service.MAX_BATCH},
        ]}}},
        "description": "One sighting (exchange format) or a JSON list of them",
    }
}


@router.post("/{session_id}/sightings", response_model=SightingOut | list[SightingOut],
             status_code=201, openapi_extra=_SIGHTINGS_BODY,
             responses={200: {"model": SightingOut | list[SightingOut],
                              "description": "Every sighting was already stored (a retry)"}})
def post_sightings(session_id: PathId, request: Request, who: CurrentUser, db: DbSession,
                   data: Annotated[Any, Depends(json_body)]) -> Response:
    """Store one sighting or a list, in one transaction, exactly as sent.

    A ``client_id`` already stored in this session is not stored again: the stored record
    comes back (``stored_now`` false), so retrying a batch is safe.
    """
    items, single = service.validate_sightings(data)
    body, status = service.store_sightings(request.app.state, who, db, session_id, items, single)
    return Response(body, status_code=status, media_type="application/json")


@router.get("/{session_id}/sightings", response_model=list[SightingOut])
def list_sightings(session_id: PathId, who: CurrentUser, db: DbSession) -> list[SightingOut]:
    return service.list_sightings(db, session_id)


@router.patch("/{session_id}/sightings/{sighting_id}", response_model=SightingOut)
def exclude_sighting(session_id: PathId, sighting_id: PathId, body: ExclusionIn, who: CurrentUser,
                     db: DbSession) -> SightingOut:
    """Exclude (with a reason) or re-include a sighting; the reading itself never changes."""
    return service.exclude_sighting(db, who, session_id, sighting_id, body.excluded, body.reason)


# --- stored reductions ------------------------------------------------------------------


@router.post("/{session_id}/reduce", response_model=ReductionOut, status_code=201)
def reduce_session(session_id: PathId, request: Request, who: CurrentUser, db: DbSession,
                   body: ReduceIn | None = None) -> ReductionOut:
    """Reduce the session's sightings (exclusions honoured) and store a new version.

    The reduction runs before anything is written: if it fails, nothing is stored.
    """
    return service.reduce_session(request.app.state, db, who, session_id, body.options if body else None)


@router.get("/{session_id}/reductions", response_model=list[ReductionOut])
def list_session_reductions(session_id: PathId, who: CurrentUser, db: DbSession) -> list[ReductionOut]:
    return service.list_reductions(db, session_id)


@router.get("/{session_id}/reductions/{version}", response_model=ReductionOut)
def get_session_reduction(session_id: PathId, version: PathId, who: CurrentUser,
                          db: DbSession) -> ReductionOut:
    return service.get_reduction(db, session_id, version)
