"""The registers: instruments, sites, base points, campaigns, catalogs and EOP uploads."""

from __future__ import annotations

import re
from datetime import date, datetime
from typing import Annotated, Any, Literal

from pydantic import ConfigDict, Field, field_validator, model_validator

from ..exchange import CalendarDate, CameraIn
from ..messages import pydantic_error
from ..ranges import HEIGHT_M_RANGE, LATITUDE_DEG_RANGE, LONGITUDE_DEG_RANGE, MAX_ID
from .common import InstrumentKind, Name, Out, Strict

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
        raise pydantic_error("checker.unknown_rule_set", name=v, known=", ".join(names))


class RuleSetOut(Out):
    """A shipped rule set (starcal.standards): one standard at one grade."""

    name: str = Field(description="The standard, e.g. GB/T 17943-2000: an instrument's pe_rule_set")
    edition: str
    grade: int = Field(description="The grade: an instrument's pe_grade")
    title: str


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
    latitude_deg: float = Field(**LATITUDE_DEG_RANGE.bounds)
    longitude_deg: float = Field(**LONGITUDE_DEG_RANGE.bounds, description="East +")
    height_m: float = Field(default=0.0, **HEIGHT_M_RANGE.bounds)
    approximate: bool = False
    notes: str = Field(default="", max_length=5000)


class SitePatch(Strict):
    name: str | None = Field(default=None, min_length=1, max_length=200)
    latitude_deg: float | None = Field(default=None, **LATITUDE_DEG_RANGE.bounds)
    longitude_deg: float | None = Field(default=None, **LONGITUDE_DEG_RANGE.bounds)
    height_m: float | None = Field(default=None, **HEIGHT_M_RANGE.bounds)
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
    latitude_deg: float = Field(**LATITUDE_DEG_RANGE.bounds,
                                description="Astronomical, or geodetic with ξ, η")
    longitude_deg: float = Field(**LONGITUDE_DEG_RANGE.bounds, description="East +")
    height_m: float = Field(default=0.0, **HEIGHT_M_RANGE.bounds)
    sigma_latitude_arcsec: float | None = Field(default=None, ge=0, le=3600)
    sigma_longitude_s: float | None = Field(default=None, ge=0, le=3600)
    deflection_xi_arcsec: float | None = _XI
    deflection_eta_arcsec: float | None = _ETA
    source: str = Field(default="", max_length=5000)


class BasePointPatch(Strict):
    name: str | None = Field(default=None, min_length=1, max_length=200)
    site_id: int | None = Field(default=None, ge=1, le=MAX_ID)
    latitude_deg: float | None = Field(default=None, **LATITUDE_DEG_RANGE.bounds)
    longitude_deg: float | None = Field(default=None, **LONGITUDE_DEG_RANGE.bounds)
    height_m: float | None = Field(default=None, **HEIGHT_M_RANGE.bounds)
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


class CatalogPatch(Strict):
    """Changed fields; ``is_default: true`` makes this the one default catalog (the others stop
    being it in the same transaction)."""

    name: str | None = Field(default=None, min_length=1, max_length=100, pattern=r"^[A-Za-z0-9_.-]+$")
    description: str | None = Field(default=None, max_length=2000, description="null clears it")
    is_default: bool | None = Field(default=None, description="true: the catalog new sessions use")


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
            raise pydantic_error("eop.plain_file_name")
        return value


class EopUploadOut(Out):
    id: int
    filename: str
    sha256: str
    description: str
    mjd_first: float
    mjd_last: float
    measured_until_mjd: float | None = Field(
        default=None, description="The last day (MJD, UTC) with measured UT1-UTC and polar motion (IERS "
        "flag I, or Bulletin B); null: none")
    predicted_from_mjd: float | None = Field(
        default=None, description="The first day (MJD, UTC) with a predicted value (IERS flag P); null: none")
    uploaded_by_id: int | None
    created_at: datetime
    activated_at: datetime | None = None
    active: bool = Field(default=False, description="The upload every reduction uses now")

