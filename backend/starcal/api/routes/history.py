"""History of the supervisor review: per instrument and per observer, over time, with the two
verdicts of each session (in specification, in statistical control).

The rows come from :mod:`starcal.db.history`, the statistics from
:mod:`starcal.services.history` (where the verdicts are described).
"""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Path, Query
from fastapi.responses import JSONResponse

from ... import reporting
from ...ranges import MAX_ID
from ...schemas.views import (
    FacetsOut,
    HistoryCampaignsOut,
    HistoryExpiryOut,
    HistoryPersonalEquationOut,
    HistoryPointingOut,
    HistorySummaryOut,
    SessionVerdictsOut,
)
from ...services import history as service
from ...standards import control as robust
from ..deps import CurrentUser, DbSession
from ..errors import ERROR_RESPONSES
from ..filters import HistoryFilters, Now, WarnDays
from ..responses import FastJSONResponse

router = APIRouter(prefix="/api/v1/history", tags=["history"], responses=ERROR_RESPONSES)

@router.get("/pointing", response_model=HistoryPointingOut,
            summary="Pointing error Δ and σ per instrument over time, with both verdicts")
def get_pointing(flt: HistoryFilters, db: DbSession, _user: CurrentUser) -> JSONResponse:
    return FastJSONResponse(service.pointing(db, flt))


@router.get("/personal-equation", response_model=HistoryPersonalEquationOut,
            summary="Personal equations per observer and instrument over time")
def get_personal_equation(flt: HistoryFilters, db: DbSession, _user: CurrentUser, now: Now = None,
                          warn_days: WarnDays = reporting.DEFAULT_WARN_DAYS) -> JSONResponse:
    return FastJSONResponse(service.personal_equation(db, flt, now, warn_days))


@router.get("/campaigns", response_model=HistoryCampaignsOut,
            summary="Pre/post campaign personal-equation pairs and their change")
def get_campaigns(flt: HistoryFilters, db: DbSession, _user: CurrentUser) -> JSONResponse:
    return FastJSONResponse(service.campaigns(db, flt))


@router.get("/expiry", response_model=HistoryExpiryOut,
            summary="Validity (12 months) of each observer × instrument calibration")
def get_expiry(flt: HistoryFilters, db: DbSession, _user: CurrentUser, now: Now = None,
               warn_days: WarnDays = reporting.DEFAULT_WARN_DAYS) -> JSONResponse:
    return FastJSONResponse(service.expiry(db, flt, now, warn_days))


@router.get("/summary", response_model=HistorySummaryOut,
            summary="Is this instrument in specification and in statistical control? "
                                "Is this observer's dλ stable?")
def get_summary(flt: HistoryFilters, db: DbSession, _user: CurrentUser, now: Now = None,
                warn_days: WarnDays = reporting.DEFAULT_WARN_DAYS) -> JSONResponse:
    """Two verdicts on the latest session of each series (:func:`starcal.services.history.summary`)."""
    return FastJSONResponse(service.summary(db, flt, now, warn_days))


@router.get("/sessions/{session_id}", response_model=SessionVerdictsOut,
            summary="The two verdicts of one session (any status)")
def get_session_verdicts(session_id: Annotated[int, Path(ge=1, le=MAX_ID)], db: DbSession, _user: CurrentUser,
                         now: Now = None,
                         min_reference: int = Query(robust.DEFAULT_MIN_REFERENCE, ge=3, le=1000),
                         ) -> JSONResponse:
    """What the history says of this session's newest reduction: ``spec`` against the
    instrument's limits and ``control`` against the other approved sessions."""
    return FastJSONResponse(service.session_verdicts(db, session_id, now, min_reference))


@router.get("/facets", response_model=FacetsOut,
            summary="Instruments, observers and sites that have sessions, for the filters")
def get_facets(db: DbSession, _user: CurrentUser) -> JSONResponse:
    return FastJSONResponse(service.facets(db))
