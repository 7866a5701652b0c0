"""The arc-length plan's ephemeris: topocentric unrefracted Az/El of its stars on a time grid.

Beside the planned targets it carries a coarse *bright-star table* (``bright``): every catalog
star no fainter than :data:`BRIGHT_MAX_MAG` that is in view during the window and not planned,
on a :data:`BRIGHT_STEP_S` grid, so that the tablet can name the star a wrong reading fits
offline (frontend/js/wrongstar.js). Both grids go through one vectorized ERFA call.
"""

from __future__ import annotations

from dataclasses import fields, replace
from pathlib import Path
from typing import Any

import numpy as np
from astropy.time import Time, TimeDelta

from ..astro.catalog import Catalog
from ..astro.eop import EarthOrientation
from ..astro.names import resolve_hip
from ..astro.places import Site, observed_places
from ..astro.refraction import (
    _CELMIN,
    _SELMIN,
    DEFAULT_WAVELENGTH_UM,
    MODEL_NAME,
    STANDARD_RELATIVE_HUMIDITY,
    standard_atmosphere,
)
from ..errors import UnknownStarError
from .common import chinese_name, iso, site_dict, unix_ms

#: ephemeris grid of the arc-length plan: step [s] and margin before / after the window [s].
#: 4-point Lagrange interpolation of the unit vectors on a 60 s grid errs by < 1e-5" (tested:
#: tests/core/planning/test_plan_ephemeris.py); values are kept to 1e-9° (0.0000036").
EPHEMERIS_STEP_S = 60.0
EPHEMERIS_MARGIN_S = 1800.0
EPHEMERIS_DECIMALS = 9

#: bright-star table. Hipparcos Hp ≤ 3.5 (266 stars over the whole sky, about 150 in view from
#: mid-latitudes): the stars a crew can confuse with a planned one by eye or in the finder;
#: 4.0 would double the table (480) for stars rarely mistaken. The planned targets (Hp ≤ 4.0 by
#: default) are in the plan already.
BRIGHT_MAX_MAG = 3.5
#: grid step [s]: 4-point Lagrange on the unit vectors errs by < 0.1" at 600 s (diurnal motion
#: 2.5° a step: error ~ θ⁴/24); the values are kept to 1e-3° (≤ 1.8" each), far inside the
#: tablet's 0.5° identification tolerance (tested ≤ 30": tests/core/planning/test_plan_bright_stars.py).
BRIGHT_STEP_S = 600.0
BRIGHT_DECIMALS = 3
#: a star is in the table when its unrefracted elevation reaches the plan's lower limit less this
#: [deg] (never below the horizon) at some instant of the window.
BRIGHT_ELEVATION_MARGIN_DEG = 10.0
#: slack [deg] on the sampled maximum elevation (the planner's ≤ 600 s grid misses at most
#: ~0.02° of a culmination between two samples).
BRIGHT_SAMPLING_MARGIN_DEG = 0.5


def bright_floor_deg(min_elevation_deg: float) -> float:
    """Lowest elevation [deg] at which a bright star is carried: the band's floor less the margin."""
    return max(0.0, float(min_elevation_deg) - BRIGHT_ELEVATION_MARGIN_DEG)


def bright_in_view(mag: np.ndarray, elevation_deg: np.ndarray, floor_deg: float) -> np.ndarray:
    """Mask of the stars (rows of ``elevation_deg``, sampled over the window) for the table."""
    reach = np.max(elevation_deg, axis=1) >= floor_deg - BRIGHT_SAMPLING_MARGIN_DEG
    return np.isfinite(mag) & (mag <= BRIGHT_MAX_MAG) & reach


def _stack(a: Catalog, b: Catalog) -> Catalog:
    """The rows of ``a`` then those of ``b`` (same columns)."""
    arrays: dict[str, Any] = {
        f.name: np.concatenate([getattr(a, f.name), getattr(b, f.name)])
        for f in fields(a) if isinstance(getattr(a, f.name), np.ndarray)
    }
    return replace(a, **arrays)


def _places_on_grids(
    parts: list[tuple[Catalog, np.ndarray]], start: Time, site: Site, eop_dir: Path | None
) -> tuple[list[tuple[np.ndarray, np.ndarray]], EarthOrientation]:
    """Unrefracted Az/El of each part's stars × its own time offsets [s], in ONE ERFA call.

    Returns per part (azimuth_rad, elevation_rad) arrays (n_stars, n_times) and the EOP used.
    """
    cats, offs = [], []
    for cat, offsets in parts:
        cats.append(cat.take(np.repeat(np.arange(len(cat)), offsets.size)))
        offs.append(np.tile(offsets, len(cat)))
    stars = cats[0]
    for c in cats[1:]:
        stars = _stack(stars, c)
    op = observed_places(stars, start + TimeDelta(np.concatenate(offs), format="sec"), site,
                         eop_dir=eop_dir)
    out, k = [], 0
    for cat, offsets in parts:
        n = len(cat) * offsets.size
        shape = (len(cat), offsets.size)
        out.append((op.azimuth_rad[k:k + n].reshape(shape),
                    op.elevation_unrefracted_rad[k:k + n].reshape(shape)))
        k += n
    return out, op.eop


def arc_ephemeris(
    cat: Catalog,
    site: Site,
    start_utc: Time,
    window_s: float,
    step_s: float = EPHEMERIS_STEP_S,
    margin_s: float = EPHEMERIS_MARGIN_S,
    eop_dir: Path | None = None,
    bright: Catalog | None = None,
    bright_info: dict | None = None,
) -> dict:
    """Topocentric unrefracted Az/El of every star of ``cat`` on a regular time grid (JSON-ready).

    The theory of the arc-length method's compensated mode (observed places with zero
    pressure: diurnal aberration and polar motion in, refraction out), so that the tablet can
    interpolate each end of a pair at its own instant and compute a provisional residual
    offline. One vectorized ERFA call for all stars × instants. The grid runs from
    ``margin_s`` before the start to ``margin_s`` after the window's end, every ``step_s``.

    ``bright`` (optional): the bright-star table's stars, computed in the same call on a
    :data:`BRIGHT_STEP_S` grid over the same span and returned as ``bright`` (with
    ``bright_info``'s entries: how the stars were chosen).
    """
    start = Time(start_utc, scale="utc") - TimeDelta(margin_s, format="sec")
    span_s = window_s + 2.0 * margin_s
    n = int(np.ceil(span_s / step_s))
    offsets = np.arange(n + 1, dtype=float) * step_s
    parts = [(cat, offsets)]
    if bright is not None:
        nb = max(int(np.ceil(span_s / BRIGHT_STEP_S)), 3)  # 4 nodes at least (Lagrange)
        parts.append((bright, np.arange(nb + 1, dtype=float) * BRIGHT_STEP_S))
    places, eo = _places_on_grids(parts, start, site, eop_dir)
    az, el = places[0]
    p_std, t_std = standard_atmosphere(site.height_m)
    out = {
        "start_utc": iso(start),
        "start_unix_ms": unix_ms(start),
        "step_s": float(step_s),
        "n_times": int(offsets.size),
        "end_utc": iso(start + TimeDelta(offsets[-1], format="sec")),
        "interpolation": "4-point Lagrange on the unit vectors (x north, y east, z up)",
        "theory": ("topocentric unrefracted directions (ERFA apco/atioq as astropy AltAz, zero "
                   "pressure, IAU 2006/2000A, diurnal aberration and polar motion included): the "
                   "compensated mode's theory"),
        "site": site_dict(site),
        "targets": [
            {"target": str(cat.label[i]), "hip": int(cat.hip[i]),
             "azimuth_deg": np.round(np.degrees(az[i]) % 360.0, EPHEMERIS_DECIMALS).tolist(),
             "elevation_deg": np.round(np.degrees(el[i]), EPHEMERIS_DECIMALS).tolist()}
            for i in range(len(cat))
        ],
        "refraction": {
            "model": MODEL_NAME,
            "removal": "ERFA atoiq: E = E_obs - (A + B tan^2 z) tan z, tan z = max(cos E, "
                       f"{_CELMIN:g}) / max(sin E, {_SELMIN:g}); A, B from ERFA refco",
            "wavelength_um": DEFAULT_WAVELENGTH_UM,
            "standard_pressure_hpa": round(float(p_std), 6),
            "standard_temperature_c": round(float(t_std), 6),
            "standard_relative_humidity": STANDARD_RELATIVE_HUMIDITY,
            "celmin": _CELMIN,
            "selmin": _SELMIN,
        },
        "provenance": {
            "catalog": {"name": cat.name, "description": cat.description},
            "eop": eo.provenance(),
        },
    }
    if bright is not None:
        out["bright"] = _bright_table(bright, places[1], start, parts[1][1], bright_info or {})
    return out


def _target_name(label: str, hip: int) -> str:
    """The catalog's label, unless it resolves to another star (an imported catalog's label can:
    the default catalog's are :func:`~starcal.astro.names.display_name`, which never does):
    then "HIP n", so that the server stores the right star."""
    try:
        return label if not hip or resolve_hip(label, None) == hip else f"HIP {hip}"
    except UnknownStarError:
        return label  # an imported catalog's own label: the server matches it as such


def _bright_table(
    cat: Catalog, places: tuple[np.ndarray, np.ndarray], start: Time, offsets: np.ndarray, info: dict
) -> dict:
    """The bright-star table (JSON-ready): one coarse track per star, brightest first."""
    az, el = places
    order = np.argsort(cat.mag, kind="stable")
    stars = []
    for i in order:  # JSON rows (bookkeeping, no ERFA)
        row: dict = {"target": _target_name(str(cat.label[i]), int(cat.hip[i])), "hip": int(cat.hip[i]),
                     "mag": round(float(cat.mag[i]), 2)}
        zh = chinese_name(cat.hip[i])
        if zh:
            row["name_zh"] = zh
        row["azimuth_deg"] = np.round(np.degrees(az[i]) % 360.0, BRIGHT_DECIMALS).tolist()
        row["elevation_deg"] = np.round(np.degrees(el[i]), BRIGHT_DECIMALS).tolist()
        stars.append(row)
    return {
        "max_mag": BRIGHT_MAX_MAG,
        **info,
        "start_utc": iso(start),
        "start_unix_ms": unix_ms(start),
        "step_s": BRIGHT_STEP_S,
        "n_times": int(offsets.size),
        "decimals": BRIGHT_DECIMALS,
        "interpolation": "4-point Lagrange on the unit vectors, as the targets' tracks",
        "stars": stars,
    }
