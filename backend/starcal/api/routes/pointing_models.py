"""Pointing models stored per instrument, and applying one by reference.

``POST /api/v1/instruments/{id}/pointing-models`` (supervisors) keeps a model: typed in
(``{name, terms, errors?}``) or the report of ``POST /api/v1/pointing/fit``
(``{name, fit}``: terms, errors, sky RMS and n come from it, the whole report is kept).
``GET /api/v1/instruments/{id}/pointing-models`` lists them newest first,
``GET /api/v1/pointing-models/{id}`` gives one with its fit report.

Applying by reference: ``pointing_model_id`` in ``POST /api/v1/pointing/correct`` and in
the options of ``POST /api/v1/sessions/{id}/reduce`` (arc-length sessions) — resolved
in :mod:`starcal.api.stored_pointing_models` (``resolve``, ``apply_to_options``,
``record_in_report``), shared with the routers that reduce.
"""

from __future__ import annotations

import math
from datetime import datetime
from typing import Any

from fastapi import APIRouter
from pydantic import Field

from ...db import models as m
from ...db import repo
from ...errors import InputError
from ...reductions import pointing_session as ps
from ..deps import CurrentUser, DbSession, Supervisor, commit
from ..errors import ERROR_RESPONSES, ApiError
from ..schemas import MAX_ID, Out, PathId, Strict
from ..stored_pointing_models import (  # noqa: F401  (applying by reference: the shared module)
    OPTION,
    apply_to_document,
    apply_to_options,
    provenance,
    record_in_report,
    resolve,
)
from ._common import get_or_404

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


def _from_fit(fit: dict[str, Any]) -> dict[str, Any]:
    """The columns a fit report gives: terms, errors, sky RMS, n, source (fields ``fit.*``)."""
    if fit.get("method", "pointing_model") != "pointing_model":
        raise InputError(f"not a pointing-model fit report (method {fit.get('method')!r}): send the "
                         "answer of POST /api/v1/pointing/fit", "fit.method")
    terms = ps.check_model(fit.get("terms"), "fit.terms")
    rms = fit.get("sky_rms_arcsec")
    if rms is not None and (isinstance(rms, bool) or not isinstance(rms, int | float)
                            or not math.isfinite(rms) or rms < 0):
        raise InputError("must be a finite, non-negative number of arcseconds", "fit.sky_rms_arcsec")
    n = fit.get("n")
    if n is not None and (isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= MAX_ID):
        raise InputError("must be the number of points fitted (a positive integer)", "fit.n")
    src = fit.get("source") if isinstance(fit.get("source"), dict) else {}
    if src.get("kind") == "tpoint":
        caption = str(src.get("caption") or "").strip()
        source = f"tpoint file: {caption}" if caption else "tpoint file"
    elif src.get("kind") == "time_angle":
        sid = src.get("session_id")
        source = f"session {sid}" if isinstance(sid, int) else "time-angle document"
    else:
        source = "fit"
    return {"terms": terms, "errors": ps.check_errors(fit.get("errors"), "fit.errors", terms),
            "sky_rms_arcsec": None if rms is None else float(rms), "n_points": n, "source": source[:200]}


@router.post("/instruments/{instrument_id}/pointing-models", response_model=PointingModelOut,
             status_code=201)
def create_pointing_model(instrument_id: PathId, body: PointingModelIn, who: Supervisor,
                          db: DbSession) -> PointingModelOut:
    """Keep a model for the instrument: ``{name, terms, errors?}`` or ``{name, fit}``."""
    inst = get_or_404(db, m.Instrument, instrument_id, "instrument")
    if body.fit is not None:
        for key in ("terms", "errors"):
            if getattr(body, key) is not None:
                raise ApiError(422, f"give either fit (a fit report: its {key} are kept) or terms, "
                                    "not both", key)
        values = _from_fit(body.fit)
    elif body.terms is not None:
        terms = ps.check_model(body.terms, "terms")
        values = {"terms": terms, "errors": ps.check_errors(body.errors, "errors", terms),
                  "sky_rms_arcsec": None, "n_points": None, "source": "manual"}
    else:
        raise ApiError(422, "give terms ({term: arcsec}) or fit (the report of POST /api/v1/pointing/fit)",
                       "terms")
    if body.source:
        values["source"] = body.source
    row = repo.create_pointing_model(db, who, inst, name=body.name, fit_report=body.fit, **values)
    commit(db)
    return _out(row)


@router.get("/instruments/{instrument_id}/pointing-models", response_model=list[PointingModelSummary])
def list_pointing_models(instrument_id: PathId, who: CurrentUser,
                         db: DbSession) -> list[PointingModelSummary]:
    """The instrument's models, newest first (fit reports left out: GET one by id for it)."""
    get_or_404(db, m.Instrument, instrument_id, "instrument")
    return [_summary(r) for r in repo.list_pointing_models(db, instrument_id)]


@router.get("/pointing-models/{model_id}", response_model=PointingModelOut)
def get_pointing_model(model_id: PathId, who: CurrentUser, db: DbSession) -> PointingModelOut:
    return _out(get_or_404(db, m.PointingModel, model_id, "pointing model"))
