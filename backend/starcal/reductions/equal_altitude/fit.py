"""Gauss–Newton on (φ, λ, c [, s]) for one group's sightings (paper 001 eq. 1 linearised).

    h_read − h_model(φ, λ) = c + s·R      ∂h/∂φ = cos A,  ∂h/∂λ = cos φ sin A   (λ east +)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...errors import InputError
from .. import least_squares
from .model import model_altaz, model_altaz_many

_MAX_ITERATIONS = 30
_CONVERGED_RAD = 1e-11
#: fewest stars that solve latitude, longitude and the altitude term
MIN_STARS = 3


@dataclass
class GroupData:
    """A group's sightings as the solver needs them."""

    directions: np.ndarray  # (N, 3) ITRS, diurnal aberration removed
    elevation_rad: np.ndarray  # read, unrefracted
    refraction_rad: np.ndarray
    star_key: np.ndarray
    height_m: float
    refraction_scale: bool

    @property
    def n_unknowns(self) -> int:
        return 4 if self.refraction_scale else 3

    def residuals(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(v, A) of every sighting at the solution x = (φ, λ, c [, s])."""
        az, h = model_altaz(self.directions, x[0], x[1], self.height_m)
        v = self.elevation_rad - h - x[2]
        if self.refraction_scale:
            v = v - x[3] * self.refraction_rad
        return v, az


def gauss_newton(
    data: GroupData, used: np.ndarray, x0: np.ndarray
) -> tuple[np.ndarray, least_squares.Fit, int]:
    """(x, fit, iterations) of the sightings ``used``, from ``x0``."""
    x = np.array(x0, dtype=float)
    d = data.directions[used]
    h_read, refr = data.elevation_rad[used], data.refraction_rad[used]
    for k in range(1, _MAX_ITERATIONS + 1):
        az, h = model_altaz(d, x[0], x[1], data.height_m)
        v = h_read - h - x[2]
        cols = [np.cos(az), np.cos(x[0]) * np.sin(az), np.ones(az.size)]
        if data.refraction_scale:
            v = v - x[3] * refr
            cols.append(refr)
        fit = least_squares.solve(np.column_stack(cols), v)
        x = x + fit.dx
        if abs(fit.dx[0]) < _CONVERGED_RAD and abs(fit.dx[1]) < _CONVERGED_RAD:
            return x, fit, k
    raise InputError(
        "the equal-altitude solution did not converge from the approximate site: give "
        "site.latitude_deg / longitude_deg within a few degrees and check the targets",
        "site",
    )




def _model_many(data: GroupData, x: np.ndarray):
    """(v, A) (K, N) of every sighting at each of the K solutions x (K, u)."""
    az, h = model_altaz_many(data.directions, x[:, 0], x[:, 1], data.height_m)
    v = data.elevation_rad[None, :] - h - x[:, 2:3]
    if data.refraction_scale:
        v = v - x[:, 3:4] * data.refraction_rad[None, :]
    return v, az


def gauss_newton_many(
    data: GroupData, used: np.ndarray, x0: np.ndarray, converged_rad: float = _CONVERGED_RAD
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """K subsets at once: ``used`` (K, N) masks, start ``x0`` (u,) → x (K, u), v (K, N) at x,
    converged (K,).

    The same Gauss–Newton as :func:`gauss_newton`, its K normal-equation systems (columns
    scaled) solved together; a subset that does not converge is flagged, not raised.
    """
    k_sets = used.shape[0]
    x = np.tile(np.asarray(x0, dtype=float), (k_sets, 1))
    w = used.astype(float)
    converged = np.zeros(k_sets, dtype=bool)
    for _ in range(_MAX_ITERATIONS):
        v, az = _model_many(data, x)
        cols = [np.cos(az), np.cos(x[:, 0:1]) * np.sin(az), np.ones_like(az)]
        if data.refraction_scale:
            cols.append(np.broadcast_to(data.refraction_rad, az.shape))
        jac = np.stack(cols, axis=2) * w[:, :, None]  # (K, N, u), unused rows zero
        scale = np.sqrt(np.einsum("kni,kni->ki", jac, jac))
        scale[scale == 0] = 1.0
        js = jac / scale[:, None, :]
        normal = np.einsum("kni,knj->kij", js, js)
        rhs = np.einsum("kni,kn->ki", js, v * w)
        try:
            dx = np.linalg.solve(normal, rhs[:, :, None])[:, :, 0] / scale
        except np.linalg.LinAlgError:  # a singular subset: least squares for all
            dx = np.einsum("kij,kj->ki", np.linalg.pinv(normal), rhs) / scale
        x = x + np.where(converged[:, None], 0.0, dx)
        converged |= (np.abs(dx[:, 0]) < converged_rad) & (np.abs(dx[:, 1]) < converged_rad)
        if converged.all():
            break
    v, _az = _model_many(data, x)
    return x, v, converged
