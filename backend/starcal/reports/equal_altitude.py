"""The equal-altitude report (``method: equal_altitude``): the position and the personal equation."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field

from .common import Open, ReportBase


class RuleSetRef(Open):
    name: str
    grade: int | None = None


class EqualAltitudeReport(ReportBase):
    method: Literal["equal_altitude"]
    latitude_deg: float | None = None
    longitude_deg: float | None = None
    personal_equation_s: float | None = Field(default=None, description="Known minus observed longitude, s")
    sigma_personal_equation_s: float | None = None
    n_groups: int = Field(ge=0)
    sigma_longitude_s: float | None = None
    sigma_latitude_arcsec: float | None = None
    groups: list[dict[str, Any]] = Field(default_factory=list, description="One row per group")
    rule_set: RuleSetRef | None = None
    passed: bool | None = None
    grade: int | str | None = None
