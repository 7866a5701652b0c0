"""Robust start: leave-one-star-out consistency, so that one wrong star cannot drag the group.

A sighting of the wrong star (a neighbour 1–4° from the planned one) is off by up to
degrees; least squares over all stars then moves φ, λ so far that the 3σ rule finds
nothing to reject (issue 11: m0 697″, dλ −34 s). Here every star is tested against the
solution of the others (leave one star out, Gauss–Newton from the approximate site):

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

from ...errors import InputError
from .. import least_squares
from .fit import GroupData, gauss_newton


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


def _leave_one_out(data: GroupData, used: np.ndarray, star: str, x0: np.ndarray):
    """(ratio, median |v|, m0', x) of ``star`` against the solution of the other used stars."""
    mine = used & (data.star_key == star)
    others = used & ~mine
    try:
        x, _fit, _k = gauss_newton(data, others, x0)
    except InputError:  # the others alone do not converge: no verdict on this star
        return -1.0, 0.0, 0.0, x0
    v, _az = data.residuals(x)
    scale = least_squares.robust_sigma(v[others])
    med = float(np.median(np.abs(v[mine])))
    return (med / scale if scale > 0 else np.inf), med, scale, x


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
        tests = [(_leave_one_out(data, used, s, x0), s) for s in stars]
        (ratio, med, scale, x), star = max(tests, key=lambda t: t[0][0])
        if not ratio > k_sigma:
            break
        rows = np.flatnonzero(used & (data.star_key == star))
        rejections.append(StarRejection(str(star), rows, med, scale, len(rejections) + 1))
        used = used & (data.star_key != star)
        x_start = x
    return used, rejections, x_start
