"""Atmospheric refraction, ERFA's model (the one astropy's AltAz uses).

ΔZ = A tan Z + B tan³ Z, with Z the observed (refracted) zenith distance and A, B from
``erfa.refco`` (pressure, temperature, relative humidity, wavelength). The inverse used
here (observed → unrefracted) is ERFA ``atoiq``'s; the forward is ``atioq``'s
Newton-corrected form. They are not exact inverses: in a standard atmosphere, observed →
true → observed returns 39 mas off at 5° and 19 mas at 10°, and true → observed → true
68 mas at 5° (docs/refraction.md); the ray trace (:mod:`.refraction_raytrace`) round-trips
to 0.0002 mas.
"""

from __future__ import annotations

from dataclasses import dataclass

import erfa
import numpy as np

#: StarCal's default wavelength: the visual band. astropy's AltAz default of 1 µm
#: refracts about 1 % less (3" at 12° elevation): wrong for eyepiece work.
DEFAULT_WAVELENGTH_UM = 0.55
MODEL_NAME = "ERFA refco/atioq (A tan z + B tan^3 z)"
#: ERFA atioq/atoiq clamp: below this elevation the model is not used.
_CELMIN = 1e-6
_SELMIN = 0.05


@dataclass(frozen=True)
class Meteo:
    """Meteorological conditions, one value or one per sighting."""

    pressure_hpa: np.ndarray | float
    temperature_c: np.ndarray | float
    relative_humidity: np.ndarray | float = 0.5
    wavelength_um: np.ndarray | float = DEFAULT_WAVELENGTH_UM


def standard_atmosphere(height_m: float | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """ISA (ICAO 1993) pressure [hPa] and temperature [°C] at ``height_m``; troposphere."""
    h = np.asarray(height_m, dtype=float)
    temperature_k = 288.15 - 0.0065 * h
    pressure_hpa = 1013.25 * (temperature_k / 288.15) ** 5.255877
    return pressure_hpa, temperature_k - 273.15


STANDARD_RELATIVE_HUMIDITY = 0.5


def coefficients(meteo: Meteo) -> tuple[np.ndarray, np.ndarray]:
    """(A, B) in radians, vectorized erfa.refco."""
    return erfa.refco(
        np.asarray(meteo.pressure_hpa, dtype=float),
        np.asarray(meteo.temperature_c, dtype=float),
        np.asarray(meteo.relative_humidity, dtype=float),
        np.asarray(meteo.wavelength_um, dtype=float),
    )


def refraction_of_observed_rad(elevation_obs_rad: np.ndarray, meteo: Meteo) -> np.ndarray:
    """Refraction [rad] of an observed (refracted) elevation: ΔZ = A tan Z + B tan³ Z (atoiq)."""
    refa, refb = coefficients(meteo)
    e = np.asarray(elevation_obs_rad, dtype=float)
    c = np.maximum(np.cos(e), _CELMIN)  # horizontal component of the unit vector
    s = np.maximum(np.sin(e), _SELMIN)
    tz = c / s
    return (refa + refb * tz * tz) * tz


def unrefract_rad(elevation_obs_rad: np.ndarray, meteo: Meteo) -> np.ndarray:
    """Observed elevation → unrefracted (vacuum) elevation [rad] (ERFA atoiq)."""
    return np.asarray(elevation_obs_rad, dtype=float) - refraction_of_observed_rad(
        elevation_obs_rad, meteo
    )


def refract_rad(elevation_true_rad: np.ndarray, meteo: Meteo) -> np.ndarray:
    """Unrefracted elevation → observed elevation [rad] (ERFA atioq, Newton-corrected)."""
    refa, refb = coefficients(meteo)
    e = np.asarray(elevation_true_rad, dtype=float)
    zhd = np.sin(e)
    r = np.maximum(np.cos(e), _CELMIN)
    z = np.maximum(zhd, _SELMIN)
    tz = r / z
    w = refb * tz * tz
    dz = (refa + w) * tz / (1.0 + (refa + 3.0 * w) / (z * z))
    cosdel = 1.0 - dz * dz / 2.0
    f = cosdel - dz * z / r
    return np.arctan2(cosdel * zhd + dz * r, np.cos(e) * f)
