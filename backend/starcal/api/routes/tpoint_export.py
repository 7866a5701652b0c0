"""``GET /api/v1/exports/sessions/{id}.tpoint``: a time-angle session as a TPOINT ALTAZ file.

The session is reduced as ``POST .../reduce`` would (its stored document, the catalog and
EOP upload in use) and written by :mod:`starcal.reductions.tpoint_export`.
"""

from __future__ import annotations

from fastapi import APIRouter, Request
from fastapi.responses import PlainTextResponse

from ...services import pointing as service
from ..deps import CurrentUser, DbSession
from ..errors import ERROR_RESPONSES
from ..params import PathId

router = APIRouter(prefix="/api/v1/exports", tags=["exports"], responses=ERROR_RESPONSES)


@router.get("/sessions/{session_id}.tpoint", response_class=PlainTextResponse,
            responses={200: {"content": {"text/plain": {"schema": {"type": "string"}}},
                             "description": "TPOINT ALTAZ file (south = 0°, east = 90°)"}})
def session_tpoint(session_id: PathId, request: Request, who: CurrentUser,
                   db: DbSession) -> PlainTextResponse:
    """The session's face-left time-angle points: computed observed place, then the reading."""
    text, sid = service.tpoint_file(request.app.state, db, session_id)
    return PlainTextResponse(text, headers={
        "Content-Disposition": f'attachment; filename="session-{sid}.tpoint"'})
