"""Request and response bodies. Inputs are strict: unknown fields, NaN and Infinity refused."""

from __future__ import annotations

import math
import re
from datetime import date, datetime
from typing import Annotated, Any, Literal

from fastapi import Path, Query
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator
from pydantic_core import PydanticCustomError

from ..exchange import CalendarDate, CameraIn, EopIn, SiteIn, UtcInstant

Role = Literal["observer", "supervisor", "admin"]
Method = Literal["arc_length", "time_angle", "equal_altitude"]
Status = Literal["draft", "submitted", "approved", "returned"]
InstrumentKind = Literal["phototheodolite", "total_station", "theodolite", "telescope", "other"]

Name = Field(min_length=1, max_length=200)
#: database ids (32-bit on every engine)
MAX_ID = 2_147_483_647


def _storable(value: Any) -> bool:
    """True when no string holds NUL or a lone surrogate and every float is finite: the
    quick walk (no field paths built) that every request body takes."""
    stack = [value]
    while stack:
        v = stack.pop()
        if isinstance(v, str):
            if "\x00" in v or (not v.isascii() and not _encodes(v)):
                return False
        elif isinstance(v, float):
            if not math.isfinite(v):
                return False
        elif isinstance(v, dict):
            stack.extend(v.keys())
            stack.extend(v.values())
        elif isinstance(v, list):
            stack.extend(v)
    return True


def _encodes(text: str) -> bool:
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        return False
    return True


def text_problem(value: Any, path: str = "") -> tuple[str, str] | None:
    """(field, message) for the first string holding NUL or a lone surrogate, or the first
    non-finite number (no database or JSON answer holds those), walking dicts and lists;
    None when everything is storable."""
    if _storable(value):
        return None
    return _first_problem(value, path)


def _first_problem(value: Any, path: str) -> tuple[str, str] | None:
    """The walk of :func:`text_problem` that names the field (only run when there is one)."""
    if isinstance(value, float) and not math.isfinite(value):
        return path, "must be a finite number (NaN and Infinity are not accepted)"
    if isinstance(value, str):
        if "\x00" in value:
            return path, "text must not contain NUL characters"
        try:
            value.encode("utf-8")
        except UnicodeEncodeError:
            return path, "text must be valid Unicode (a lone surrogate was sent)"
        return None
    if isinstance(value, dict):
        for k, v in value.items():
            found = _first_problem(k, path) or _first_problem(v, f"{path}.{k}" if path else str(k))
            if found:
                return found
    elif isinstance(value, list):
        for i, v in enumerate(value):
            found = _first_problem(v, f"{path}[{i}]")
            if found:
                return found
    return None


class Strict(BaseModel):
    """Request bodies: unknown fields refused, strict types (``true`` and ``"12.3"`` are not
    numbers), instants and dates as ISO 8601 text (:data:`UtcInstant`, :data:`CalendarDate`)."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, str_strip_whitespace=True,
                              strict=True)

    @model_validator(mode="before")
    @classmethod
    def _storable_text(cls, data: Any) -> Any:
        found = text_problem(data)
        if found:  # the error handler names ctx["field"] (inside this model) as the field
            raise PydanticCustomError("storable", "{message}", {"field": found[0], "message": found[1]})
        return data


class Out(BaseModel):
    model_config = ConfigDict(from_attributes=True)


def _aware(value: datetime | None) -> datetime | None:
    if value is not None and value.tzinfo is None:
        raise ValueError("give the time zone: UTC instants end in 'Z' or '+00:00'")
    return value


# --- accounts ---------------------------------------------------------------------------


class TokenOut(BaseModel):
    access_token: str
    token_type: Literal["bearer"] = "bearer"
    expires_in_s: int


class UserOut(Out):
    id: int
    username: str
    full_name: str
    role: Role
    active: bool
    created_at: datetime


class UserCreate(Strict):
    username: str = Field(min_length=1, max_length=64, pattern=r"^[A-Za-z0-9_.@-]+$")
    password: str = Field(min_length=8, max_length=200)
    role: Role = "observer"
    full_name: str = Field(default="", max_length=200)


class UserPatch(Strict):
    password: str | None = Field(default=None, min_length=8, max_length=200)
    role: Role | None = None
    full_name: str | None = Field(default=None, max_length=200)
    active: bool | None = None


class PasswordChange(Strict):
    current_password: str = Field(min_length=1, max_length=200)
    new_password: str = Field(min_length=8, max_length=200)


KeyScope = Literal["ingest", "read", "account"]


class ApiKeyCreate(Strict):
    name: str = Field(min_length=1, max_length=100, description="What the key is for (station name)")
    user_id: int | None = Field(default=None, ge=1, le=MAX_ID,
                                description="Account the key acts as; default: you (admins only "
                                "may name another account)")
    scope: KeyScope = Field(default="ingest", description="ingest: plans, catalogs and sightings "
                            "in its own sessions; read: read only; account: all the account may do")


class ApiKeyOut(Out):
    id: int
    name: str
    prefix: str
    user_id: int
    created_at: datetime
    last_used_at: datetime | None
    revoked_at: datetime | None
    scope: KeyScope


class ApiKeyCreated(ApiKeyOut):
    key: str = Field(description="The key itself: shown this once, only its hash is stored")


# --- reference data ---------------------------------------------------------------------


#: an instrument limit in arcseconds: positive, at most a degree
ArcsecLimit = Annotated[float, Field(gt=0, le=3600)] | None
#: instrument fields that hold its specification (null: no limit set)
INSTRUMENT_LIMIT_FIELDS = ("arc_pointing_error_max_arcsec", "arc_sigma_max_arcsec",
                           "ta_daz_cos_el_rms_max_arcsec", "ta_del_rms_max_arcsec", "pe_rule_set", "pe_grade")


class InstrumentLimits(Strict):
    """The instrument's own specification per method, judged by history's "in specification"."""

    arc_pointing_error_max_arcsec: ArcsecLimit = Field(
        default=None, description="Arc length: |Δ| (pointing error) at most this")
    arc_sigma_max_arcsec: ArcsecLimit = Field(
        default=None, description="Arc length: σ of the pair residuals at most this")
    ta_daz_cos_el_rms_max_arcsec: ArcsecLimit = Field(
        default=None, description="Time angle: RMS of ΔA·cosE about zero at most this")
    ta_del_rms_max_arcsec: ArcsecLimit = Field(
        default=None, description="Time angle: RMS of ΔE about zero at most this")
    pe_rule_set: str | None = Field(default=None, min_length=1, max_length=100,
                                    description="Equal altitude: the rule set (e.g. GB/T 17943-2000)")
    pe_grade: Literal[1, 2] | None = Field(default=None, description="Equal altitude: the rule set's grade")

    @field_validator("pe_rule_set")
    @classmethod
    def _known_rule_set(cls, v: str | None) -> str | None:
        if v is None:
            return v
        from ..standards import list_rule_sets

        names = sorted({r["name"] for r in list_rule_sets()})
        for name in names:
            if name.lower() == v.lower():
                return name
        raise ValueError(f"unknown rule set {v!r}; known: {', '.join(names)}")


class InstrumentIn(InstrumentLimits):
    kind: InstrumentKind
    serial: str = Field(min_length=1, max_length=100)
    model: str = Field(default="", max_length=200)
    owner: str = Field(default="", max_length=200)
    notes: str = Field(default="", max_length=5000)
    camera: CameraIn | None = Field(default=None, description="Tracking camera, for miss distances "
                                    "(docs/station_software.md)")


class InstrumentPatch(InstrumentLimits):
    """Changed fields; a limit sent as null is cleared."""

    kind: InstrumentKind | None = None
    model: str | None = Field(default=None, max_length=200)
    owner: str | None = Field(default=None, max_length=200)
    notes: str | None = Field(default=None, max_length=5000)
    camera: CameraIn | None = None


class InstrumentOut(Out):
    id: int
    kind: str
    serial: str
    model: str
    owner: str
    notes: str
    camera: dict[str, Any] | None = None
    created_at: datetime
    arc_pointing_error_max_arcsec: float | None = None
    arc_sigma_max_arcsec: float | None = None
    ta_daz_cos_el_rms_max_arcsec: float | None = None
    ta_del_rms_max_arcsec: float | None = None
    pe_rule_set: str | None = None
    pe_grade: int | None = None


class SiteCreate(Strict):
    name: str = Name
    latitude_deg: float = Field(ge=-90, le=90)
    longitude_deg: float = Field(ge=-180, le=360, description="East +")
    height_m: float = Field(default=0.0, ge=-500, le=9000)
    approximate: bool = False
    notes: str = Field(default="", max_length=5000)


class SitePatch(Strict):
    name: str | None = Field(default=None, min_length=1, max_length=200)
    latitude_deg: float | None = Field(default=None, ge=-90, le=90)
    longitude_deg: float | None = Field(default=None, ge=-180, le=360)
    height_m: float | None = Field(default=None, ge=-500, le=9000)
    approximate: bool | None = None
    notes: str | None = Field(default=None, max_length=5000)


class SiteOut(Out):
    id: int
    name: str
    latitude_deg: float
    longitude_deg: float
    height_m: float
    approximate: bool
    notes: str
    created_at: datetime


_XI = Field(default=None, ge=-300, le=300,
            description="Deflection of the vertical, north component ξ = Φ − φ, arcsec. With η: the "
            "coordinates are geodetic (GNSS) and reductions convert them to astronomical")
_ETA = Field(default=None, ge=-300, le=300,
             description="Deflection of the vertical, east component η = (Λ − λ) cos φ, arcsec")


def both_or_neither_deflection(xi: float | None, eta: float | None) -> str | None:
    """The field to name when only one component of the deflection is given, else None."""
    if (xi is None) == (eta is None):
        return None
    return "deflection_eta_arcsec" if eta is None else "deflection_xi_arcsec"


class BasePointCreate(Strict):
    name: str = Name
    site_id: int | None = Field(default=None, ge=1, le=MAX_ID)
    latitude_deg: float = Field(ge=-90, le=90, description="Astronomical, or geodetic with ξ, η")
    longitude_deg: float = Field(ge=-180, le=360, description="East +")
    height_m: float = Field(default=0.0, ge=-500, le=9000)
    sigma_latitude_arcsec: float | None = Field(default=None, ge=0, le=3600)
    sigma_longitude_s: float | None = Field(default=None, ge=0, le=3600)
    deflection_xi_arcsec: float | None = _XI
    deflection_eta_arcsec: float | None = _ETA
    source: str = Field(default="", max_length=5000)


class BasePointPatch(Strict):
    name: str | None = Field(default=None, min_length=1, max_length=200)
    site_id: int | None = Field(default=None, ge=1, le=MAX_ID)
    latitude_deg: float | None = Field(default=None, ge=-90, le=90)
    longitude_deg: float | None = Field(default=None, ge=-180, le=360)
    height_m: float | None = Field(default=None, ge=-500, le=9000)
    sigma_latitude_arcsec: float | None = Field(default=None, ge=0, le=3600)
    sigma_longitude_s: float | None = Field(default=None, ge=0, le=3600)
    deflection_xi_arcsec: float | None = _XI
    deflection_eta_arcsec: float | None = _ETA
    source: str | None = Field(default=None, max_length=5000)


class BasePointOut(Out):
    id: int
    name: str
    site_id: int | None
    latitude_deg: float
    longitude_deg: float
    height_m: float
    sigma_latitude_arcsec: float | None
    sigma_longitude_s: float | None
    deflection_xi_arcsec: float | None = None
    deflection_eta_arcsec: float | None = None
    coordinates: Literal["astronomical", "geodetic"] = "astronomical"
    source: str
    created_at: datetime

    @model_validator(mode="after")
    def _kind(self) -> BasePointOut:
        self.coordinates = "geodetic" if self.deflection_xi_arcsec is not None else "astronomical"
        return self


class CampaignCreate(Strict):
    name: str = Name
    observer_id: int | None = Field(default=None, ge=1, le=MAX_ID)
    instrument_id: int | None = Field(default=None, ge=1, le=MAX_ID)
    base_point_id: int | None = Field(default=None, ge=1, le=MAX_ID)
    starts_on: CalendarDate | None = None
    ends_on: CalendarDate | None = None
    notes: str = Field(default="", max_length=5000)


class CampaignPatch(Strict):
    name: str | None = Field(default=None, min_length=1, max_length=200)
    observer_id: int | None = Field(default=None, ge=1, le=MAX_ID)
    instrument_id: int | None = Field(default=None, ge=1, le=MAX_ID)
    base_point_id: int | None = Field(default=None, ge=1, le=MAX_ID)
    starts_on: CalendarDate | None = None
    ends_on: CalendarDate | None = None
    notes: str | None = Field(default=None, max_length=5000)


class CampaignOut(Out):
    id: int
    name: str
    observer_id: int | None
    instrument_id: int | None
    base_point_id: int | None
    starts_on: date | None
    ends_on: date | None
    notes: str
    created_at: datetime
    session_ids: list[int] = Field(default_factory=list)


# --- catalogs and EOP -------------------------------------------------------------------


class CatalogOut(Out):
    id: int
    name: str
    description: str
    source_format: str
    is_default: bool
    n_stars: int
    created_at: datetime


class CatalogImport(Strict):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, str_strip_whitespace=False)  # fixed width
    name: str = Field(min_length=1, max_length=100, pattern=r"^[A-Za-z0-9_.-]+$")
    format: Literal["csv", "os-bsc"]
    content: str = Field(min_length=1, description="The file's text (CSV or OS-BSC fixed width)")
    description: str = Field(default="", max_length=2000)


class StarOut(Out):
    id: int
    catalog_id: int
    hip: int
    name: str
    ra_deg: float
    dec_deg: float
    pmra_cosdec_masyr: float
    pmdec_masyr: float
    parallax_mas: float
    rv_kms: float
    mag: float | None
    epoch_jd_tt: float


_PLAIN_FILE_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]*")


class EopUploadIn(Strict):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, str_strip_whitespace=False)  # fixed width
    filename: str = Field(default="finals2000A.data", min_length=1, max_length=200)
    content: str = Field(min_length=1, description="IERS finals2000A or Bulletin A text")

    @field_validator("filename")
    @classmethod
    def _plain_name(cls, value: str) -> str:
        if not _PLAIN_FILE_NAME.fullmatch(value):
            raise ValueError("give a plain file name such as finals2000A.data (letters, digits, "
                             "'.', '_', '-'; no path, not starting with '.')")
        return value


class EopUploadOut(Out):
    id: int
    filename: str
    sha256: str
    description: str
    mjd_first: float
    mjd_last: float
    uploaded_by_id: int | None
    created_at: datetime
    activated_at: datetime | None = None
    active: bool = Field(default=False, description="The upload every reduction uses now")


# --- sessions, sightings, reductions ----------------------------------------------------


class _SessionFields(Strict):
    title: str | None = Field(default=None, max_length=200)
    instrument_id: int | None = Field(default=None, ge=1, le=MAX_ID)
    site_id: int | None = Field(default=None, ge=1, le=MAX_ID)
    site: SiteIn | None = Field(default=None, description="Inline site when none is registered")
    base_point_id: int | None = Field(default=None, ge=1, le=MAX_ID)
    catalog_id: int | None = Field(default=None, ge=1, le=MAX_ID,
                                   description="Default: the Hipparcos-2 catalog")
    campaign_id: int | None = Field(default=None, ge=1, le=MAX_ID)
    campaign_phase: Literal["pre", "post"] | None = None
    eop: EopIn | None = None
    options: dict[str, Any] | None = None
    temperature_c: float | None = Field(default=None, ge=-80, le=60)
    pressure_hpa: float | None = Field(default=None, ge=0, le=1200)
    relative_humidity: float | None = Field(default=None, ge=0, le=1)
    wavelength_um: float | None = Field(default=None, ge=0.3, le=30)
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


class HealthOut(BaseModel):
    status: Literal["ok", "degraded"]
    version: str
    database: str
    database_ok: bool


PathId = Annotated[int, Path(ge=1, le=MAX_ID, description="Record id")]
QueryId = Annotated[int | None, Query(ge=1, le=MAX_ID)]
