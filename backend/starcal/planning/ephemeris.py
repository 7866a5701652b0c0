"""The arc-length plan's ephemeris: topocentric unrefracted Az/El of its stars on a time grid."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from astropy.time import Time, TimeDelta

from ..astro.catalog import Catalog
from ..astro.places import Site
from ..astro.refraction import (
    _CELMIN,
    _SELMIN,
    DEFAULT_WAVELENGTH_UM,
    MODEL_NAME,
    STANDARD_RELATIVE_HUMIDITY,
    standard_atmosphere,
)
from .common import iso, site_dict, stars_by_grid, unix_ms

#: ephemeris grid of the arc-length plan: step [s] and margin before / after the window [s].
#: 4-point Lagrange interpolation of the unit vectors on a 60 s grid errs by < 1e-5" (tested:
#: tests/core/planning/test_plan_ephemeris.py); values are kept to 1e-9° (0.0000036").
EPHEMERIS_STEP_S = 60.0
EPHEMERIS_MARGIN_S = 1800.0
EPHEMERIS_DECIMALS = 9


def arc_ephemeris(
    cat: Catalog,
    site: Site,
    start_utc: Time,
    window_s: float,
    step_s: float = EPHEMERIS_STEP_S,
    margin_s: float = EPHEMERIS_MARGIN_S,
    eop_dir: Path | None = None,
) -> dict:
    """Topocentric unrefracted Az/El of every star of ``cat`` on a regular time grid (JSON-ready).

    The theory of the arc-length method's compensated mode (observed places with zero
    pressure: diurnal aberration and polar motion in, refraction out), so that the tablet can
    interpolate each end of a pair at its own instant and compute a provisional residual
    offline. One vectorized ERFA call for all stars × instants. The grid runs from
    ``margin_s`` before the start to ``margin_s`` after the window's end, every ``step_s``.
    """
    start = Time(start_utc, scale="utc") - TimeDelta(margin_s, format="sec")
    n = int(np.ceil((window_s + 2.0 * margin_s) / step_s))
    offsets = np.arange(n + 1, dtype=float) * step_s
    az, el, eo = stars_by_grid(cat, start, offsets, site, eop_dir=eop_dir)
    p_std, t_std = standard_atmosphere(site.height_m)
    return {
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
