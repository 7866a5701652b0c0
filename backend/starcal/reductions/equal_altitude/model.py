"""The equal-altitude observation model: ITRS star directions re-viewed from a trial site.

One observed-places call at the approximate site gives each (star, instant) an ITRS unit
vector once its diurnal aberration is removed (:func:`itrs_directions`); a trial site
(φ, λ) sees that vector in its own east–north–up frame plus its own diurnal aberration
(:func:`model_altaz`). This is paper 001 eq. 1, sin h = sin φ sin δ + cos φ cos δ cos t,
on apparent places and GAST with φ, λ referred to the conventional pole, plus diurnal
aberration, which eq. 1 leaves out.
"""

from __future__ import annotations

import math

import numpy as np

from ...astro.places import Site
from ...astro.spherical import EARTH_ROTATION_RAD_S

SECONDS_OF_TIME_PER_RAD = 43200.0 / math.pi
SPEED_OF_LIGHT_M_S = 299_792_458.0
_WGS84_A_M = 6_378_137.0
_WGS84_E2 = 6.69437999014e-3


def local_frame(latitude_rad, longitude_rad) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """East, north, up unit vectors (ITRS) of the vertical given by (φ, λ)."""
    sp, cp = np.sin(latitude_rad), np.cos(latitude_rad)
    sl, cl = np.sin(longitude_rad), np.cos(longitude_rad)
    east = np.array([-sl, cl, 0.0])
    north = np.array([-sp * cl, -sp * sl, cp])
    up = np.array([cp * cl, cp * sl, sp])
    return east, north, up


def diurnal_aberration_beta(latitude_rad: float, height_m: float) -> float:
    """v/c of the site's rotation velocity (eastward): ω (N + h) cos φ / c, WGS84."""
    n = _WGS84_A_M / math.sqrt(1.0 - _WGS84_E2 * math.sin(latitude_rad) ** 2)
    return EARTH_ROTATION_RAD_S * (n + height_m) * math.cos(latitude_rad) / SPEED_OF_LIGHT_M_S


def itrs_directions(
    azimuth_rad: np.ndarray, elevation_rad: np.ndarray, site: Site
) -> np.ndarray:
    """(N, 3) ITRS directions of topocentric (A, h) at ``site``, its diurnal aberration removed."""
    phi, lam = math.radians(site.latitude_deg), math.radians(site.longitude_deg)
    east, north, up = local_frame(phi, lam)
    ch = np.cos(elevation_rad)
    p = (
        (ch * np.sin(azimuth_rad))[:, None] * east
        + (ch * np.cos(azimuth_rad))[:, None] * north
        + np.sin(elevation_rad)[:, None] * up
    )
    p = p - diurnal_aberration_beta(phi, site.height_m) * east
    return p / np.linalg.norm(p, axis=1)[:, None]


def model_altaz(
    directions: np.ndarray, latitude_rad: float, longitude_rad: float, height_m: float
) -> tuple[np.ndarray, np.ndarray]:
    """Unrefracted azimuth and elevation [rad] of ITRS ``directions`` seen from (φ, λ)."""
    east, north, up = local_frame(latitude_rad, longitude_rad)
    p = directions + diurnal_aberration_beta(latitude_rad, height_m) * east
    p = p / np.linalg.norm(p, axis=1)[:, None]
    e, n, u = p @ east, p @ north, p @ up
    return np.mod(np.arctan2(e, n), 2.0 * np.pi), np.arctan2(u, np.hypot(e, n))


def model_altaz_many(
    directions: np.ndarray, latitude_rad: np.ndarray, longitude_rad: np.ndarray, height_m: float
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`model_altaz` from K trial sites at once: (K, N) azimuth and elevation [rad]."""
    sp, cp = np.sin(latitude_rad)[:, None], np.cos(latitude_rad)[:, None]
    sl, cl = np.sin(longitude_rad)[:, None], np.cos(longitude_rad)[:, None]
    x, y, z = directions[:, 0][None, :], directions[:, 1][None, :], directions[:, 2][None, :]
    n_rad = _WGS84_A_M / np.sqrt(1.0 - _WGS84_E2 * sp**2)
    beta = EARTH_ROTATION_RAD_S * (n_rad + height_m) * cp / SPEED_OF_LIGHT_M_S  # diurnal_aberration_beta
    e = -sl * x + cl * y + beta
    n = -sp * cl * x - sp * sl * y + cp * z
    u = cp * cl * x + cp * sl * y + sp * z
    return np.mod(np.arctan2(e, n), 2.0 * np.pi), np.arctan2(u, np.hypot(e, n))


def polar_motion_shift(latitude_rad, longitude_rad, xp_arcsec, yp_arcsec) -> tuple[float, float]:
    """(Δφ, Δλ) [arcsec] of astronomical coordinates referred to the CIP minus those referred
    to the conventional pole: Δφ = x cos λ − y sin λ, Δλ = (x sin λ + y cos λ) tan φ
    (λ east-positive; x, y the IERS polar motion)."""
    dphi = xp_arcsec * np.cos(longitude_rad) - yp_arcsec * np.sin(longitude_rad)
    dlam = (xp_arcsec * np.sin(longitude_rad) + yp_arcsec * np.cos(longitude_rad)) * np.tan(latitude_rad)
    return float(dphi), float(dlam)
