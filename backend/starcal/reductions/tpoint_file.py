"""Reader of TPOINT's ALTAZ pointing-run files (the lingua franca of pointing data).

Layout (TPOINT manual, "input data"; e.g. ``tests/data/pytelpoint/k_and_e.dat``):

* ``!`` starts a comment (whole line or the rest of a line); blank lines are ignored;
* the first other line is the **caption** (free text);
* ``:`` lines are **options** (``: ALTAZ`` is required here: without it TPOINT reads the
  records as equatorial HA/Dec, which this reader refuses rather than misread);
* the **run-parameters** line: latitude ``±d m s``, UTC date ``y m d``, then optionally
  temperature (°C), pressure (hPa = mbar), height (m), relative humidity (0..1),
  wavelength (µm) and tropospheric lapse rate (K/m);
* one **record** per star: observed (true, demanded) azimuth and elevation, then the raw
  (encoder) azimuth and elevation, decimal degrees (or d m s, 12 numbers); an optional
  sidereal time (h m) may follow and is ignored;
* ``END`` ends the data (end of file does too).

Azimuth: TPOINT's own convention is south = 0°, east = 90° (TheSky/TPoint manual,
"The pointing terms"). A file may state another one in a comment, e.g. MMT's
"transformed AZ into tpoint convention (South = 0, East=90)"; the stated one is honoured,
and the reader returns azimuths in StarCal's convention (north = 0, east = 90°).
Every unreadable line is reported at once, each with its line number.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from datetime import date

import numpy as np

from ..errors import InputError, Problem
from ..messages import message_of
from ..ranges import HEIGHT_M_RANGE, PRESSURE_HPA_RANGE, RELATIVE_HUMIDITY_RANGE, TEMPERATURE_C_RANGE

#: azimuth conventions: name -> (description, function file_deg -> north-based deg)
CONVENTIONS = {
    "south0_east90": "south = 0°, east = 90° (TPOINT's own)",
    "south0_west90": "south = 0°, west = 90° (classical astronomical)",
    "north0_east90": "north = 0°, east = 90° (geodetic, StarCal's)",
}
DEFAULT_CONVENTION = "south0_east90"
#: unreadable lines listed one by one; the rest are summed up
MAX_PROBLEMS = 20

_ZERO = re.compile(r"\b(north|south|n|s)\s*(?:=|is|at)\s*0\b", re.IGNORECASE)
_NINETY = re.compile(r"\b(east|west|e|w)\s*(?:=|is|at)\s*\+?90\b", re.IGNORECASE)


def to_north_based_deg(azimuth_deg: np.ndarray, convention: str) -> np.ndarray:
    """Azimuth in ``convention`` → north through east, [0, 360)."""
    a = np.asarray(azimuth_deg, dtype=float)
    if convention == "south0_east90":
        out = 180.0 - a
    elif convention == "south0_west90":
        out = a + 180.0
    elif convention == "north0_east90":
        out = a
    else:
        raise InputError.of("tpoint_file.convention_name",
                            "azimuth_convention",
                            convention=convention,
                            conventions=', '.join(CONVENTIONS))
    return np.mod(out, 360.0)


@dataclass
class TpointRun:
    """One ALTAZ pointing run; angles in radians, azimuth north through east."""

    caption: str
    options: list[str]
    latitude_deg: float
    date: date
    temperature_c: float | None
    pressure_hpa: float | None
    height_m: float | None
    relative_humidity: float | None
    wavelength_um: float | None
    azimuth_convention: str
    convention_source: str
    observed_azimuth_rad: np.ndarray
    observed_elevation_rad: np.ndarray
    raw_azimuth_rad: np.ndarray
    raw_elevation_rad: np.ndarray
    line_numbers: np.ndarray
    notes: list[str] = field(default_factory=list)

    @property
    def n(self) -> int:
        return int(self.line_numbers.size)

    @property
    def labels(self) -> list[str]:
        return [f"line {int(k)}" for k in self.line_numbers]

    def header(self) -> dict:
        """The run parameters as a JSON-ready dict."""
        return {
            "caption": self.caption,
            "options": list(self.options),
            "latitude_deg": self.latitude_deg,
            "date": self.date.isoformat(),
            "temperature_c": self.temperature_c,
            "pressure_hpa": self.pressure_hpa,
            "height_m": self.height_m,
            "relative_humidity": self.relative_humidity,
            "wavelength_um": self.wavelength_um,
            "azimuth_convention": CONVENTIONS[self.azimuth_convention],
            "azimuth_convention_source": self.convention_source,
            "n_records": self.n,
            "notes": list(self.notes),
        }


def _strip_comment(line: str) -> str:
    k = line.find("!")
    return (line if k < 0 else line[:k]).strip()


def stated_convention(comments: list[tuple[int, str]]) -> tuple[str, int] | None:
    """The azimuth convention a comment states, e.g. "(South = 0, East=90)"."""
    for lineno, text in comments:
        z, n = _ZERO.search(text), _NINETY.search(text)
        if not (z and n):
            continue
        zero = z.group(1)[0].lower()
        ninety = n.group(1)[0].lower()
        if zero == "s" and ninety == "e":
            return "south0_east90", lineno
        if zero == "s" and ninety == "w":
            return "south0_west90", lineno
        if zero == "n" and ninety == "e":
            return "north0_east90", lineno
    return None


def _floats(tokens: list[str]) -> list[float] | None:
    try:
        vals = [float(t) for t in tokens]
    except ValueError:
        return None
    return vals if all(math.isfinite(v) for v in vals) else None


def _dms(token: str, dms: list[float]) -> float | None:
    d, m, sec = dms
    if not (0 <= m < 60 and 0 <= sec < 60):
        return None
    sign = -1.0 if token.lstrip().startswith("-") else 1.0
    return sign * (abs(d) + m / 60.0 + sec / 3600.0)


def _run_parameters(lineno: int, text: str, problems: list[Problem]) -> dict | None:
    tokens = text.split()
    vals = _floats(tokens)
    where = f"line {lineno}"
    if vals is None or len(vals) < 6:
        problems.append(Problem.of("tpoint_file.parameters_expected", where, text=text))
        return None
    if len(vals) > 12:
        problems.append(Problem.of("tpoint_file.parameters_count", where, n_vals=len(vals)))
        return None
    d, m, s = vals[0:3]
    sign = -1.0 if tokens[0].lstrip().startswith("-") else 1.0
    lat = sign * (abs(d) + m / 60.0 + s / 3600.0)
    bad = []
    if not (0 <= m < 60 and 0 <= s < 60) or abs(lat) > 90:
        bad.append(message_of("tpoint_file.latitude", latitude=" ".join(tokens[0:3])))
    y, mo, dd = vals[3:6]
    try:
        day = date(int(y), int(mo), int(dd))
        if (y, mo, dd) != (int(y), int(mo), int(dd)):
            raise ValueError
    except ValueError:
        day = None
        bad.append(message_of("tpoint_file.date", date=" ".join(tokens[3:6])))
    extra = vals[6:] + [None] * (6 - len(vals[6:]))
    t, p, h, rh, wl, _lapse = extra
    if t is not None and t not in TEMPERATURE_C_RANGE:
        bad.append(message_of("tpoint_file.temperature", t=t))
    if p is not None and p not in PRESSURE_HPA_RANGE:
        bad.append(message_of("tpoint_file.pressure", p=p))
    if h is not None and h not in HEIGHT_M_RANGE:
        bad.append(message_of("tpoint_file.height", h=h))
    if rh is not None and rh not in RELATIVE_HUMIDITY_RANGE:
        bad.append(message_of("tpoint_file.humidity", rh=rh))
    if wl is not None and not 0.3 <= wl <= 30000:
        bad.append(message_of("tpoint_file.wavelength", wl=wl))
    if bad:
        problems.extend(Problem.of("tpoint_file.run_parameters", where, problem=b) for b in bad)
        return None
    return {"latitude_deg": lat, "date": day, "temperature_c": t, "pressure_hpa": p, "height_m": h,
            "relative_humidity": rh, "wavelength_um": wl}


def read_tpoint(text: str, azimuth_convention: str | None = None) -> TpointRun:
    """Parse an ALTAZ TPOINT file; :class:`InputError` lists each bad line by number.

    ``azimuth_convention`` (one of :data:`CONVENTIONS`) overrides what the file states;
    by default the convention a comment states is used, else TPOINT's own.
    """
    if azimuth_convention is not None and azimuth_convention not in CONVENTIONS:
        raise InputError.of("tpoint_file.convention",
                            "azimuth_convention",
                            azimuth_convention=azimuth_convention,
                            conventions=', '.join(CONVENTIONS))
    problems: list[Problem] = []
    comments: list[tuple[int, str]] = []
    caption: str | None = None
    options: list[str] = []
    params: dict | None = None
    params_seen = False
    rows: list[tuple[int, float, float, float, float]] = []
    ignored_lst = 0
    ended = False
    lines = text.splitlines()
    for lineno, raw in enumerate(lines, start=1):
        if "!" in raw:
            comments.append((lineno, raw[raw.find("!") + 1:]))
        body = _strip_comment(raw)
        if ended or not body:
            continue
        if caption is None:
            caption = "" if body.startswith(":") else body  # a file may open with its options
            if caption:
                continue
        if body.startswith(":"):
            if params_seen:
                problems.append(Problem.of("tpoint_file.option_late", f"line {lineno}", body=body))
            options.append(body[1:].strip().upper())
            continue
        if body.upper() == "END":
            ended = True
            continue
        if not params_seen:
            params_seen = True
            params = _run_parameters(lineno, body, problems)
            continue
        tokens = body.split()
        vals = _floats(tokens)
        if vals is None or len(vals) not in (4, 6, 12, 14):
            found = (message_of("tpoint_file.found_text") if vals is None
                     else message_of("tpoint_file.found_numbers", n=len(vals)))
            problems.append(Problem.of("tpoint_file.record_numbers",
                                       f"line {lineno}",
                                       found=found,
                                       body=body))
            continue
        if len(vals) >= 12:  # sexagesimal: d m s per angle, the sign on the degrees
            sexa = [x for k in range(4) if (x := _dms(tokens[3 * k], vals[3 * k:3 * k + 3])) is not None]
            if len(sexa) < 4:
                problems.append(Problem.of("tpoint_file.dms", f"line {lineno}", body=body))
                continue
            az, el, raz, rel = sexa
        else:
            az, el, raz, rel = vals[:4]
        if len(vals) in (6, 14):
            ignored_lst += 1
        bad = [message_of(code, value=v)
               for code, v in (("tpoint_file.observed_elevation", el), ("tpoint_file.raw_elevation", rel))
               if not -90 <= v <= 90]
        bad += [message_of(code, value=v)
                for code, v in (("tpoint_file.observed_azimuth", az), ("tpoint_file.raw_azimuth", raz))
                if not -360 <= v <= 720]
        if bad:
            problems.append(Problem.of("tpoint_file.record_values", f"line {lineno}", problems=bad))
            continue
        rows.append((lineno, az, el, raz, rel))
    if caption is None:
        problems.append(Problem.of("tpoint_file.empty", "line 1"))
    elif not params_seen:
        problems.append(Problem.of("tpoint_file.no_parameters", f"line {len(lines)}"))
    kinds = {o.split()[0] for o in options if o}
    if caption is not None and "ALTAZ" not in kinds:
        where = next((f"line {n}" for n, r in enumerate(lines, 1) if _strip_comment(r).startswith(":")),
                     "line 2")
        problems.append(Problem.of("tpoint_file.no_altaz", where))
    if caption is not None and "ALTAZ" not in kinds:
        raise InputError.collect(problems[-1:])  # not an ALTAZ TPOINT file: its lines mean nothing here
    if not problems and not rows:
        problems.append(Problem.of("tpoint_file.no_records", f"line {len(lines)}"))
    if len(problems) > MAX_PROBLEMS:
        rest = problems[MAX_PROBLEMS:]
        lines_cut = f"{rest[0].field}..{(rest[-1].field or '').removeprefix('line ')}"
        problems = problems[:MAX_PROBLEMS] + [Problem.of("tpoint_file.more_lines", lines_cut,
                                                         n_rest=len(rest))]
    if problems:
        raise InputError.collect(problems)
    assert params is not None  # no run-parameters line, or a bad one, is a problem above

    stated = stated_convention(comments)
    notes: list[str] = []
    if azimuth_convention is not None:
        conv, source = azimuth_convention, "given by the caller"
        if stated and stated[0] != conv:
            notes.append(f"the file states {CONVENTIONS[stated[0]]} (line {stated[1]}) but "
                         f"{CONVENTIONS[conv]} was asked for and used")
    elif stated:
        conv, source = stated[0], f"stated by the file (line {stated[1]})"
    else:
        conv, source = DEFAULT_CONVENTION, "not stated by the file: TPOINT's own assumed"
    if ignored_lst:
        notes.append(f"{ignored_lst} records carry a sidereal time: not needed for an ALTAZ fit, ignored")
    other = sorted(kinds - {"ALTAZ"})
    if other:
        notes.append(f"options not used by StarCal: {', '.join(other)}")
    arr = np.array([r[1:] for r in rows], dtype=float)
    return TpointRun(
        caption=caption or "",
        options=options,
        latitude_deg=params["latitude_deg"],
        date=params["date"],
        temperature_c=params["temperature_c"],
        pressure_hpa=params["pressure_hpa"],
        height_m=params["height_m"],
        relative_humidity=params["relative_humidity"],
        wavelength_um=params["wavelength_um"],
        azimuth_convention=conv,
        convention_source=source,
        observed_azimuth_rad=np.radians(to_north_based_deg(arr[:, 0], conv)),
        observed_elevation_rad=np.radians(arr[:, 1]),
        raw_azimuth_rad=np.radians(to_north_based_deg(arr[:, 2], conv)),
        raw_elevation_rad=np.radians(arr[:, 3]),
        line_numbers=np.array([r[0] for r in rows], dtype=int),
        notes=notes,
    )
