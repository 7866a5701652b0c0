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

from fastapi import APIRouter, Request
from pydantic import BaseModel, Field, model_validator

from ...ranges import ELEVATION_DEG_RANGE, MAX_ID
from ...reductions import pointing_model as pm
from ...schemas import Strict
from ...services import pointing as service
from ..deps import CurrentUser, DbSession
from ..errors import ERROR_RESPONSES

router = APIRouter(prefix="/api/v1/pointing", tags=["pointing"], responses=ERROR_RESPONSES)

Term = Literal["IA", "IE", "CA", "NPAE", "AN", "AW", "TF", "TX", "HECE"]


class PointingFitIn(Strict):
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


class PointingCorrectIn(Strict):
    model: dict[str, float] | None = Field(default=None,
                                           description="{term: arcsec}, e.g. a fit report's terms")
    pointing_model_id: int | None = Field(default=None, ge=1, le=MAX_ID,
                                          description="A stored model (instead of model)")
    azimuth_deg: list[float] = Field(min_length=1, max_length=100_000,
                                     description="Readings as read, north through east")
    elevation_deg: list[Annotated[float, Field(**ELEVATION_DEG_RANGE.bounds)]] = Field(min_length=1,
                                                                                   max_length=100_000)


class PointingCorrectOut(BaseModel):
    azimuth_deg: list[float]
    elevation_deg: list[float]
    model: dict[str, float]
    pointing_model_id: int | None = None
    pointing_model_name: str | None = None


@router.post("/fit", response_model=dict[str, Any])
def fit(body: PointingFitIn, request: Request, who: CurrentUser, db: DbSession) -> dict:
    """Fit the model; the report equals ``starcal pointing fit --json``. Nothing is stored."""
    return service.fit(request.app.state, db, body)


@router.post("/correct", response_model=PointingCorrectOut)
def correct(body: PointingCorrectIn, who: CurrentUser, db: DbSession) -> PointingCorrectOut:
    """Readings corrected by a model (raw → ideal), arrays in, arrays out: the model inline
    (``model``) or stored (``pointing_model_id``), exactly one of them."""
    return PointingCorrectOut(**service.correct(db, body.model, body.pointing_model_id, body.azimuth_deg,
                                                body.elevation_deg))
