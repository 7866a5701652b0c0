"""Spherical geometry on numpy arrays (radians)."""

from __future__ import annotations

import numpy as np

ARCSEC_PER_RAD = 206264.80624709636
TWO_PI = 2.0 * np.pi
#: the Earth's rotation relative to the stars, rad per UT1 second: the Earth rotation angle
#: advances 1.00273781191135448 turns per UT1 day (IERS Conventions 2010 eq. 5.15, ERFA
#: ``era00``; relative to the celestial intermediate origin). A UT1 second differs from a UTC
#: second by the length-of-day excess (~1 ms/day, ~1e-8): 3 µs over a 5-minute pair, so ω·Δt
#: may take Δt from UTC.
EARTH_ROTATION_RAD_S = 1.00273781191135448 * TWO_PI / 86400.0


def arc_rad(lon1, lat1, lon2, lat2):
    """Great-circle arc between two directions; Vincenty's atan2 form, stable at all arcs.

    Same as acos(sin φ1 sin φ2 + cos φ1 cos φ2 cos Δλ) (the papers' formula) but without
    its loss of precision near 0 and 180°.
    """
    dlon = np.asarray(lon2) - np.asarray(lon1)
    s1, c1 = np.sin(lat1), np.cos(lat1)
    s2, c2 = np.sin(lat2), np.cos(lat2)
    sd, cd = np.sin(dlon), np.cos(dlon)
    num = np.hypot(c2 * sd, c1 * s2 - s1 * c2 * cd)
    den = s1 * s2 + c1 * c2 * cd
    return np.arctan2(num, den)


def wrap_pi(angle_rad):
    """Wrap to (-π, π]."""
    return np.pi - np.mod(np.pi - np.asarray(angle_rad), TWO_PI)


def unit_vector(lon_rad, lat_rad):
    """Direction cosines (…, 3)."""
    cl = np.cos(lat_rad)
    return np.stack([cl * np.cos(lon_rad), cl * np.sin(lon_rad), np.sin(lat_rad)], axis=-1)
