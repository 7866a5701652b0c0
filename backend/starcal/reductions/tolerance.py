"""Time tolerance of an arc pair: how long may the sky turn before the arc is off by ε?

Two directions at declinations δ0, δ1 and hour-angle difference H = α1 − α0 (apparent
places of date) are separated by d(H), cos d = a + b cos H with a = sin δ0 sin δ1,
b = cos δ0 cos δ1. A pair read Δt apart and reduced without time (the paper's classic
mode) compares the true arc d(H) with the measured one d(H − ωΔt), ω the Earth's rotation
relative to the stars (ω = 1.00273781191135448 · 2π / 86400 rad per UT1 second). The tolerance is the
smallest |Δt| (in the pair's own direction) at which |d(H − ωΔt) − d(H)| reaches ε: solved
exactly, not linearised, from cos(H − x) = (cos(d ± ε) − a) / b, so it holds where the
first derivative d′ = b sin H / sin d vanishes (ΔRA ≈ 0° or 180°: the second-order regime
the paper's rule comes from) as well as at ΔRA ≈ 90° (first order: Polaris moves
ω cos δ0 ≈ 0.16"/s across the arc, 1" in about 6 s).

The paper's rule (5 min 24 s for 1", 3 min 49 s for 0.5") solves
1 − cos(ω t) = ε / (ρ cos 89°) with 15°/h: it is this exact tolerance at ΔRA = 0 for a
star on the equator, with δ0 = 89°, and wrong almost everywhere else.
"""

from __future__ import annotations

import numpy as np

from ..astro.spherical import ARCSEC_PER_RAD, EARTH_ROTATION_RAD_S, TWO_PI

#: ω of the arc formulas: another name of :data:`~starcal.astro.spherical.EARTH_ROTATION_RAD_S`
#: (the one definition), kept while reductions/arc_length.py imports it under this name.
OMEGA_RAD_S = EARTH_ROTATION_RAD_S
#: The paper's fixed rule, seconds of time (for reference only).
PAPER_RULE_S = {"tolerance_1as_s": 5 * 60 + 24.0, "tolerance_05as_s": 3 * 60 + 49.0}


def arc_change_rad(dec0, dec1, h_rad, x_rad):
    """d(H − x) − d(H): how much a pair's arc changes when the sky turns by x (rad)."""
    a = np.sin(dec0) * np.sin(dec1)
    b = np.cos(dec0) * np.cos(dec1)
    d0 = np.arccos(np.clip(a + b * np.cos(h_rad), -1.0, 1.0))
    d1 = np.arccos(np.clip(a + b * np.cos(np.asarray(h_rad) - x_rad), -1.0, 1.0))
    return d1 - d0


def rotation_tolerance_rad(dec0, dec1, h_rad, eps_rad, direction):
    """Smallest rotation u > 0 (rad) with |d(H − s·u) − d(H)| = ε, s = ``direction`` (±1).

    ``direction`` 0 means either way (the smaller of the two). Vectorized; ∞ where no
    rotation reaches ε (a star at the pole).
    """
    dec0, dec1, h, s = np.broadcast_arrays(
        np.asarray(dec0, float), np.asarray(dec1, float), np.asarray(h_rad, float),
        np.asarray(direction, float),
    )
    a = np.sin(dec0) * np.sin(dec1)
    b = np.cos(dec0) * np.cos(dec1)
    cos_d0 = np.clip(a + b * np.cos(h), -1.0, 1.0)
    d0 = np.arccos(cos_d0)
    best = np.full(h.shape, np.inf)
    with np.errstate(invalid="ignore", divide="ignore"):
        for target in (d0 + eps_rad, d0 - eps_rad):
            c = (np.cos(target) - a) / b
            ok = (np.abs(c) <= 1.0) & (target >= 0.0) & (target <= np.pi) & (b > 0)
            g = np.arccos(np.clip(c, -1.0, 1.0))
            for root in (h - g, h + g):  # H − x ≡ ±g  ⇒  x ≡ H ∓ g (mod 2π)
                for sign in (1.0, -1.0):
                    u = np.mod(sign * root, TWO_PI)
                    use = ok & ((s == sign) | (s == 0.0)) & (u > 0.0)
                    best = np.where(use & (u < best), u, best)
    return best


def time_tolerance_s(dec0, dec1, h_rad, eps_arcsec, direction):
    """Tolerance in seconds of time for ε (arcsec); see :func:`rotation_tolerance_rad`."""
    return rotation_tolerance_rad(dec0, dec1, h_rad, eps_arcsec / ARCSEC_PER_RAD, direction) / OMEGA_RAD_S


def paper_rule_s(eps_arcsec: float, polaris_dec_deg: float = 89.0, deg_per_hour: float = 15.0) -> float:
    """The paper's derivation: 1 − cos Δλ = ε / (ρ cos δ0), Δλ turned into time at 15°/h."""
    dlam = np.degrees(np.arccos(1.0 - eps_arcsec / (ARCSEC_PER_RAD * np.cos(np.radians(polaris_dec_deg)))))
    return float(dlam / deg_per_hour * 3600.0)
