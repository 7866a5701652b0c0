"""What both planners share: the site check, the time grid and the observed places on it."""

from __future__ import annotations

from datetime import datetime
from pathlib import Path

import numpy as np
from astropy.time import Time, TimeDelta

from ..astro.catalog import Catalog
from ..astro.eop import EarthOrientation
from ..astro.names import names_table
from ..astro.places import Site, observed_places
from ..errors import Problem

POLARIS_HIP = 11767

_UNIX_EPOCH = datetime(1970, 1, 1)


def check_site(site: Site, problems: list[Problem]) -> None:
    """Append a :class:`Problem` per site coordinate out of its range."""
    if not (-90.0 <= site.latitude_deg <= 90.0) or not np.isfinite(site.latitude_deg):
        problems.append(Problem("site.latitude_deg", "must be a number within [-90, 90] degrees"))
    if not (-180.0 <= site.longitude_deg <= 360.0) or not np.isfinite(site.longitude_deg):
        problems.append(Problem("site.longitude_deg", "must be a number within [-180, 360] degrees"))
    if not (-500.0 <= site.height_m <= 9000.0) or not np.isfinite(site.height_m):
        problems.append(Problem("site.height_m", "must be within [-500, 9000] m"))


def site_dict(site: Site) -> dict:
    return {"latitude_deg": site.latitude_deg, "longitude_deg": site.longitude_deg,
            "height_m": site.height_m}


def grid(window_s: float, step_s: float) -> np.ndarray:
    """Offsets [s] from the start: 0, step, …, window (at least the two ends)."""
    n = max(int(np.ceil(window_s / step_s)), 1)
    return np.linspace(0.0, window_s, n + 1)


def stars_by_grid(
    cat: Catalog, start: Time, offsets_s: np.ndarray, site: Site, eop_dir: Path | None = None
) -> tuple[np.ndarray, np.ndarray, EarthOrientation]:
    """Observed places of every star at every grid instant: arrays (n_stars, n_times)."""
    n, m = len(cat), offsets_s.size
    stars = cat.take(np.repeat(np.arange(n), m))
    utc = start + TimeDelta(np.tile(offsets_s, n), format="sec")
    op = observed_places(stars, utc, site, eop_dir=eop_dir)
    return op.azimuth_rad.reshape(n, m), op.elevation_unrefracted_rad.reshape(n, m), op.eop


def chinese_name(hip: int) -> str | None:
    entry = names_table().get(int(hip))
    return entry.chinese_name or None if entry else None


def bright(cat: Catalog, max_mag: float) -> np.ndarray:
    """Indices of the stars of ``cat`` with a magnitude, no fainter than ``max_mag``."""
    return np.flatnonzero(np.isfinite(cat.mag) & (cat.mag <= max_mag))


def iso(t: Time) -> str:
    """ISO 8601 UTC with milliseconds and a Z."""
    return t.utc.isot + "Z" if "." in t.utc.isot else t.utc.isot + ".000Z"


def unix_ms(t: Time) -> float:
    """Milliseconds since 1970-01-01 UTC, to the microsecond."""
    return round((t.utc.to_datetime() - _UNIX_EPOCH).total_seconds() * 1000.0, 3)
