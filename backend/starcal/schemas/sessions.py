"""Sessions, sightings, reductions and the audit trail."""

from __future__ import annotations

from datetime import datetime
from typing import Any, Literal

from pydantic import Field, field_validator

from ..exchange import EopIn, SiteIn, UtcInstant
from ..ranges import (
    MAX_ID,
    PRESSURE_HPA_RANGE,
    RELATIVE_HUMIDITY_RANGE,
    TEMPERATURE_C_RANGE,
    WAVELENGTH_UM_RANGE,
)
from .common import Method, Out, Status, Strict, _aware

# --- sessions, sightings, reductions ----------------------------------------------------


class _SessionFields(Strict):
    title: str | None = Field(default=None, max_length=200)
    instrument_id: int | None = Field(default=None, ge=1, le=MAX_ID)
    site_id: int | None = Field(default=None, ge=1, le=MAX_ID)
    site: SiteIn | None = Field(default=None, description="Inline site when none is registered")
    base_point_id: int | None = Field(default=None, ge=1, le=MAX_ID)
    catalog_id: int | None = Field(default=None, ge=1, le=MAX_ID,
                                   description="Default: the default catalog (Hipparcos-2 unless another is)")
    campaign_id: int | None = Field(default=None, ge=1, le=MAX_ID)
    campaign_phase: Literal["pre", "post"] | None = None
    eop: EopIn | None = None
    options: dict[str, Any] | None = None
    temperature_c: float | None = Field(default=None, **TEMPERATURE_C_RANGE.bounds)
    pressure_hpa: float | None = Field(default=None, **PRESSURE_HPA_RANGE.bounds)
    relative_humidity: float | None = Field(default=None, **RELATIVE_HUMIDITY_RANGE.bounds)
    wavelength_um: float | None = Field(default=None, **WAVELENGTH_UM_RANGE.bounds)
    notes: str | None = Field(default=None, max_length=5000)
    started_at: UtcInstant | None = None

    @field_validator("started_at")
    @classmethod
    def _started_aware(cls, value: datetime | None) -> datetime | None:
        return _aware(value)


class SessionCreate(_SessionFields):
    method: Method
    observer_id: int | None = Field(default=None, ge=1, le=MAX_ID,
                                    description="Default: you (supervisors may set)")


class SessionPatch(_SessionFields):
    status: Status | None = Field(default=None, description="draft → submitted → approved / returned")
    review_comment: str | None = Field(default=None, max_length=5000)
    override_reason: str | None = Field(
        default=None, min_length=3, max_length=2000, pattern=r"\S",
        description="Admins only, with status approved: why the four-eyes rule is overridden "
        "(audited)")


class SessionOut(Out):
    id: int
    title: str
    method: Method
    status: Status
    observer_id: int
    observer: str = ""
    instrument_id: int | None
    site_id: int | None
    site: dict[str, Any] | None
    base_point_id: int | None
    catalog_id: int | None
    campaign_id: int | None
    campaign_phase: str | None
    eop: dict[str, Any] | None
    options: dict[str, Any]
    temperature_c: float | None
    pressure_hpa: float | None
    relative_humidity: float | None
    wavelength_um: float | None
    notes: str
    started_at: datetime | None
    created_at: datetime
    updated_at: datetime
    submitted_at: datetime | None
    reviewed_by_id: int | None
    reviewed_at: datetime | None
    review_comment: str
    approved_reduction_version: int | None = None
    approved_report_sha256: str | None = None
    frozen_context: dict[str, Any] | None = None
    register_changed: bool = Field(
        default=False, description="The registered site or base point changed since submission")
    n_sightings: int = 0
    n_reductions: int = 0


class SightingOut(Out):
    id: int
    session_id: int
    client_id: str | None
    target: str
    utc: datetime | None
    azimuth_deg: float
    elevation_deg: float
    temperature_c: float | None
    pressure_hpa: float | None
    relative_humidity: float | None
    wavelength_um: float | None
    face: str | None
    group: str | None = Field(validation_alias="group_label")
    pair: str | None = Field(validation_alias="pair_label")
    raw: dict[str, Any] = Field(description="The sighting exactly as sent")
    created_by_id: int | None
    created_at: datetime
    excluded: bool
    exclusion_reason: str | None
    excluded_by_id: int | None
    excluded_at: datetime | None
    stored_now: bool = Field(default=False, description="False when this client_id was already stored")


class ExclusionIn(Strict):
    excluded: bool
    reason: str | None = Field(default=None, max_length=500,
                               description="Required when excluding: why this reading is left out")


class ReduceIn(Strict):
    options: dict[str, Any] = Field(default_factory=dict, description="Method options for this version")


class ReductionOut(Out):
    id: int
    session_id: int
    version: int
    method: str
    options: dict[str, Any]
    provenance: dict[str, Any]
    report: dict[str, Any]
    sighting_ids: list[int]
    created_by_id: int | None
    created_at: datetime


class ReductionHistoryItem(ReductionOut):
    session_title: str
    session_status: Status
    observer_id: int
    instrument_id: int | None
    site_id: int | None
    campaign_id: int | None
    started_at: datetime | None


class AuditOut(Out):
    id: int
    at: datetime
    user_id: int | None
    username: str
    api_key_id: int | None
    action: str
    entity: str
    entity_id: int | None
    before: dict[str, Any] | None
    after: dict[str, Any] | None

