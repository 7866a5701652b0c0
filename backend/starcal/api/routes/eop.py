"""Earth-orientation uploads: IERS finals2000A / Bulletin A files kept in the database.

Every upload is checked (astropy can read it; :mod:`starcal.astro.eop_checks` finds it
plausible, or the answer names the line) and stored with its SHA-256; the upload activated
last is the one every reduction uses, in every app process on the database
(:mod:`starcal.db.eop_store`). An admin may activate an earlier upload (a rollback). The
active upload is also installed in ``settings.eop_dir`` for the offline commands.
"""

from __future__ import annotations

from pathlib import Path

from fastapi import APIRouter, Request

from ...db import eop_store
from ...db import models as m
from ...schemas import EopUploadIn, EopUploadOut
from ...services.common import commit, get_or_404
from ..deps import Admin, CurrentUser, DbSession, Supervisor
from ..errors import ERROR_RESPONSES, ApiError
from ..params import PathId

router = APIRouter(prefix="/api/v1/eop", tags=["eop"], responses=ERROR_RESPONSES)


def _out(row: m.EopUpload, active: m.EopUpload | None) -> EopUploadOut:
    out = EopUploadOut.model_validate(row)
    out.active = active is not None and active.id == row.id
    return out


@router.get("", response_model=list[EopUploadOut])
def list_uploads(who: CurrentUser, db: DbSession) -> list[EopUploadOut]:
    """Every upload, newest first; ``active`` marks the one in use."""
    active = eop_store.active_upload(db)
    return [_out(r, active) for r in eop_store.list_uploads(db)]


@router.post("", response_model=EopUploadOut, status_code=201)
def upload(body: EopUploadIn, request: Request, who: Supervisor, db: DbSession) -> EopUploadOut:
    """Check, store and activate an IERS file; an unreadable or implausible one is refused (422)."""
    name = Path(body.filename).name
    if name in ("", ".", ".."):
        raise ApiError(422, "give the file's own name, e.g. finals2000A.data", "filename")
    row = eop_store.receive(db, who, name, body.content)
    commit(db)
    eop_store.install(row, request.app.state.settings.eop_dir)
    return _out(row, row)


@router.post("/{upload_id}/activate", response_model=EopUploadOut)
def activate(upload_id: PathId, request: Request, who: Admin, db: DbSession) -> EopUploadOut:
    """Put an earlier upload back in use (admins; audited with the upload it replaces)."""
    row = get_or_404(db, m.EopUpload, upload_id, "EOP upload")
    eop_store.activate(db, who, row)
    commit(db)
    eop_store.install(row, request.app.state.settings.eop_dir)
    return _out(row, row)
