"""Orienting readings on the sky: one rigid rotation, and the readings it cannot explain.

Measured directions m_i (azimuth, refraction-free elevation) and the theory's topocentric
directions u_i of the named stars at the approximate site differ, for correct sightings, by
one rotation R (m ≈ R·u): the azimuth zero (IA), the site error (latitude and longitude are
rotations of the local frame), and a clock error (a turn about the polar axis) are all
rigid. What is left is small: index error, collimation, noise (arcseconds to arcminutes).
R is Kabsch's least-squares rotation (SVD of Σ u mᵀ, Kabsch 1976); the unit with the largest
angle |m, R·u| is set aside while that angle exceeds ``limit_rad`` and at least
``min_targets`` distinct targets stay, and R is fitted again. A sighting of the wrong star
(a neighbour 1° or more from the named one) is left at its full offset in 2-D, whatever its
direction relative to the arc, where the arc alone sees only its projection.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..astro.spherical import unit_vector


@dataclass
class Orientation:
    rotation: np.ndarray  # 3 × 3, measured ≈ rotation @ theory
    residual_rad: np.ndarray  # angle between each measured direction and the rotated theory
    kept: np.ndarray  # bool
    flagged: list[int] = field(default_factory=list)  # units set aside, in order

    def oriented(self, az_rad, el_rad) -> np.ndarray:
        """Measured directions turned back into the theory's frame (rows of unit vectors)."""
        return unit_vector(az_rad, el_rad) @ self.rotation


def kabsch(theory: np.ndarray, measured: np.ndarray) -> np.ndarray:
    """Proper rotation R minimising Σ |m − R u|² over unit-vector rows u, m."""
    u_, _, vt = np.linalg.svd(theory.T @ measured)
    d = np.sign(np.linalg.det(vt.T @ u_.T)) or 1.0
    return vt.T @ np.diag([1.0, 1.0, d]) @ u_.T


def angle_rad(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angle between unit-vector rows (atan2 form, exact at small angles)."""
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), np.sum(a * b, axis=-1))


def orient(measured_az_rad, measured_el_rad, theory_az_rad, theory_el_rad, key, limit_rad: float,
           min_targets: int = 4) -> Orientation | None:
    """Fit R and set aside the readings that it leaves more than ``limit_rad`` off.

    None when fewer than ``min_targets`` distinct targets (``key``) are read: too few to tell
    a wrong reading from a rotation.
    """
    key = np.asarray(key, dtype=object)
    if np.unique(key).size < min_targets:
        return None
    m = unit_vector(np.asarray(measured_az_rad, float), np.asarray(measured_el_rad, float))
    u = unit_vector(np.asarray(theory_az_rad, float), np.asarray(theory_el_rad, float))
    kept = np.ones(len(key), dtype=bool)
    flagged: list[int] = []
    while True:
        rot = kabsch(u[kept], m[kept])
        r = angle_rad(m, u @ rot.T)
        cand = np.where(kept, r, -1.0)
        worst = int(np.argmax(cand))
        if cand[worst] <= limit_rad:
            break
        trial = kept.copy()
        trial[worst] = False
        if np.unique(key[trial]).size < min_targets:
            break
        flagged.append(worst)
        kept = trial
    return Orientation(rot, r, kept, flagged)
