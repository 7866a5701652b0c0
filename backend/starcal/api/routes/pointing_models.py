"""Pointing models stored per instrument, and applying one by reference.

``POST /api/v1/instruments/{id}/pointing-models`` (supervisors) keeps a model: typed in
(``{name, terms, errors?}``) or the report of ``POST /api/v1/pointing/fit``
(``{name, fit}``: terms, errors, sky RMS and n come from it, the whole report is kept).
``GET /api/v1/instruments/{id}/pointing-models`` lists them newest first,
``GET /api/v1/pointing-models/{id}`` gives one with its fit report.

Applying by reference: ``pointing_model_id`` in ``POST /api/v1/pointing/correct`` and in
the options of ``POST /api/v1/sessions/{id}/reduce`` (arc-length sessions) — resolved
in :mod:`starcal.services.pointing_models` (``resolve``, ``apply_to_options``,
``record_in_report``), shared with the routers that reduce.
"""

from __future__ import annotations

from datetime import datetime
from typing import Any

from fastapi import APIRouter
from pydantic import Field

from ...db import models as m
from ...schemas import Out, Strict
from ...services import pointing as service
from ..deps import CurrentUser, DbSession, Supervisor
from ..errors import ERROR_RESPONSES
from ..params import PathId

router = APIRouter(prefix="/api/v1", tags=["pointing models"], responses=ERROR_RESPONSES)



class PointingModelIn(Strict):
    name: str = Field(min_length=1, max_length=200, description="e.g. 'MMT 2021-08-21, six terms'")
    terms: dict[str, float] | None = Field(default=None, description="{term: arcsec} (typed in)")
    errors: dict[str, float | None] | None = Field(default=None, description="{term: sigma_arcsec}")
    fit: dict[str, Any] | None = Field(default=None, description="The report of POST /api/v1/pointing/fit")
    source: str | None = Field(default=None, max_length=200,
                               description="Where it comes from; default 'manual', or from the fit")


class PointingModelSummary(Out):
    id: int
    instrument_id: int
    name: str
    terms: dict[str, float]
    errors: dict[str, float | None] | None
    sky_rms_arcsec: float | None
    n_points: int | None
    source: str
    created_by_id: int | None
    created_at: datetime
    has_fit_report: bool = False


class PointingModelOut(PointingModelSummary):
    fit_report: dict[str, Any] | None


def _summary(row: m.PointingModel) -> PointingModelSummary:
    out = PointingModelSummary.model_validate(row)
    out.has_fit_report = row.fit_report is not None
    return out


def _out(row: m.PointingModel) -> PointingModelOut:
    out = PointingModelOut.model_validate(row)
    out.has_fit_report = row.fit_report is not None
    return out


@router.post("/instruments/{instrument_id}/pointing-models", response_model=PointingModelOut,
             status_code=201)
def create_pointing_model(instrument_id: PathId, body: PointingModelIn, who: Supervisor,
                          db: DbSession) -> PointingModelOut:
    """Keep a model for the instrument: ``{name, terms, errors?}`` or ``{name, fit}``."""
    return _out(service.create_model(db, who, instrument_id, body))


@router.get("/instruments/{instrument_id}/pointing-models", response_model=list[PointingModelSummary])
def list_pointing_models(instrument_id: PathId, who: CurrentUser,
                         db: DbSession) -> list[PointingModelSummary]:
    """The instrument's models, newest first (fit reports left out: GET one by id for it)."""
    return [_summary(r) for r in service.list_models(db, instrument_id)]


@router.get("/pointing-models/{model_id}", response_model=PointingModelOut)
def get_pointing_model(model_id: PathId, who: CurrentUser, db: DbSession) -> PointingModelOut:
    return _out(service.get_model(db, model_id))
