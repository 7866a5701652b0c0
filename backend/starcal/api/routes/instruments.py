"""Instruments (phototheodolite, total station, theodolite, ...): supervisors register them.

An instrument carries its own specification (``arc_*``, ``ta_*``, ``pe_*`` limits, all
optional), against which the history judges each session "in specification".
"""

from __future__ import annotations

from fastapi import APIRouter
from sqlalchemy import select

from ...db import models as m
from ...db import repo
from ...db.base import utcnow
from ..deps import CurrentUser, DbSession, Supervisor, commit
from ..errors import ERROR_RESPONSES, conflict
from ..schemas import INSTRUMENT_LIMIT_FIELDS, InstrumentIn, InstrumentOut, InstrumentPatch, PathId
from ._common import get_or_404

router = APIRouter(prefix="/api/v1/instruments", tags=["instruments"], responses=ERROR_RESPONSES)


@router.get("", response_model=list[InstrumentOut])
def list_instruments(who: CurrentUser, db: DbSession) -> list[m.Instrument]:
    return list(db.scalars(select(m.Instrument).order_by(m.Instrument.id)))


@router.post("", response_model=InstrumentOut, status_code=201)
def create_instrument(body: InstrumentIn, who: Supervisor, db: DbSession) -> m.Instrument:
    if db.scalar(select(m.Instrument).where(m.Instrument.serial == body.serial)) is not None:
        raise conflict(f"an instrument with serial {body.serial!r} exists", "serial")
    row = repo.create(db, who, m.Instrument(**body.model_dump(), created_at=utcnow()))
    commit(db)
    return row


@router.get("/{instrument_id}", response_model=InstrumentOut)
def get_instrument(instrument_id: PathId, who: CurrentUser, db: DbSession) -> m.Instrument:
    return get_or_404(db, m.Instrument, instrument_id, "instrument")


@router.patch("/{instrument_id}", response_model=InstrumentOut)
def patch_instrument(instrument_id: PathId, body: InstrumentPatch, who: Supervisor,
                     db: DbSession) -> m.Instrument:
    row = get_or_404(db, m.Instrument, instrument_id, "instrument")
    changes = {k: v for k, v in body.model_dump(exclude_unset=True).items()
               if v is not None or k in INSTRUMENT_LIMIT_FIELDS}
    repo.update(db, who, row, changes)
    commit(db)
    return row
