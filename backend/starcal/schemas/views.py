"""The answers of the history, review and export routes (typed at the top level; the series
and rows inside are described in docs/api.md)."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict


class View(BaseModel):
    model_config = ConfigDict(extra="allow")


class HistoryPointingOut(View):
    filters: dict[str, Any]
    series: list[dict[str, Any]]
    names: dict[str, dict[str, str]]


class HistoryPersonalEquationOut(View):
    filters: dict[str, Any]
    now: str
    series: list[dict[str, Any]]
    names: dict[str, dict[str, str]]


class HistoryCampaignsOut(View):
    filters: dict[str, Any]
    campaigns: list[dict[str, Any]]
    names: dict[str, dict[str, str]]


class HistoryExpiryOut(View):
    now: str
    warn_days: int
    items: list[dict[str, Any]]
    n_expired: int
    n_expiring: int
    names: dict[str, dict[str, str]]


class HistorySummaryOut(View):
    filters: dict[str, Any]
    now: str
    n_sessions: int
    in_spec: bool | None
    in_control: bool | None
    reasons: list[str]
    control_reasons: list[str]
    warnings: list[str]
    reason_details: list[dict[str, Any]]
    control_details: list[dict[str, Any]]
    warning_details: list[dict[str, Any]]
    pointing: list[dict[str, Any]]
    personal_equation: list[dict[str, Any]]
    names: dict[str, dict[str, str]]


class SessionVerdictsOut(View):
    session_id: int
    method: str
    status: str
    instrument_id: int | None
    observer_id: int
    min_reference: int
    reduction_version: int | None
    pointing: list[dict[str, Any]]
    personal_equation: dict[str, Any] | None


class Facet(View):
    id: int
    name: str
    n_sessions: int


class FacetsOut(View):
    instruments: list[Facet]
    observers: list[Facet]
    sites: list[Facet]


class ReviewBundle(View):
    """Everything the review and report pages show about one session."""

    session: dict[str, Any]
    names: dict[str, Any]
    sightings: list[dict[str, Any]]
    reduction: dict[str, Any] | None
    versions: list[dict[str, Any]]
    audit: list[dict[str, Any]]
    approved: dict[str, Any] | None
    can_review: bool
    immutable: bool
    viewer: dict[str, Any]
    software_version: str


class SessionExportOut(ReviewBundle):
    reductions: list[dict[str, Any]]
    format: Literal["starcal-session-export/1"]


class HistoryExportOut(View):
    format: Literal["starcal-history-export/1"]
    filters: dict[str, Any]
    n: int
    columns: list[str]
    rows: list[dict[str, Any]]
