"""Robust start: leave-one-star-out consistency, so that one wrong star cannot drag the group.

A sighting of the wrong star (a neighbour 1–4° from the planned one) is off by up to
degrees; least squares over all stars then moves φ, λ so far that the 3σ rule finds
nothing to reject (issue 11: m0 697″, dλ −34 s). Here every star is tested against the
solution of the others (leave one star out; the K subsets' Gauss–Newton runs from the
approximate site as one batched computation):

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

from dataclasses import dataclass

import numpy as np

from .. import least_squares
from .fit import GroupData, gauss_newton_many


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


def _leave_one_out(data: GroupData, used: np.ndarray, stars: np.ndarray, x0: np.ndarray):
    """For each star: (ratio, median |v|, m0', x) against the solution of the other used stars."""
    mine = used[None, :] & (data.star_key[None, :] == stars[:, None])  # (K, N)
    others = used[None, :] & ~mine
    x, converged = gauss_newton_many(data, others, x0)
    out = []
    for k in range(stars.size):
        if not converged[k]:  # the others alone do not converge: no verdict on this star
            out.append((-1.0, 0.0, 0.0, x0))
            continue
        v, _az = data.residuals(x[k])
        scale = least_squares.robust_sigma(v[others[k]])
        med = float(np.median(np.abs(v[mine[k]])))
        out.append(((med / scale if scale > 0 else np.inf), med, scale, x[k]))
    return out


def reject_wrong_stars(
    data: GroupData, x0: np.ndarray, k_sigma: float
) -> tuple[np.ndarray, list[StarRejection], np.ndarray]:
    """(used mask, star rejections, start solution) of one group (module docstring)."""
    used = np.ones(data.star_key.size, dtype=bool)
    n_stars = np.unique(data.star_key).size
    max_rejections = max(1, n_stars // 4)
    rejections: list[StarRejection] = []
    x_start = x0
    while len(rejections) < max_rejections:
        stars = np.unique(data.star_key[used])
        if stars.size - 1 < data.n_unknowns + 1:
            break
        tests = _leave_one_out(data, used, stars, x0)
        best = int(np.argmax([t[0] for t in tests]))
        (ratio, med, scale, x), star = tests[best], stars[best]
        if not ratio > k_sigma:
            break
        rows = np.flatnonzero(used & (data.star_key == star))
        rejections.append(StarRejection(str(star), rows, med, scale, len(rejections) + 1))
        used = used & (data.star_key != star)
        x_start = x
    return used, rejections, x_start
