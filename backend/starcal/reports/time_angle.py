"""The time-angle report (``method: time_angle``): mean residuals ΔA·cos E and ΔE over the sightings."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field

from .common import ReportBase


class TimeAngleReport(ReportBase):
    method: Literal["time_angle"]
    mean_daz_cos_el_arcsec: float | None
    mean_del_arcsec: float | None
    sigma_daz_cos_el_arcsec: float | None = None
    sigma_del_arcsec: float | None = None
    n: int = Field(ge=0, description="Sightings used")
    sightings: list[dict[str, Any]] = Field(default_factory=list, description="One row per sighting")
    site: dict[str, Any] | None = None
