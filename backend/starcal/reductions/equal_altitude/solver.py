"""One group's least squares: Gauss–Newton on (φ, λ, c [, s]) and the outlier rules.

Observation equation (readings unrefracted with each sighting's own meteo):

    h_read − h_model(φ, λ) = c + s·R      ∂h/∂φ = cos A,  ∂h/∂λ = cos φ sin A

c the altitude term (vertical index error + refraction residual), s the optional refraction
scale, R the refraction removed. First the robust start (:mod:`.robust_start`) rejects
whole stars that disagree with the others; then, from that solution, the sighting rule:
the largest |v| is rejected while |v| > k·m0', m0' = 1.4826·median|v − median v| over the
group's sightings (the rejected stars' left out, single rejected sightings kept, so it
cannot shrink into a rejection cascade), re-solving after each rejection, keeping at
least 3 stars and more sightings than unknowns + 1.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import least_squares
from .fit import MIN_STARS, GroupData, gauss_newton
from .robust_start import StarRejection, reject_wrong_stars


@dataclass
class GroupSolution:
    """One group's least-squares solution (radians inside)."""

    latitude_rad: float
    longitude_rad: float
    altitude_term_rad: float
    refraction_scale: float | None
    covariance: np.ndarray  # of (φ, λ, c [, s]), rad²
    unit_weight_rms_rad: float
    residual_rad: np.ndarray  # every sighting of the group, at the final solution
    used: np.ndarray  # bool
    azimuth_rad: np.ndarray
    rejections: list[tuple[int, float, float, int]] = field(default_factory=list)
    star_rejections: list[StarRejection] = field(default_factory=list)
    iterations: int = 0

    @property
    def sigma_latitude_rad(self) -> float:
        return float(np.sqrt(self.covariance[0, 0]))

    @property
    def sigma_longitude_rad(self) -> float:
        return float(np.sqrt(self.covariance[1, 1]))


def solve_group(
    directions: np.ndarray,
    elevation_rad: np.ndarray,
    refraction_rad: np.ndarray,
    star_key: np.ndarray,
    latitude0_rad: float,
    longitude0_rad: float,
    height_m: float,
    *,
    refraction_scale: bool = False,
    reject_sigma: float = 3.0,
    reject_stars: bool = True,
) -> GroupSolution:
    """Robust start, then Gauss–Newton with the sighting rule (module docstring)."""
    data = GroupData(directions, elevation_rad, refraction_rad, star_key, height_m, refraction_scale)
    n = elevation_rad.size
    x0 = np.array([latitude0_rad, longitude0_rad, 0.0] + ([0.0] if refraction_scale else []))
    used = np.ones(n, dtype=bool)
    star_rejections: list[StarRejection] = []
    if reject_sigma and reject_stars:
        used, star_rejections, x0 = reject_wrong_stars(data, x0, reject_sigma)
    scale_rows = used.copy()  # m0' over the stars kept, single rejected sightings included
    rejections: list[tuple[int, float, float, int]] = []
    iterations = 0
    while True:
        x, fit, k = gauss_newton(data, used, x0)
        iterations += k
        x0 = x
        v_all, az_all = data.residuals(x)
        m0 = least_squares.unit_weight_rms(v_all[used], data.n_unknowns)
        if not reject_sigma or not np.isfinite(m0):
            break
        m0_robust = least_squares.robust_sigma(v_all[scale_rows])
        cand = np.where(used, np.abs(v_all), -1.0)
        worst = int(np.argmax(cand))
        if cand[worst] <= reject_sigma * m0_robust:
            break
        trial = used.copy()
        trial[worst] = False
        if np.unique(star_key[trial]).size < MIN_STARS or trial.sum() <= data.n_unknowns + 1:
            break
        rejections.append((worst, float(v_all[worst]), float(m0_robust), len(rejections) + 1))
        used = trial
    return GroupSolution(
        latitude_rad=float(x[0]),
        longitude_rad=float(x[1]),
        altitude_term_rad=float(x[2]),
        refraction_scale=float(x[3]) if refraction_scale else None,
        covariance=m0**2 * fit.covariance_unit,
        unit_weight_rms_rad=m0,
        residual_rad=v_all,
        used=used,
        azimuth_rad=az_all,
        rejections=rejections,
        star_rejections=star_rejections,
        iterations=iterations,
    )
