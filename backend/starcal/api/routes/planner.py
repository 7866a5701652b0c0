"""Observing plans for the field app and the server clock it measures its offset against.

- ``GET /api/v1/time`` (no credentials): the server's UTC, for the tablet's clock offset.
- ``POST /api/v1/planner`` (body) and ``GET /api/v1/planner`` (query parameters): an
  arc-length or equal-altitude plan from :mod:`starcal.planning`. The answer carries the
  stars it names (RA/Dec of date, magnitude) so the tablet keeps that catalog subset offline,
  and, for equal altitude, the rule set's group limits the app warns against. The arc-length
  plan carries an ``ephemeris`` (topocentric unrefracted Az/El of Polaris and each planned
  star every 60 s, with the refraction model's inputs), from which the tablet computes
  provisional pair residuals offline. Both plans use the EOP upload in use (the database's), as reductions do.
"""

from __future__ import annotations

import time
from datetime import UTC, datetime
from typing import Annotated, Literal

from astropy.time import Time
from fastapi import APIRouter, Depends, Query, Request
from pydantic import BaseModel, ConfigDict, Field, field_validator

from ...astro.places import Site
from ...astro.refraction import Meteo, standard_atmosphere
from ...exchange import UtcInstant
from ...planning import (
    ArcPlanOptions,
    EqualAltitudePlanOptions,
    plan_arc_length,
    plan_equal_altitude,
)
from ...ranges import (
    HEIGHT_M_RANGE,
    LATITUDE_DEG_RANGE,
    LONGITUDE_DEG_RANGE,
    PRESSURE_HPA_RANGE,
    RELATIVE_HUMIDITY_RANGE,
    TEMPERATURE_C_RANGE,
)
from ...schemas import Strict
from ...services.context import end_lookups, eop_in_use
from ...standards import DEFAULT_RULE_SET, load_rule_set
from ..deps import DbSession, current_principal
from ..errors import ERROR_RESPONSES

router = APIRouter(prefix="/api/v1", tags=["planner"])

#: the rule ids of an equal-altitude group the field app counts against
GROUP_RULES = (
    "sightings_per_star_min", "sightings_per_star_max", "stars_per_group_min", "stars_per_group_max",
    "sightings_per_group_min", "group_duration_max", "unit_weight_rms_max",
)


class TimeOut(BaseModel):
    utc: str = Field(description="Server UTC, ISO 8601 with microseconds")
    unix_ms: float = Field(description="Server time, ms since 1970-01-01 UTC")


@router.get("/time", response_model=TimeOut)
def server_time() -> TimeOut:
    """The server's clock, read as late as possible (the tablet takes the fastest round trip)."""
    now_ns = time.time_ns()
    utc = datetime.fromtimestamp(now_ns / 1e9, tz=UTC).isoformat(timespec="microseconds")
    return TimeOut(utc=utc.replace("+00:00", "Z"), unix_ms=now_ns / 1e6)


class PlanIn(Strict):
    """A plan's inputs (the body of ``POST``): strict like every input model, unknown fields
    refused naming the field."""

    method: Literal["arc_length", "equal_altitude"]
    latitude_deg: float = Field(**LATITUDE_DEG_RANGE.bounds)
    longitude_deg: float = Field(**LONGITUDE_DEG_RANGE.bounds, description="East +")
    height_m: float = Field(default=0.0, **HEIGHT_M_RANGE.bounds)
    start_utc: UtcInstant | None = Field(default=None, description="Default: now")
    window_s: float = Field(default=3600.0, ge=60, le=6 * 3600)
    n_stars: int | None = Field(default=None, ge=1, le=60, description="Default 12 (arc) / 14 (equal alt.)")
    max_mag: float | None = Field(default=None, ge=-2, le=6.5)
    # arc length
    min_elevation_deg: float = Field(default=15.0, ge=0, le=89)
    max_elevation_deg: float = Field(default=70.0, ge=1, le=89)
    far_from_polaris: bool = False
    long_tolerance_s: float = Field(default=120.0, ge=1, le=1800)
    # equal altitude
    altitude_deg: float = Field(default=45.0, ge=10, le=80)
    min_gap_s: float = Field(default=150.0, ge=0, le=1800)
    temperature_c: float | None = Field(default=None, **TEMPERATURE_C_RANGE.bounds)
    pressure_hpa: float | None = Field(default=None, **PRESSURE_HPA_RANGE.bounds)
    relative_humidity: float | None = Field(default=None, **RELATIVE_HUMIDITY_RANGE.bounds)
    grade: Literal[1, 2] = 2
    rule_set: str | None = None

    @field_validator("start_utc")
    @classmethod
    def _aware(cls, value: datetime | None) -> datetime | None:
        if value is not None and value.tzinfo is None:
            raise ValueError("give the time zone: UTC instants end in 'Z' or '+00:00'")
        return value


class PlanQuery(PlanIn):
    """The same inputs as query parameters (``GET``): text read as numbers, unknown ones refused."""

    model_config = ConfigDict(strict=False)


def _plan(body: PlanIn, eop_dir=None) -> dict:
    site = Site(body.latitude_deg, body.longitude_deg, body.height_m)
    start = (body.start_utc or datetime.now(UTC)).astimezone(UTC).replace(tzinfo=None)
    t0 = Time(start, scale="utc")
    if body.method == "arc_length":
        opts = ArcPlanOptions(
            min_elevation_deg=body.min_elevation_deg, max_elevation_deg=body.max_elevation_deg,
            n_stars=body.n_stars or 12, max_mag=4.0 if body.max_mag is None else body.max_mag,
            window_s=body.window_s, far_from_polaris=body.far_from_polaris,
            long_tolerance_s=body.long_tolerance_s,
        )
        return plan_arc_length(site, t0, opts, eop_dir=eop_dir)
    p_std, t_std = standard_atmosphere(body.height_m)
    meteo = Meteo(
        float(p_std) if body.pressure_hpa is None else body.pressure_hpa,
        float(t_std) if body.temperature_c is None else body.temperature_c,
        0.5 if body.relative_humidity is None else body.relative_humidity,
    )
    opts = EqualAltitudePlanOptions(
        altitude_deg=body.altitude_deg, n_stars=body.n_stars or 14,
        max_mag=5.0 if body.max_mag is None else body.max_mag, window_s=body.window_s,
        min_gap_s=body.min_gap_s,
    )
    plan = plan_equal_altitude(site, t0, opts, meteo=meteo, eop_dir=eop_dir)
    rules = load_rule_set(body.rule_set or DEFAULT_RULE_SET, body.grade, field="rule_set")
    plan["rule_set"] = rules.describe()
    plan["rules"] = {
        r.id: {"limit": r.limit, "unit": r.unit, "text": r.text}
        for r in rules.rules if r.id in GROUP_RULES and not isinstance(r.limit, dict)
    }
    return plan


@router.post("/planner", responses=ERROR_RESPONSES)
def plan_post(body: PlanIn, request: Request, db: DbSession, who=Depends(current_principal)) -> dict:
    """A plan for the body's site and start (see :mod:`starcal.planning`)."""
    return _plan(body, _eop_dir(request, db))


@router.get("/planner", responses=ERROR_RESPONSES)
def plan_get(params: Annotated[PlanQuery, Query()], request: Request, db: DbSession,
             who=Depends(current_principal)) -> dict:
    """The same plan from query parameters (cacheable by URL in the service worker)."""
    return _plan(params, _eop_dir(request, db))


def _eop_dir(request: Request, db: DbSession):
    """The directory of the EOP upload in use, the database's as for reductions (None: the
    bundled table); the lookup's transaction ends before the plan is computed."""
    _upload, eop_dir = eop_in_use(request.app.state, db)
    end_lookups(db)
    return eop_dir
