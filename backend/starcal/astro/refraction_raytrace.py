"""Ray-traced refraction: the Hohenkerk & Sinclair (1985) integration used by SLALIB's sla_REFRO.

Model atmosphere (HMNAO Technical Notes 59 and 63; Explanatory Supplement 1992 §3.281): from
the observer up to the tropopause (11 km above sea level) the temperature falls at the lapse
rate α, dry air and water vapour follow polytropes of exponents γ = g·M_d/(R·α) and δ = 18.36;
above it, an isothermal stratosphere up to 80 km. Refractivity: IAG 1999 group formula (dry
air) + 11.2684e-6·p_w/T (water vapour); saturation pressure from Gill (1982), vapour pressure
from the relative humidity by Crane (1976) 2.5.5; gravity 9.784·(1 − 0.0026 cos 2φ − 2.8e-7 h).

Refraction (vacuum zenith distance − observed), with z the ray's zenith distance at radius r
and n·r·sin z = n₀·r₀·sin z₀ (Snell's law in spherical shells):

    R = ∫ r·(dn/dr) / (n + r·(dn/dr)) dz      over the troposphere, then the stratosphere.

Each layer is integrated in z by Gauss–Legendre quadrature on ``NODES`` fixed nodes (sla_REFRO
uses adaptive Simpson: 16 nodes match its 16,384-strip limit to 0.01 µas, where 64 Simpson
strips are off by 0.7 mas), all rows at once (arrays rows × nodes); r at every node by
Newton's method on n(r)·r = k / sin z.
``refraction_of_observed_rad`` is the direct form (observed → vacuum, as sla_REFRO);
``refract_rad`` inverts it by fixed-point iteration, E_obs = E_true + R(E_obs), to < 0.01 mas at 5°.
"""

from __future__ import annotations

import numpy as np

from . import refraction as two_term
from .refraction import Meteo

MODEL_NAME = ("ray trace, Hohenkerk & Sinclair (1985) as SLALIB sla_REFRO (polytropic troposphere "
              "to 11 km, isothermal stratosphere to 80 km)")
#: suggested troposphere lapse rate (sla_REFRO note 1), K/m
DEFAULT_LAPSE_RATE_K_M = 0.0065
#: Gauss–Legendre nodes per layer (troposphere, stratosphere)
NODES = 16
_NEWTON_STEPS = 4  # from r = k / sin z: 3 steps reach 0.001 µas
_R_GAS = 8314.32  # universal gas constant, J/(kmol K) (Murray 1983)
_M_DRY = 28.9644  # molecular weight of dry air
_M_WATER = 18.0152  # molecular weight of water vapour
_DELTA = 18.36  # exponent of the temperature dependence of water-vapour pressure
_EARTH_RADIUS_M = 6378120.0
_TROPOPAUSE_M = 11000.0
_TOP_M = 80000.0
_MAX_ZENITH_RAD = np.radians(93.0)
_MIN_ZENITH_RAD = 1e-9
_FIXED_POINT_TOL_RAD = 1e-9
_FIXED_POINT_MAX = 30


def _gauss_legendre(nodes: int) -> tuple[np.ndarray, np.ndarray]:
    """Nodes on [0, 1] and weights summing to 1."""
    x, w = np.polynomial.legendre.leggauss(nodes)
    return 0.5 * (x + 1.0), 0.5 * w


class _Atmosphere:
    """The model's constants at the observer, one per row (sla_REFRO's set-up, vectorized)."""

    def __init__(self, meteo: Meteo, height_m, latitude_rad, lapse_rate_k_m, shape):
        def arr(v, lo=-np.inf, hi=np.inf):
            return np.clip(np.broadcast_to(np.asarray(v, dtype=float), shape), lo, hi)[..., None]

        h = arr(height_m, -1e3, _TOP_M)
        t0 = arr(np.asarray(meteo.temperature_c, dtype=float) + 273.15, 100.0, 500.0)
        p = arr(meteo.pressure_hpa, 0.0, 1e4)
        rh = arr(meteo.relative_humidity, 0.0, 1.0)
        wl2 = arr(meteo.wavelength_um, 0.1) ** 2
        alpha = arr(np.abs(np.asarray(lapse_rate_k_m, dtype=float)), 0.001, 0.01)
        g = 9.784 * (1.0 - 0.0026 * np.cos(2.0 * arr(latitude_rad)) - 2.8e-7 * h)
        a = (287.6155 + (1.62887 + 0.01360 / wl2) / wl2) * 273.15e-6 / 1013.25
        self.gamma_alpha = g * _M_DRY / _R_GAS  # g·M_d/R: 1 / (scale height × temperature)
        gamma = self.gamma_alpha / alpha
        t_c = t0 - 273.15
        p_sat = 10.0 ** ((0.7859 + 0.03477 * t_c) / (1.0 + 0.00412 * t_c)) * (
            1.0 + p * (4.5e-6 + 6e-10 * t_c * t_c))
        p_w = np.where(p > 0, rh * p_sat / (1.0 - (1.0 - rh) * p_sat / np.where(p > 0, p, 1.0)), 0.0)
        w = p_w * (1.0 - _M_WATER / _M_DRY) * gamma / (_DELTA - gamma)
        self.c1 = a * (p + w) / t0
        self.c2 = (a * w + 11.2684e-6 * p_w) / t0
        self.c3 = (gamma - 1.0) * alpha * self.c1 / t0
        self.c4 = (_DELTA - 1.0) * alpha * self.c2 / t0
        self.t0, self.alpha, self.gamma_m2 = t0, alpha, gamma - 2.0
        self.r0 = _EARTH_RADIUS_M + h
        self.rt = _EARTH_RADIUS_M + np.maximum(_TROPOPAUSE_M, h)
        self.tt, self.nt, _ = self.troposphere(self.rt)

    def troposphere(self, r):
        """(T, n, r·dn/dr) of the polytropic troposphere at radius ``r``."""
        t = np.clip(self.t0 - self.alpha * (r - self.r0), 100.0, 320.0)
        tau = t / self.t0
        log_tau = np.log(tau)
        dry, wet = np.exp(self.gamma_m2 * log_tau), np.exp((_DELTA - 2.0) * log_tau)
        n = 1.0 + (self.c1 * dry - self.c2 * wet) * tau
        return t, n, r * (-self.c3 * dry + self.c4 * wet)

    def stratosphere(self, r):
        """(n, r·dn/dr) of the isothermal stratosphere at radius ``r``."""
        b = self.gamma_alpha / self.tt
        excess = (self.nt - 1.0) * np.exp(-b * (r - self.rt))
        return 1.0 + excess, -r * b * excess


def _zenith_at(k, r, n):
    """Ray zenith distance where it crosses radius r (index n): sin z = k / (n r)."""
    s = k / (r * n)
    return np.arctan2(s, np.sqrt(np.maximum(1.0 - s * s, 0.0)))


def _layer(profile, k, z_lo, z_hi, nodes):
    """∫ r n' / (n + r n') dz from z_lo to z_hi (rows × 1 each), Gauss–Legendre."""
    frac, weight = _gauss_legendre(nodes)
    z = z_lo + (z_hi - z_lo) * frac
    target = k / np.maximum(np.sin(z), 1e-20)  # n(r)·r at each node
    r = target  # n ≈ 1: start from the vacuum radius
    for _ in range(_NEWTON_STEPS):
        n, rdn = profile(r)
        r = r - (r * n - target) / (n + rdn)
    n, rdn = profile(r)
    f = rdn / (n + rdn)
    return (z_hi - z_lo)[..., 0] * (f @ weight)


def refraction_of_observed_rad(
    elevation_obs_rad,
    meteo: Meteo,
    height_m=0.0,
    latitude_rad=np.pi / 4,
    lapse_rate_k_m=DEFAULT_LAPSE_RATE_K_M,
    nodes: int = NODES,
) -> np.ndarray:
    """Refraction [rad] of an observed elevation (sla_REFRO's ZOBS form), all rows at once."""
    e = np.asarray(elevation_obs_rad, dtype=float)
    shape = np.broadcast_shapes(e.shape, *(np.shape(v) for v in (
        meteo.pressure_hpa, meteo.temperature_c, meteo.relative_humidity, meteo.wavelength_um,
        height_m, latitude_rad, lapse_rate_k_m)))
    atm = _Atmosphere(meteo, height_m, latitude_rad, lapse_rate_k_m, shape)
    z0 = np.clip(np.broadcast_to(np.pi / 2 - e, shape), _MIN_ZENITH_RAD, _MAX_ZENITH_RAD)[..., None]
    _, n0, _ = atm.troposphere(atm.r0)
    k = n0 * atm.r0 * np.sin(z0)
    z_t = _zenith_at(k, atm.rt, atm.nt)
    z_top = _zenith_at(k, _EARTH_RADIUS_M + _TOP_M, atm.stratosphere(_EARTH_RADIUS_M + _TOP_M)[0])
    tropo = _layer(lambda r: atm.troposphere(r)[1:], k, z0, z_t, nodes)
    strato = _layer(atm.stratosphere, k, z_t, z_top, nodes)
    return tropo + strato


def unrefract_rad(elevation_obs_rad, meteo: Meteo, height_m=0.0, latitude_rad=np.pi / 4,
                  lapse_rate_k_m=DEFAULT_LAPSE_RATE_K_M) -> np.ndarray:
    """Observed elevation → vacuum (unrefracted) elevation [rad]."""
    e = np.asarray(elevation_obs_rad, dtype=float)
    return e - refraction_of_observed_rad(e, meteo, height_m, latitude_rad, lapse_rate_k_m)


def refract_rad(elevation_true_rad, meteo: Meteo, height_m=0.0, latitude_rad=np.pi / 4,
                lapse_rate_k_m=DEFAULT_LAPSE_RATE_K_M) -> np.ndarray:
    """Vacuum elevation → observed elevation [rad]: E = E_true + R(E), fixed-point iteration
    over all rows at once from the two-term model's E until no row moves by more than 1e-9 rad
    (0.2 mas). Each step contracts the error by q = |dR/dE| (0.025 at 5°, 0.3 at the horizon),
    so what is left is q/(1 − q) of the last step: < 0.01 mas at 5°, < 0.1 mas at 0°."""
    e_true = np.asarray(elevation_true_rad, dtype=float)
    e = two_term.refract_rad(e_true, meteo)
    for _ in range(_FIXED_POINT_MAX):
        e_next = e_true + refraction_of_observed_rad(e, meteo, height_m, latitude_rad, lapse_rate_k_m)
        step = np.max(np.abs(e_next - e), initial=0.0)
        e = e_next
        if step < _FIXED_POINT_TOL_RAD:
            break
    return e
