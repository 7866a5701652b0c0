"""Which catalog star did the observer actually read? Candidates near a reading, at its instant.

For M readings, each with the catalog direction of the star it was entered as and a search
radius, the candidates are the catalog stars within that radius (ICRS at the catalog epoch,
one vectorized arc over M × catalog); their topocentric unrefracted places at the readings'
instants come from ONE :func:`~starcal.astro.places.observed_places` call for all
(candidate, reading) rows. What "matches" is the caller's test (the arc method compares the
compensated arc from Polaris; equal altitude would compare elevations).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from astropy.time import Time

from ..astro import eop as eop_mod
from ..astro.catalog import Catalog
from ..astro.names import display_name
from ..astro.places import Site, observed_places
from ..astro.spherical import arc_rad


@dataclass
class Candidates:
    """Flat rows: reading ``reading[j]`` could be catalog star ``star[j]`` (an index)."""

    reading: np.ndarray
    star: np.ndarray
    azimuth_rad: np.ndarray  # at each reading's instant(s): shape (rows, instants per reading)
    elevation_rad: np.ndarray  # unrefracted

    def __len__(self) -> int:
        return int(self.reading.size)


def near(catalog: Catalog, ra_rad, dec_rad, radius_rad) -> tuple[np.ndarray, np.ndarray]:
    """(reading, star) index pairs of the catalog stars within ``radius_rad`` of each direction."""
    ra, dec = np.atleast_1d(ra_rad)[:, None], np.atleast_1d(dec_rad)[:, None]
    sep = arc_rad(ra, dec, catalog.ra_rad[None, :], catalog.dec_rad[None, :])
    return np.nonzero(sep <= np.atleast_1d(radius_rad)[:, None])


def candidate_places(catalog: Catalog, reading: np.ndarray, star: np.ndarray, utc: Time, site: Site,
                     override: eop_mod.EopOverride | None = None, eop_dir=None) -> Candidates:
    """Places of ``catalog[star[j]]`` at the instants ``utc[reading[j]]`` (``utc`` shape (M, k):
    k instants per reading, e.g. the two faces of one unit), one places call."""
    utc = Time(utc, scale="utc")
    utc2 = utc.reshape(utc.shape[0], -1)
    k = utc2.shape[1]
    rows = np.repeat(np.arange(reading.size), k)
    cols = np.tile(np.arange(k), reading.size)
    if reading.size:
        places = observed_places(catalog.take(star[rows]), utc2[reading[rows], cols], site,
                                 override=override, eop_dir=eop_dir)
        az, el = places.azimuth_rad, places.elevation_unrefracted_rad
    else:
        az = el = np.zeros(0)
    return Candidates(reading, star, az.reshape(-1, k), el.reshape(-1, k))


def describe(catalog: Catalog, star: int) -> dict:
    """{hip, name} of a catalog row (name: the crew's name for it, else its catalog label)."""
    hip = int(catalog.hip[star])
    label = catalog.label[star] if catalog.label is not None else ""
    return {"hip": hip or None, "name": display_name(hip) if hip else str(label)}
