"""Independent refraction truth: SLALIB's own sla_REFRO (Fortran, via pyslalib), one reading at a time.

Hohenkerk & Sinclair's integration as Wallace wrote it (adaptive Simpson, 16,384 strips at
most, here to 1e-12 rad). ``refract_rad`` inverts it the plain way, reading by reading.
"""

from __future__ import annotations

import math

import numpy as np
from pyslalib import slalib

EPS_RAD = 1e-12


def _rows(*values):
    return np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in values))


def refraction_rad(el_obs_rad, pressure_hpa, temperature_c, rh, wavelength_um=0.55, height_m=0.0,
                   latitude_rad=math.pi / 4, lapse_rate_k_m=0.0065):
    """sla_REFRO of each observed elevation (vacuum minus observed zenith distance)."""
    rows = _rows(el_obs_rad, pressure_hpa, temperature_c, rh, wavelength_um, height_m, latitude_rad,
                 lapse_rate_k_m)
    out = [slalib.sla_refro(math.pi / 2 - e, h, t + 273.15, p, r, w, phi, tlr, EPS_RAD)
           for e, p, t, r, w, h, phi, tlr in zip(*(a.ravel() for a in rows), strict=True)]
    return np.reshape(out, rows[0].shape)


def refract_rad(el_true_rad, *meteo, **site):
    """Observed elevation of each vacuum elevation: E = E_true + sla_REFRO(E), iterated."""
    el_true = np.asarray(el_true_rad, dtype=float)
    e = el_true.copy()
    for _ in range(40):
        e = el_true + refraction_rad(e, *meteo, **site)
    return e
