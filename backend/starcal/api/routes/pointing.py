"""``/api/v1/pointing``: fit a TPOINT-style pointing model, correct readings by a model.

``POST /fit`` takes exactly one source — a TPOINT ALTAZ file's text (``tpoint``), a
time-angle exchange document (``document``) or a stored session (``session_id``) — and
answers the report of ``starcal pointing fit --json`` (terms, errors, correlations, sky
RMS, population SD, exclusions, residuals before and after the fit). Nothing is stored:
the caller keeps ``excluded`` and sends it back, so an excluded point stays out of every
refit until the caller restores it (``POST /api/v1/instruments/{id}/pointing-models`` keeps
a report for an instrument). ``POST /correct`` corrects arrays of readings by a model given
inline or by a stored one's id.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

import numpy as np
from fastapi import APIRouter, Request
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator
from sqlalchemy.orm import Session
from starlette.concurrency import run_in_threadpool

from ...db import models as m
from ...db import repo
from ...errors import InputError
from ...exchange import Document, parse_document, problems_from_validation
from ...reductions import pointing_model as pm
from ...reductions import pointing_session as ps
from .. import stored_pointing_models as pointing_models
from ..deps import CurrentUser, DbSession
from ..errors import ERROR_RESPONSES, ApiError
from ..schemas import MAX_ID
from ._common import end_lookups, get_or_404, jsonable, reduction_context

router = APIRouter(prefix="/api/v1/pointing", tags=["pointing"], responses=ERROR_RESPONSES)

Term = Literal["IA", "IE", "CA", "NPAE", "AN", "AW", "TF", "TX", "HECE"]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


class PointingFitIn(_Strict):
    tpoint: str | None = Field(default=None, max_length=2_000_000,
                               description="Text of a TPOINT ALTAZ file")
    document: dict[str, Any] | None = Field(default=None,
                                            description="Exchange document, method time_angle")
    session_id: int | None = Field(default=None, description="A stored time-angle session")
    terms: list[Term] = Field(default_factory=lambda: list(pm.BASIC_TERMS), min_length=1)
    excluded: list[int] | None = Field(
        default=None, description="Point indices (as in the report) left out; for sessions the "
        "default leaves out face-right readings")
    fixed: dict[Term, float] = Field(default_factory=dict,
                                     description="Terms held at these values (arcsec), not fitted")
    iterate: bool = Field(default=False, description="Drop the worst point beyond clip_sigma, refit")
    clip_sigma: float = Field(default=3.0, ge=0.5, le=100)
    correlation_limit: float = Field(default=0.95, gt=0.5, lt=1)
    azimuth_convention: Literal["south0_east90", "south0_west90", "north0_east90"] | None = None

    @model_validator(mode="after")
    def _one_source(self) -> PointingFitIn:
        given = [k for k in ("tpoint", "document", "session_id") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError("give exactly one of tpoint (file text), document (time-angle exchange "
                             f"document) or session_id; got {', '.join(given) or 'none'}")
        if "terms" not in self.model_fields_set:  # the basic six, less those held fixed
            self.terms = [t for t in pm.BASIC_TERMS if t not in self.fixed]
        return self


class PointingCorrectIn(_Strict):
    model: dict[str, float] | None = Field(default=None,
                                           description="{term: arcsec}, e.g. a fit report's terms")
    pointing_model_id: int | None = Field(default=None, ge=1, le=MAX_ID,
                                          description="A stored model (instead of model)")
    azimuth_deg: list[float] = Field(min_length=1, max_length=100_000,
                                     description="Readings as read, north through east")
    elevation_deg: list[Annotated[float, Field(ge=-90, le=90)]] = Field(min_length=1, max_length=100_000)


class PointingCorrectOut(BaseModel):
    azimuth_deg: list[float]
    elevation_deg: list[float]
    model: dict[str, float]
    pointing_model_id: int | None = None
    pointing_model_name: str | None = None


def _session_document(request: Request, db: Session, session_id: int) -> tuple[Document, Any]:
    s = get_or_404(db, m.ObservationSession, session_id, "session")
    sightings = repo.list_sightings(db, s.id)
    if not sightings:
        raise ApiError(422, "the session has no sightings yet", "session_id")
    raw = repo.session_document(db, s, sightings)
    try:
        doc = Document.model_validate(raw)
    except ValidationError as exc:
        raise InputError.collect(problems_from_validation(exc)) from None
    return doc, reduction_context(request, db, s.catalog_id)


def _fit(body: PointingFitIn, doc: Document | None, ctx) -> dict:
    common = {"iterate": body.iterate, "clip_sigma": body.clip_sigma,
              "correlation_limit": body.correlation_limit, "fixed": body.fixed}
    if body.tpoint is not None:
        return ps.fit_tpoint_text(body.tpoint, body.terms, excluded=body.excluded or (),
                                  azimuth_convention=body.azimuth_convention, **common)
    return ps.fit_document(doc, ctx, body.terms, excluded=body.excluded, **common)


@router.post("/fit", response_model=dict[str, Any])
async def fit(body: PointingFitIn, request: Request, who: CurrentUser, db: DbSession) -> dict:
    """Fit the model; the report equals ``starcal pointing fit --json``. Nothing is stored."""
    doc, ctx = None, None
    if body.document is not None:
        try:
            doc = parse_document(body.document)
        except InputError as exc:
            for p in exc.problems:
                p.field = f"document.{p.field}" if p.field else "document"
            raise
        ctx = reduction_context(request, db, None)
    elif body.session_id is not None:
        doc, ctx = _session_document(request, db, body.session_id)
    end_lookups(db)
    report = await run_in_threadpool(_fit, body, doc, ctx)
    if body.session_id is not None:  # so a model stored from this report can say where it came from
        report["source"]["session_id"] = body.session_id
    return jsonable(report)


@router.post("/correct", response_model=PointingCorrectOut)
def correct(body: PointingCorrectIn, who: CurrentUser, db: DbSession) -> PointingCorrectOut:
    """Readings corrected by a model (raw → ideal), arrays in, arrays out: the model inline
    (``model``) or stored (``pointing_model_id``), exactly one of them."""
    if (body.model is None) == (body.pointing_model_id is None):
        raise ApiError(422, "give exactly one of model ({term: arcsec}) or pointing_model_id (a stored "
                            "model)", "pointing_model_id" if body.model is not None else "model")
    if len(body.azimuth_deg) != len(body.elevation_deg):
        raise ApiError(422, f"{len(body.azimuth_deg)} azimuths but {len(body.elevation_deg)} "
                            "elevations: give one of each per reading", "elevation_deg")
    stored = None
    if body.pointing_model_id is not None:
        stored = pointing_models.resolve(db, body.pointing_model_id, "pointing_model_id")
        model = ps.check_model(stored.terms, "pointing_model_id")
    else:
        model = ps.check_model(body.model, "model")
    az, el = pm.correct_readings(np.radians(body.azimuth_deg), np.radians(body.elevation_deg), model)
    bad = np.flatnonzero(~(np.isfinite(az) & np.isfinite(el)))
    if bad.size:
        raise ApiError(422, "the model diverges at this elevation (tan E, sec E near the zenith): "
                            "correct readings below 89.9°", f"elevation_deg[{int(bad[0])}]")
    return PointingCorrectOut(azimuth_deg=np.degrees(az).tolist(), elevation_deg=np.degrees(el).tolist(),
                              model=model, pointing_model_id=stored.id if stored else None,
                              pointing_model_name=stored.name if stored else None)
