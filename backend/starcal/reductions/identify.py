"""Which catalog star did the observer actually read? Candidates near a reading, at its instants.

The one candidate search of both methods that name a wrong star (:mod:`.arc_blunders`,
:mod:`.equal_altitude.robust_start`). For M readings, each with the catalog direction of the
star it was entered as and a search radius, the candidates are the other catalog stars within
that radius (ICRS at the catalog epoch, one vectorized arc over M × catalog); their topocentric
unrefracted places at the readings' instants come from ONE
:func:`~starcal.astro.places.observed_places` call for all (candidate, instant) rows
(:func:`places_at`). What "matches" is the caller's test (the arc method compares the
compensated arc from Polaris, equal altitude the elevations at its group's solution); the
match is named by :func:`describe`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from astropy.time import Time

from ..astro import eop as eop_mod
from ..astro.catalog import Catalog
from ..astro.names import display_name
from ..astro.places import Site, observed_places
from ..astro.spherical import arc_rad

#: a catalog row closer than this to the entered star is the entered star itself (0.02")
SAME_PLACE_RAD = 1e-7


@dataclass
class Candidates:
    """Flat rows: reading ``reading[j]`` could be catalog star ``star[j]`` (an index)."""

    reading: np.ndarray
    star: np.ndarray
    azimuth_rad: np.ndarray  # at each reading's instant(s): shape (rows, instants per reading)
    elevation_rad: np.ndarray  # unrefracted

    def __len__(self) -> int:
        return int(self.reading.size)


def near(catalog: Catalog, ra_rad, dec_rad, radius_rad, hip=None) -> tuple[np.ndarray, np.ndarray]:
    """(reading, star) index pairs of the catalog stars within ``radius_rad`` of each direction.

    The entered star itself is left out: a row at its place (closer than
    :data:`SAME_PLACE_RAD`) and, when ``hip`` (per direction) gives its HIP number, any row of
    that number.
    """
    ra, dec = np.atleast_1d(ra_rad)[:, None], np.atleast_1d(dec_rad)[:, None]
    sep = arc_rad(ra, dec, catalog.ra_rad[None, :], catalog.dec_rad[None, :])
    keep = (sep <= np.atleast_1d(radius_rad)[:, None]) & (sep > SAME_PLACE_RAD)
    if hip is not None:
        hip = np.broadcast_to(np.atleast_1d(hip), (ra.shape[0],))[:, None]
        keep &= (hip == 0) | (catalog.hip[None, :] != hip)
    reading, star = np.nonzero(keep)
    return reading, star


def places_at(catalog: Catalog, star: np.ndarray, utc: Time, site: Site,
              eo: eop_mod.EarthOrientation | None = None, override: eop_mod.EopOverride | None = None,
              eop_dir: Path | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Azimuth and unrefracted elevation [rad] of ``catalog[star[j]]`` at ``utc[j]`` (one call).

    ``eo``: the Earth orientation already found for these instants (one value per row),
    else it is looked up (``override``, ``eop_dir``).
    """
    places = observed_places(catalog.take(star), utc, site, eo=eo, override=override, eop_dir=eop_dir)
    return places.azimuth_rad, places.elevation_unrefracted_rad


def candidate_places(catalog: Catalog, reading: np.ndarray, star: np.ndarray, utc: Time, site: Site,
                     override: eop_mod.EopOverride | None = None, eop_dir: Path | None = None) -> Candidates:
    """Places of ``catalog[star[j]]`` at the instants ``utc[reading[j]]`` (``utc`` shape (M, k):
    k instants per reading, e.g. the two faces of one unit), one places call."""
    utc = Time(utc, scale="utc")
    utc2 = utc.reshape(utc.shape[0], -1)
    k = utc2.shape[1]
    rows = np.repeat(np.arange(reading.size), k)
    cols = np.tile(np.arange(k), reading.size)
    if reading.size:
        az, el = places_at(catalog, star[rows], utc2[reading[rows], cols], site,
                           override=override, eop_dir=eop_dir)
    else:
        az = el = np.zeros(0)
    return Candidates(reading, star, az.reshape(-1, k), el.reshape(-1, k))


def describe(catalog: Catalog, star: int) -> dict:
    """{hip, name} of a catalog row (name: the crew's name for it, else its catalog label)."""
    hip = int(catalog.hip[star])
    return {"hip": hip or None, "name": display_name(hip) if hip else str(catalog.label[star])}
