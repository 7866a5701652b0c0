"""The arc-length report (``method: arc_length``): pointing error Δ and σ over Polaris-star pairs."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field

from .common import ReportBase


class ArcLengthReport(ReportBase):
    method: Literal["arc_length"]
    mode: str | None = None
    pointing_error_arcsec: float | None = Field(description="Mean arc difference Δ over the pairs")
    sigma_arcsec: float | None = Field(default=None, description="Sample σ of the pair differences")
    n_pairs: int = Field(ge=0)
    sigma_of_mean_arcsec: float | None = None
    pairs: list[dict[str, Any]] = Field(default_factory=list, description="One row per pair")
    rejected_pairs: list[dict[str, Any]] = Field(default_factory=list)
    options: dict[str, Any] | None = None
    site: dict[str, Any] | None = None
    pointing_model: dict[str, Any] | None = None
