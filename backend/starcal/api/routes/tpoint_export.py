"""``GET /api/v1/exports/sessions/{id}.tpoint``: a time-angle session as a TPOINT ALTAZ file.

The session is reduced as ``POST .../reduce`` would (its stored document, the catalog and
EOP upload in use) and written by :mod:`starcal.reductions.tpoint_export`.
"""

from __future__ import annotations

from fastapi import APIRouter, Request
from fastapi.responses import PlainTextResponse
from pydantic import ValidationError

from ...db import models as m
from ...db import repo
from ...errors import InputError
from ...exchange import Document, problems_from_validation
from ..deps import CurrentUser, DbSession
from ..errors import ERROR_RESPONSES
from ..schemas import PathId
from ._common import get_or_404, reduction_context

router = APIRouter(prefix="/api/v1/exports", tags=["exports"], responses=ERROR_RESPONSES)


@router.get("/sessions/{session_id}.tpoint", response_class=PlainTextResponse,
            responses={200: {"content": {"text/plain": {"schema": {"type": "string"}}},
                             "description": "TPOINT ALTAZ file (south = 0°, east = 90°)"}})
def session_tpoint(session_id: PathId, request: Request, who: CurrentUser,
                   db: DbSession) -> PlainTextResponse:
    """The session's face-left time-angle points: computed observed place, then the reading."""
    from ...reductions.tpoint_export import time_angle_tpoint

    s = get_or_404(db, m.ObservationSession, session_id, "session")
    raw = repo.session_document(db, s, repo.list_sightings(db, s.id))
    try:
        doc = Document.model_validate(raw)
    except ValidationError as exc:
        raise InputError.collect(problems_from_validation(exc)) from None
    caption = f"StarCal session {s.id}" + (f" {s.title}" if s.title else "")
    text = time_angle_tpoint(doc, reduction_context(request, db, s.catalog_id), caption)
    return PlainTextResponse(text, headers={
        "Content-Disposition": f'attachment; filename="session-{s.id}.tpoint"'})
