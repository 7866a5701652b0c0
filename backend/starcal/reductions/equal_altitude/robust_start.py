"""Robust start: leave-one-star-out consistency, so that one wrong star cannot drag the group.

A sighting of the wrong star (a neighbour 1–4° from the planned one) is off by up to
degrees; least squares over all stars then moves φ, λ so far that the 3σ rule finds
nothing to reject (issue 11: m0 697″, dλ −34 s). Here every star is tested against the
solution of the others (leave one star out: the K subsets' Gauss–Newton fits run as one
batched computation, from the all-star solution):

    r_k = median_i |v_ki| / m0'_k

v_ki the residuals of star k's sightings at the solution without star k, m0'_k =
1.4826·median|v − median v| of the other stars' residuals there. The star with the
largest r_k is rejected as a star (all its sightings) when r_k > k_σ (option
``reject_sigma``): its typical sighting would fail the sighting rule at the others'
solution. Repeated on the stars left, at most a quarter of the group's stars and only
while each leave-one-out solution keeps more stars than unknowns. The breakdown point is
that of the star median: one bad star among four or more good ones cannot hide.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from astropy.time import Time

from ...astro.catalog import Catalog
from ...astro.eop import EarthOrientation
from ...astro.places import Site
from ...astro.spherical import ARCSEC_PER_RAD
from ...errors import InputError
from ..identify import describe, near, places_at
from .fit import GroupData, gauss_newton, gauss_newton_many
from .model import itrs_directions, model_altaz

#: candidates for the star sighted instead: the catalog stars this close to the planned star
IDENTIFY_RADIUS_DEG = 6.0


@dataclass(frozen=True)
class StarRejection:
    """A star rejected by the robust start, with the numbers of the test."""

    star: str  # the star key (HIP n or the target)
    rows: np.ndarray  # its sightings, positions within the group
    median_abs_residual_rad: float  # at the solution without it
    scale_rad: float  # m0' of the other stars there
    order: int  # 1 for the first star rejected

    @property
    def ratio(self) -> float:
        return self.median_abs_residual_rad / self.scale_rad


#: convergence of the leave-one-out screening fits (0.2 mas); the final fit goes to 1e-11 rad
_SCREEN_CONVERGED_RAD = 1e-9


def _masked_median(values: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Median of each row of ``values`` (K, N) over its ``mask`` entries (one sort for all rows)."""
    ordered = np.sort(np.where(mask, values, np.inf), axis=1)
    n = mask.sum(axis=1)
    rows = np.arange(values.shape[0])
    return 0.5 * (ordered[rows, (n - 1) // 2] + ordered[rows, n // 2])


def _leave_one_out(data: GroupData, used: np.ndarray, stars: np.ndarray, x0: np.ndarray):
    """For each star: ratio, median |v|, m0' (K,) and x (K, u) against the solution of the other
    used stars; a subset that does not converge gives ratio −1 (no verdict)."""
    mine = used[None, :] & (data.star_key[None, :] == stars[:, None])  # (K, N)
    others = used[None, :] & ~mine
    x, v, converged = gauss_newton_many(data, others, x0, _SCREEN_CONVERGED_RAD)
    centre = _masked_median(v, others)
    scale = 1.4826 * _masked_median(np.abs(v - centre[:, None]), others)
    med = _masked_median(np.abs(v), mine)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(scale > 0, med / scale, np.inf)
    return np.where(converged, ratio, -1.0), med, scale, x


def reject_wrong_stars(
    data: GroupData, x0: np.ndarray, k_sigma: float
) -> tuple[np.ndarray, list[StarRejection], np.ndarray]:
    """(used mask, star rejections, start solution) of one group (module docstring)."""
    used = np.ones(data.star_key.size, dtype=bool)
    n_stars = np.unique(data.star_key).size
    max_rejections = max(1, n_stars // 4)
    rejections: list[StarRejection] = []
    try:  # the screening fits start from the all-star solution (near it when nothing is wrong)
        x_start, _fit, _k = gauss_newton(data, used, x0)
    except InputError:
        x_start = x0
    while len(rejections) < max_rejections:
        stars = np.unique(data.star_key[used])
        if stars.size - 1 < data.n_unknowns + 1:
            break
        ratio, med, scale, x = _leave_one_out(data, used, stars, x_start)
        best = int(np.argmax(ratio))
        if not ratio[best] > k_sigma:
            break
        star = stars[best]
        rows = np.flatnonzero(used & (data.star_key == star))
        rejections.append(StarRejection(str(star), rows, float(med[best]), float(scale[best]),
                                        len(rejections) + 1))
        used = used & (data.star_key != star)
        x_start = x[best]
    return used, rejections, x_start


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


def name_wrong_stars(
    suspects: list[Suspect],
    catalog: Catalog,
    utc: Time,
    elevation_rad: np.ndarray,
    refraction_rad: np.ndarray,
    site0: Site,
    k_sigma: float,
    eo: EarthOrientation,
) -> list[dict | None]:
    """``identified_as`` {hip, name, residual_arcsec} (or None) of each suspect; ``eo`` is the
    Earth orientation of the readings' instants (the same values are used at those instants)."""
    if not suspects:
        return []
    owner_of, star_of = near(catalog, [s.ra_rad for s in suspects], [s.dec_rad for s in suspects],
                             math.radians(IDENTIFY_RADIUS_DEG), [s.hip for s in suspects])
    cand = [star_of[owner_of == k] for k in range(len(suspects))]
    star_idx = np.concatenate([np.repeat(c, s.rows.size) for s, c in zip(suspects, cand, strict=True)])
    time_idx = np.concatenate([np.tile(s.rows, c.size) for s, c in zip(suspects, cand, strict=True)])
    owner = np.concatenate([np.full(c.size * s.rows.size, k)
                            for k, (s, c) in enumerate(zip(suspects, cand, strict=True))])
    cand_no = np.concatenate([np.repeat(np.arange(c.size), s.rows.size)
                              for s, c in zip(suspects, cand, strict=True)])
    if star_idx.size == 0:
        return [None] * len(suspects)
    az, el = places_at(catalog, star_idx, utc[time_idx], site0, eo=eo.at(time_idx))
    directions = itrs_directions(az, el, site0)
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
        out.append({**describe(catalog, int(c[best])),
                    "residual_arcsec": round(float(rms[best]) * ARCSEC_PER_RAD, 3)})
    return out
