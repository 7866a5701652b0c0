"""The exchange format ``starcal-observations/1`` (docs/design.md §4).

One JSON document is the body of ``POST /api/v1/reductions``, the FILE of
``starcal reduce FILE`` and what station software sends. Readings are stored and
exchanged exactly as read: elevations refracted, azimuth from north through east.
Validation errors name the field as a dotted path (``sightings[3].elevation_deg``).
"""

from __future__ import annotations

import json
import math
import re
from datetime import UTC, date, datetime
from typing import Annotated, Any, Literal

from pydantic import (
    AfterValidator,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    PrivateAttr,
    Strict,
    ValidationError,
    field_validator,
)

from . import jsontext, methods
from .errors import InputError, Problem
from .ranges import (
    ELEVATION_DEG_RANGE,
    HEIGHT_M_RANGE,
    LATITUDE_DEG_RANGE,
    LONGITUDE_DEG_RANGE,
    PRESSURE_HPA_RANGE,
    RELATIVE_HUMIDITY_RANGE,
    TEMPERATURE_C_RANGE,
    WAVELENGTH_UM_RANGE,
)

FORMAT = "starcal-observations/1"
#: the registered reduction methods (:mod:`starcal.methods`)
Method = Literal[methods.names()]


#: instants and dates outside these years are typing errors, not observations
MIN_YEAR, MAX_YEAR = 1900, 2100
_NUMERIC = re.compile(r"\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*")


def _text_not_number(value: Any) -> Any:
    """Instants and dates are ISO 8601 text: a number (or a numeric string, which pydantic
    would read as Unix seconds) is refused."""
    if isinstance(value, bool | int | float) or (isinstance(value, str) and _NUMERIC.fullmatch(value)):
        raise ValueError("must be ISO 8601 text such as 2024-03-01T21:15:30Z (or 2024-03-01 for "
                         "a date), not a number")
    return value


def _plausible_year(value: date) -> date:
    if not MIN_YEAR <= value.year <= MAX_YEAR:
        raise ValueError(f"the year {value.year} is outside {MIN_YEAR}..{MAX_YEAR}: check the date")
    return value


#: an instant as ISO 8601 text, year 1900..2100 (the time zone is checked by the model)
UtcInstant = Annotated[datetime, Strict(False), BeforeValidator(_text_not_number),
                       AfterValidator(_plausible_year)]
#: a calendar date as ISO 8601 text, year 1900..2100
CalendarDate = Annotated[date, Strict(False), BeforeValidator(_text_not_number),
                         AfterValidator(_plausible_year)]


class _Strict(BaseModel):
    """Strict types: ``true`` or ``"12.3"`` is not a number, ``5`` is not text; instants and
    dates (:data:`UtcInstant`, :data:`CalendarDate`) are ISO 8601 text."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, str_strip_whitespace=True,
                              strict=True)


class SiteIn(_Strict):
    latitude_deg: float = Field(
        **LATITUDE_DEG_RANGE.bounds,
        description="Latitude, degrees, north +: astronomical, or geodetic (GNSS) when "
        "the deflection of the vertical is given")
    longitude_deg: float = Field(**LONGITUDE_DEG_RANGE.bounds, description="Longitude, degrees, east +")
    height_m: float = Field(default=0.0, **HEIGHT_M_RANGE.bounds, description="Height above WGS84, m")
    approximate: bool = Field(
        default=False, description="True when the site is only approximate (tablet GNSS, map)"
    )
    deflection_xi_arcsec: float | None = Field(
        default=None, ge=-300, le=300,
        description="Deflection of the vertical, north component ξ = Φ − φ, arcsec. Given with η, the "
        "site's (and known_*) coordinates are geodetic and are converted to astronomical")
    deflection_eta_arcsec: float | None = Field(
        default=None, ge=-300, le=300,
        description="Deflection of the vertical, east component η = (Λ − λ) cos φ, arcsec")


class EopIn(_Strict):
    dut1_s: float | None = Field(default=None, ge=-1.0, le=1.0, description="UT1-UTC, s")
    xp_arcsec: float | None = Field(default=None, ge=-2.0, le=2.0, description="Polar motion x")
    yp_arcsec: float | None = Field(default=None, ge=-2.0, le=2.0, description="Polar motion y")


class SightingIn(_Strict):
    target: str = Field(min_length=1, max_length=64, description="HIP number or star name")
    utc: UtcInstant | None = Field(default=None, description="Instant of the reading, ISO 8601 UTC")
    azimuth_deg: float = Field(ge=-360, le=720, description="Azimuth as read, north through east")
    elevation_deg: float = Field(**ELEVATION_DEG_RANGE.bounds, description="Elevation as read (refracted)")
    temperature_c: float | None = Field(default=None, **TEMPERATURE_C_RANGE.bounds)
    pressure_hpa: float | None = Field(default=None, **PRESSURE_HPA_RANGE.bounds)
    relative_humidity: float | None = Field(default=None, **RELATIVE_HUMIDITY_RANGE.bounds,
                                            description="0..1")
    wavelength_um: float | None = Field(default=None, **WAVELENGTH_UM_RANGE.bounds)
    face: Literal["L", "R"] | None = Field(
        default=None,
        description="Face left / face right (default L). Face R: azimuth as read on the circle "
        "(about face L + 180°), elevation as the elevation angle pointed at (reduced)",
    )
    group: str | None = Field(default=None, max_length=32, description="Equal-altitude group")
    pair: str | None = Field(default=None, max_length=32, description="Explicit arc pair label")
    burst: str | None = Field(default=None, min_length=1, max_length=32,
                              description="Frames of one star sharing this label are screened together")
    client_id: str | None = Field(default=None, max_length=64, description="Client UUID")
    excluded: bool = Field(default=False, description="Excluded from the reduction (flag)")
    exclusion_reason: str | None = Field(default=None, max_length=500)
    # the tracker's miss distance (脱靶量), camera frame; see starcal.astro.miss_distance
    miss_x_arcsec: float | None = Field(default=None, ge=-36000, le=36000,
                                        description="Star image right of the boresight, arcsec (camera x)")
    miss_y_arcsec: float | None = Field(default=None, ge=-36000, le=36000, validate_default=True,
                                        description="Star image above the boresight, arcsec (camera y)")
    miss_x_px: float | None = Field(default=None, ge=-1e6, le=1e6,
                                    description="Camera x offset, pixels (× plate_scale_arcsec_per_px)")
    miss_y_px: float | None = Field(default=None, ge=-1e6, le=1e6, validate_default=True,
                                    description="Camera y offset in pixels")

    @field_validator("miss_y_arcsec", "miss_y_px")
    @classmethod
    def _miss_pairs(cls, value: float | None, info) -> float | None:
        unit = info.field_name.removeprefix("miss_y_")
        if (info.data.get(f"miss_x_{unit}") is None) != (value is None):
            raise ValueError(f"give miss_x_{unit} and miss_y_{unit} together (the star image's "
                             "offset from the boresight in the camera frame)")
        if unit == "px" and value is not None and info.data.get("miss_x_arcsec") is not None:
            raise ValueError("give the miss distance in arcsec or in pixels, not both")
        return value

    @field_validator("utc")
    @classmethod
    def _utc_aware(cls, value: datetime | None) -> datetime | None:
        if value is None:
            return None
        if value.tzinfo is None:
            raise ValueError("give the time zone: UTC instants end in 'Z' or '+00:00'")
        return value.astimezone(UTC)


class CameraIn(_Strict):
    """The instrument's tracking camera, for sightings that carry a miss distance."""

    rotation_deg: float = Field(ge=-360, le=360, description="Camera x axis from the direction of "
                                "increasing azimuth, counter-clockwise looking out along the boresight")
    plate_scale_arcsec_per_px: float | None = Field(default=None, gt=0, le=3600)
    field_of_view_x_arcsec: float | None = Field(default=None, gt=0, le=648000,
                                                 description="Full width of the field along camera x")
    field_of_view_y_arcsec: float | None = Field(default=None, gt=0, le=648000,
                                                 description="Full height of the field along camera y")


class Document(_Strict):
    format: Literal["starcal-observations/1"] = FORMAT
    method: Method
    site: SiteIn | None = None
    known_longitude_deg: float | None = Field(default=None, **LONGITUDE_DEG_RANGE.bounds)
    known_latitude_deg: float | None = Field(default=None, **LATITUDE_DEG_RANGE.bounds)
    eop: EopIn | None = None
    camera: CameraIn | None = None
    options: dict[str, Any] = Field(default_factory=dict)
    sightings: list[SightingIn] = Field(min_length=1, max_length=100_000)
    # filled by a lenient parse (parse_document(..., skip_bad=True)); not part of the format
    _skipped: list[dict] = PrivateAttr(default_factory=list)
    _source_index: list[int] | None = PrivateAttr(default=None)

    @property
    def skipped(self) -> list[dict]:
        """Sightings a lenient parse dropped: [{"sighting", "field", "message"}]."""
        return list(self._skipped)

    def source_index(self, i: int) -> int:
        """Position in the submitted document of ``sightings[i]`` (differs after skipping)."""
        return int(self._source_index[i]) if self._source_index is not None else int(i)


def field_path(loc: tuple) -> str:
    """A pydantic error location as a dotted path: ``("sightings", 3, "utc")`` → ``sightings[3].utc``."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        elif part in ("function-after", "function-before", "tagged-union", "literal"):
            continue
        else:
            out += f".{part}" if out else str(part)
    return out


def problems_from_validation(exc: ValidationError, prefix: str = "") -> list[Problem]:
    """pydantic errors as StarCal problems with dotted field paths."""
    out = []
    for err in exc.errors():
        loc = field_path(tuple(err.get("loc", ())))
        field = f"{prefix}.{loc}" if prefix and loc else (prefix or loc or None)
        if err.get("type") == "extra_forbidden":
            msg = "unknown field (check the spelling; see the exchange format in the README)"
        elif err.get("type") == "finite_number":
            msg = "must be a finite number (NaN and Infinity are not readings)"
        else:
            msg = type_message(err)
        out.append(Problem(field, msg))
    return out


#: what strict types say when a value has the wrong JSON type
TYPE_MESSAGES = {
    "float_type": "must be a number (not text, true or false)",
    "int_type": "must be a whole number (not text, true or false)",
    "string_type": "must be text (in double quotes)",
    "bool_type": "must be true or false",
    "dict_type": "must be a JSON object",
    "list_type": "must be a JSON list",
    "model_type": "must be a JSON object",
}


def type_message(err: dict) -> str:
    """A pydantic error's message in StarCal's words (types, value errors)."""
    kind = err.get("type", "")
    if kind in TYPE_MESSAGES:
        return TYPE_MESSAGES[kind]
    msg = str(err.get("msg", "invalid"))
    return msg.removeprefix("Value error, ")


def wants_skip_bad(data: Any) -> bool:
    """True when a decoded document asks, in its options, to skip bad sightings."""
    options = data.get("options") if isinstance(data, dict) else None
    return isinstance(options, dict) and options.get("skip_bad_sightings") is True


def parse_document(data: Any, skip_bad: bool = False) -> Document:
    """Validate a decoded JSON document; :class:`InputError` lists every bad field.

    With ``skip_bad`` a sighting with a bad field (NaN, not a number, out of range …) is
    dropped instead, and listed in ``doc.skipped``; problems outside the sightings (or no
    valid sighting left) still fail the whole document.
    """
    if not isinstance(data, dict):
        raise InputError("the document must be a JSON object", None)
    try:
        return Document.model_validate(data)
    except ValidationError as exc:
        problems = problems_from_validation(exc)
        if not skip_bad:
            raise InputError.collect(problems) from None
    bad: dict[int, list[Problem]] = {}
    for p in problems:
        k = _sighting_of(p.field)
        if k is None:
            raise InputError.collect(problems)
        bad.setdefault(k, []).append(p)
    rows = data.get("sightings")
    keep = [i for i in range(len(rows)) if i not in bad]
    if not keep:
        raise InputError.collect(problems)
    try:
        doc = Document.model_validate({**data, "sightings": [rows[i] for i in keep]})
    except ValidationError as exc:
        raise InputError.collect(problems_from_validation(exc)) from None
    doc._source_index = keep
    doc._skipped = [{"sighting": k, "field": p.field, "message": p.message}
                    for k in sorted(bad) for p in bad[k]]
    return doc


def _sighting_of(field: str | None) -> int | None:
    """3 for "sightings[3].elevation_deg", None for anything not inside one sighting."""
    if not field or not field.startswith("sightings[") or "]" not in field:
        return None
    try:
        return int(field[len("sightings["):field.index("]")])
    except ValueError:
        return None


def loads(text: str | bytes, skip_bad: bool = False, options: dict | None = None) -> Document:
    """Parse JSON text into a :class:`Document` (see :func:`parse_document` for ``skip_bad``);
    ``options`` are set over the document's own before validation.

    NaN / Infinity literals (not JSON, but written by many tools) are read as numbers so
    that validation refuses them by field name (``sightings[3].elevation_deg``).
    """
    try:
        data = jsontext.loads(text, parse_constant=float)
    except json.JSONDecodeError as exc:
        raise InputError(f"not valid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}",
                         None) from None
    if options and isinstance(data, dict):
        own = data.get("options")
        data["options"] = {**(own if isinstance(own, dict) else {}), **options}
    return parse_document(data, skip_bad=skip_bad)


def isfinite(x: float | None) -> bool:
    return x is not None and math.isfinite(x)
