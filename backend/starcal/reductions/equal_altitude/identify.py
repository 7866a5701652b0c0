"""Name the star that was sighted instead of a rejected one.

For every star the robust start rejected, each catalog star within
:data:`IDENTIFY_RADIUS_DEG` of the planned one is a candidate. ONE vectorized
observed-places call (all candidates × their suspect's sighting instants, all groups) at
the approximate site gives ITRS directions (:func:`.model.itrs_directions`); each is seen
from its group's solution (φ, λ, c [, s]) and compared with the elevations read:

    v = h_read − h_model(candidate; φ, λ) − c [− s·R]

The candidate with the smallest RMS v is the identification when that RMS is at most
k·m0 of the group (k = option ``reject_sigma``); otherwise nothing at those instants
explains the readings and ``identified_as`` is null.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import erfa
import numpy as np

from ...astro.catalog import Catalog
from ...astro.eop import EarthOrientation
from ...astro.places import Site, observed_places
from ...astro.spherical import ARCSEC_PER_RAD
from .model import itrs_directions, model_altaz

#: candidates are the catalog stars this close to the planned star
IDENTIFY_RADIUS_DEG = 6.0


@dataclass(frozen=True)
class Suspect:
    """A rejected star: its sightings (rows of the readings) and its group's solution."""

    rows: np.ndarray
    ra_rad: float  # the planned star's catalog place
    dec_rad: float
    hip: int
    solution: np.ndarray  # (φ, λ, c [, s]) rad
    height_m: float
    scale_rad: float  # the group's m0


def _candidates(catalog: Catalog, s: Suspect) -> np.ndarray:
    sep = erfa.seps(s.ra_rad, s.dec_rad, catalog.ra_rad, catalog.dec_rad)
    near = (sep <= math.radians(IDENTIFY_RADIUS_DEG)) & (sep > 1e-7)
    if s.hip:
        near &= catalog.hip != s.hip
    return np.flatnonzero(near)


def _at(eo: EarthOrientation, rows: np.ndarray) -> EarthOrientation:
    """``eo`` at the readings ``rows`` (repeats allowed)."""
    n = np.asarray(eo.dut1_s).size

    def pick(a):
        return np.broadcast_to(np.asarray(a), (n,))[rows]

    return replace(eo, dut1_s=pick(eo.dut1_s), xp_arcsec=pick(eo.xp_arcsec), yp_arcsec=pick(eo.yp_arcsec),
                   predicted=pick(eo.predicted), out_of_range=pick(eo.out_of_range))


def identify(
    suspects: list[Suspect],
    catalog: Catalog,
    utc,
    elevation_rad: np.ndarray,
    refraction_rad: np.ndarray,
    site0: Site,
    k_sigma: float,
    eo: EarthOrientation,
) -> list[dict | None]:
    """``identified_as`` {hip, name, residual_arcsec} (or None) of each suspect; ``eo`` is the
    Earth orientation of the readings' instants (the same values are used at those instants)."""
    cand = [_candidates(catalog, s) for s in suspects]
    star_idx, time_idx, owner, cand_no = [], [], [], []
    for k, (s, c) in enumerate(zip(suspects, cand, strict=True)):
        star_idx.append(np.repeat(c, s.rows.size))
        time_idx.append(np.tile(s.rows, c.size))
        owner.append(np.full(c.size * s.rows.size, k))
        cand_no.append(np.repeat(np.arange(c.size), s.rows.size))
    star_idx, time_idx = np.concatenate(star_idx), np.concatenate(time_idx)
    owner, cand_no = np.concatenate(owner), np.concatenate(cand_no)
    if star_idx.size == 0:
        return [None] * len(suspects)
    places = observed_places(catalog.take(star_idx), utc[time_idx], site0, eo=_at(eo, time_idx))
    directions = itrs_directions(places.azimuth_rad, places.elevation_unrefracted_rad, site0)
    out: list[dict | None] = []
    for k, (s, c) in enumerate(zip(suspects, cand, strict=True)):
        sel = owner == k
        if not sel.any():
            out.append(None)
            continue
        x = s.solution
        _az, h = model_altaz(directions[sel], x[0], x[1], s.height_m)
        rows = time_idx[sel]
        v = elevation_rad[rows] - h - x[2] - (x[3] * refraction_rad[rows] if x.size > 3 else 0.0)
        rms = np.sqrt(np.bincount(cand_no[sel], weights=v * v) / np.bincount(cand_no[sel]))
        best = int(np.argmin(rms))
        if rms[best] > k_sigma * s.scale_rad:
            out.append(None)
            continue
        i = int(c[best])
        hip = int(catalog.hip[i])
        out.append({"hip": hip or None, "name": str(catalog.label[i]) or f"HIP {hip}",
                    "residual_arcsec": round(float(rms[best]) * ARCSEC_PER_RAD, 3)})
    return out
