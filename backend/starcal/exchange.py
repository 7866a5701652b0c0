"""The exchange format ``starcal-observations/1`` (docs/design.md §4).

One JSON document is the body of ``POST /api/v1/reductions``, the FILE of
``starcal reduce FILE`` and what station software sends. Readings are stored and
exchanged exactly as read: elevations refracted, azimuth from north through east.
Validation errors name the field as a dotted path (``sightings[3].elevation_deg``).
"""

from __future__ import annotations

import ast
import json
import math
import re
from datetime import UTC, date, datetime
from typing import TYPE_CHECKING, Annotated, Any, Final, Literal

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

from . import datetext, jsontext, messages, methods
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

FORMAT: Final = "starcal-observations/1"
if TYPE_CHECKING:  # the value set is the registry's, known at run time only
    Method = str
else:
    #: the registered reduction methods (:mod:`starcal.methods`)
    Method = Literal[methods.names()]


#: instants and dates outside these years are typing errors, not observations
MIN_YEAR, MAX_YEAR = 1900, 2100
_NUMERIC = re.compile(r"\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*")


def _text_not_number(value: Any) -> Any:
    """Instants and dates are ISO 8601 text: a number (or a numeric string, which pydantic
    would read as Unix seconds) is refused."""
    if isinstance(value, bool | int | float) or (isinstance(value, str) and _NUMERIC.fullmatch(value)):
        raise messages.pydantic_error("type.iso_text")
    return value


def _plausible_year(value: date) -> date:
    if not MIN_YEAR <= value.year <= MAX_YEAR:
        raise messages.pydantic_error("type.year_range", year=value.year, min_year=MIN_YEAR,
                                      max_year=MAX_YEAR)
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
            raise messages.pydantic_error("document.miss_pair", unit=unit)
        if unit == "px" and value is not None and info.data.get("miss_x_arcsec") is not None:
            raise messages.pydantic_error("document.miss_units")
        return value

    @field_validator("utc")
    @classmethod
    def _utc_aware(cls, value: datetime | None) -> datetime | None:
        if value is None:
            return None
        if value.tzinfo is None:
            raise messages.pydantic_error("request.timezone")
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
        out.append(pydantic_problem(err, field, DOCUMENT_CODES))
    return out


#: what strict types say when a value has the wrong JSON type (pydantic type → code)
TYPE_CODES = {
    "float_type": "type.number", "int_type": "type.integer", "string_type": "type.text",
    "bool_type": "type.bool", "dict_type": "type.object", "list_type": "type.list",
    "model_type": "type.object", "model_attributes_type": "type.object",
}

#: pydantic error types with a StarCal wording (in a request body)
REQUEST_CODES = {
    **TYPE_CODES, "extra_forbidden": "request.unknown_field", "finite_number": "request.finite_number",
    "missing": "request.required",
}

#: the same in an exchange document (the wording points at the format)
DOCUMENT_CODES = {**REQUEST_CODES, "extra_forbidden": "document.unknown_field",
                  "finite_number": "document.finite_number"}

#: pydantic error types → (code, the ``ctx`` values that are its params); the English text is
#: pydantic's own wording, rebuilt from the params, so a client says it in its language
PYDANTIC_CODES = {
    "greater_than": ("range.gt", ("gt",)), "greater_than_equal": ("range.ge", ("ge",)),
    "less_than": ("range.lt", ("lt",)), "less_than_equal": ("range.le", ("le",)),
    "string_too_short": ("length.text_min", ("min_length",)),
    "string_too_long": ("length.text_max", ("max_length",)),
    "too_short": ("length.list_min", ("min_length", "actual_length")),
    "too_long": ("length.list_max", ("max_length", "actual_length")),
    "string_pattern_mismatch": ("text.pattern", ("pattern",)),
    "int_parsing": ("type.integer_text", ()), "int_from_float": ("type.integer_fraction", ()),
    "float_parsing": ("type.number_text", ()), "bool_parsing": ("type.bool_text", ()),
    "datetime_type": ("type.datetime_type", ()), "date_type": ("type.date_format", ()),
    "date_from_datetime_inexact": ("type.date_only", ()),
    "timezone_aware": ("type.timezone", ()),
}
#: pydantic's date/datetime parse errors → (code with the nested ``reason``, code without one)
DATE_PARSING = {
    "datetime_parsing": ("type.datetime", "type.datetime_format"),
    "datetime_from_date_parsing": ("type.datetime", "type.datetime_format"),
    "date_parsing": ("type.date", "type.date_format"),
    "date_from_datetime_parsing": ("type.date", "type.date_format"),
}
#: pydantic error types whose ``expected`` lists the allowed values
CHOICE_TYPES = ("literal_error", "enum")

_LITERAL = re.compile(r"""'(?:[^'\\]|\\.)*'|"(?:[^"\\]|\\.)*"|-?\d+(?:\.\d+)?|True|False|None""")


def allowed_values(expected: str) -> list | None:
    """pydantic's ``ctx["expected"]`` (``"'a', 'b' or 'c'"``, the reprs of the allowed values)
    as the list of values; None when it is not such a list."""
    values = []
    for token in _LITERAL.findall(expected):
        try:
            values.append(ast.literal_eval(token))
        except (SyntaxError, ValueError):
            return None
    if not values or messages.render("choice.one_of", {"expected": values}) != f"Input should be {expected}":
        return None
    return values


def pydantic_problem(err: Any, field: str | None, codes: dict[str, str] = REQUEST_CODES) -> Problem:
    """One pydantic error as a coded :class:`Problem`: StarCal's own codes (raised with
    :func:`starcal.messages.pydantic_error`) keep their code and params; pydantic's types map to
    a code whose params come from the error's ``ctx`` (allowed values as a list, a JSON syntax
    error as a nested ``json.*`` message, a date's parse error with its nested ``datetime.*``
    reason); any other type is ``request.invalid`` with the type and pydantic's text as a detail."""
    kind = str(err.get("type", ""))
    ctx = err.get("ctx") or {}
    if kind in codes:
        return Problem.of(codes[kind], field)
    if kind in messages.MESSAGES:  # a StarCal validator's refusal
        return Problem(field, kind, messages.jsonable(ctx), str(err.get("msg", "")))
    if kind == "json_invalid":
        problem = jsontext.syntax_problem(str(ctx.get("error", "")))
        return Problem.of("request.json_invalid", field, problem=problem)
    if kind in CHOICE_TYPES:
        values = allowed_values(str(ctx.get("expected", "")))
        if values is not None:
            return Problem.of("choice.one_of", field, expected=values)
    if kind in DATE_PARSING:  # speedate's reason as a nested datetime.* message, when known
        reason = datetext.reason_of(kind, ctx.get("error"), err.get("input"))
        with_reason, without = DATE_PARSING[kind]
        return Problem.of(with_reason, field, reason=reason) if reason else Problem.of(without, field)
    if kind in PYDANTIC_CODES:
        code, names = PYDANTIC_CODES[kind]
        return Problem.of(code, field, **{n: ctx.get(n) for n in names})
    detail = str(err.get("msg", "invalid")).removeprefix("Value error, ")
    return Problem.of("request.invalid", field, type=kind, detail=detail)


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
        raise InputError.of("document.not_object", None)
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
    rows = data["sightings"]  # a list: every problem lies inside one of its sightings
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
        raise InputError.of("body.json_syntax", None, problem=jsontext.syntax_problem(exc.msg),
                            lineno=exc.lineno, colno=exc.colno) from None
    if options and isinstance(data, dict):
        own = data.get("options")
        data["options"] = {**(own if isinstance(own, dict) else {}), **options}
    return parse_document(data, skip_bad=skip_bad)


def isfinite(x: float | None) -> bool:
    return x is not None and math.isfinite(x)
