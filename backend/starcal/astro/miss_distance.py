"""Miss distance (脱靶量): the star's direction from the encoder direction and the tracker's
offset of the star image from the boresight, exactly on the sphere.

The camera measures the star's position in its focal plane: standard (gnomonic, tangent-
plane) coordinates at the boresight, x to the right and y up in the image. Turned by the
camera rotation θ (counter-clockwise from the instrument's axes, seen looking out along the
boresight), they are the offsets along increasing azimuth (ξ) and elevation (η):

    ξ = x cos θ − y sin θ,   η = x sin θ + y cos θ            (face left)

On face right the telescope is transited: the image is turned by 180° about the line of
sight, so ξ and η change sign. The star is then the inverse gnomonic projection of (ξ, η)
at the boresight (A₀, E₀), ERFA ``tpsts`` (a = A, b = E, ξ along ∂/∂A):

    s ∝ b̂ + ξ ê_A + η ê_E,   b̂ = (cos E₀ cos A₀, cos E₀ sin A₀, sin E₀)

exact at every elevation: ``dA = ξ / cos E`` is its first-order form, wrong near the zenith.
"""

from __future__ import annotations

import erfa
import numpy as np

ARCSEC_PER_RAD = 180.0 * 3600.0 / np.pi


def camera_to_horizontal(miss_x_rad: np.ndarray, miss_y_rad: np.ndarray, camera_rotation_rad,
                         face_right: np.ndarray | bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Camera-frame standard coordinates → (ξ along azimuth, η along elevation), radians."""
    c, s = np.cos(camera_rotation_rad), np.sin(camera_rotation_rad)
    x, y = np.asarray(miss_x_rad, dtype=float), np.asarray(miss_y_rad, dtype=float)
    sign = np.where(face_right, -1.0, 1.0)
    return sign * (x * c - y * s), sign * (x * s + y * c)


def star_direction(azimuth_rad: np.ndarray, elevation_rad: np.ndarray, xi_rad: np.ndarray,
                   eta_rad: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(azimuth in [0, 2π), elevation) of the star at tangent-plane offsets (ξ, η) from the
    boresight (A₀, E₀), all radians, vectorized: ERFA ``tpsts``."""
    a, b = erfa.tpsts(np.asarray(xi_rad, dtype=float), np.asarray(eta_rad, dtype=float),
                      np.asarray(azimuth_rad, dtype=float), np.asarray(elevation_rad, dtype=float))
    return np.mod(a, 2.0 * np.pi), b
