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

from dataclasses import dataclass

import numpy as np

from ...errors import InputError
from .fit import GroupData, gauss_newton, gauss_newton_many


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
