"""Instruments (phototheodolite, total station, theodolite, ...): supervisors register them.

An instrument carries its own specification (``arc_*``, ``ta_*``, ``pe_*`` limits, all
optional), against which the history judges each session "in specification".
"""

from __future__ import annotations

from fastapi import APIRouter, Response

from ...db import models as m
from ...db import registers
from ...schemas import InstrumentIn, InstrumentOut, InstrumentPatch
from ...services import registers as service
from ...services.common import get_or_404
from ..deps import CurrentUser, DbSession, Supervisor
from ..errors import ERROR_RESPONSES
from ..params import PathId

router = APIRouter(prefix="/api/v1/instruments", tags=["instruments"], responses=ERROR_RESPONSES)


@router.get("", response_model=list[InstrumentOut])
def list_instruments(who: CurrentUser, db: DbSession) -> list[m.Instrument]:
    return list(registers.list_rows(db, m.Instrument))


@router.post("", response_model=InstrumentOut, status_code=201)
def create_instrument(body: InstrumentIn, who: Supervisor, db: DbSession) -> m.Instrument:
    return service.create_instrument(db, who, body.model_dump())


@router.get("/{instrument_id}", response_model=InstrumentOut)
def get_instrument(instrument_id: PathId, who: CurrentUser, db: DbSession) -> m.Instrument:
    return get_or_404(db, m.Instrument, instrument_id, "instrument")


@router.patch("/{instrument_id}", response_model=InstrumentOut)
def patch_instrument(instrument_id: PathId, body: InstrumentPatch, who: Supervisor,
                     db: DbSession) -> m.Instrument:
    return service.patch_instrument(db, who, instrument_id, body.model_dump(exclude_unset=True))


@router.delete("/{instrument_id}", status_code=204, response_model=None,
               responses={204: {"description": "Deleted"}})
def delete_instrument(instrument_id: PathId, who: Supervisor, db: DbSession) -> Response:
    """Delete an instrument no session, campaign or pointing model refers to (audited)."""
    service.delete_register_row(db, who, m.Instrument, instrument_id)
    return Response(status_code=204)
