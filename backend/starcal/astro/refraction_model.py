"""The refraction model a reduction uses, chosen once: ERFA's two-term formula or the ray trace.

``two_term`` (default): ΔZ = A tan Z + B tan³ Z, A and B from ``erfa.refco`` (:mod:`.refraction`),
what astropy's AltAz uses. ``raytrace``: the Hohenkerk & Sinclair integration of SLALIB's
sla_REFRO (:mod:`.refraction_raytrace`), which also needs the observer's height and latitude
(gravity, tropopause) and the lapse rate. Both serve the two directions: readings unrefracted
(observed → vacuum) and observed places refracted (vacuum → observed).

The refraction-model uncertainty of a reading (:meth:`RefractionModel.uncertainty_rad`):
for ``two_term``, |ray trace − two-term| at its elevation and meteo (23″ at 5°, 0.7″ at 10°);
for ``raytrace``, the change for a lapse rate 1 K/km off (0.36″ at 5°, 0.02″ at 10°): the
atmosphere's real temperature profile is what the ray trace cannot know.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import refraction as two_term
from . import refraction_raytrace as raytrace
from .refraction import Meteo

MODELS = ("two_term", "raytrace")
DEFAULT_MODEL = "two_term"
#: lapse-rate error behind the ray trace's stated uncertainty, K/m
LAPSE_RATE_UNCERTAINTY_K_M = 0.001


@dataclass(frozen=True)
class RefractionModel:
    """A model and the site quantities the ray trace needs (ignored by ``two_term``)."""

    name: str = DEFAULT_MODEL
    height_m: float = 0.0
    latitude_deg: float = 45.0
    lapse_rate_k_m: float = raytrace.DEFAULT_LAPSE_RATE_K_M

    def __post_init__(self):
        if self.name not in MODELS:
            raise ValueError(f"unknown refraction model {self.name!r}: use one of {', '.join(MODELS)}")

    def _site(self, lapse_rate_k_m: float | None = None) -> dict:
        return {"height_m": self.height_m, "latitude_rad": np.radians(self.latitude_deg),
                "lapse_rate_k_m": self.lapse_rate_k_m if lapse_rate_k_m is None else lapse_rate_k_m}

    def unrefract_rad(self, elevation_obs_rad, meteo: Meteo) -> np.ndarray:
        """Observed elevation → vacuum elevation [rad]."""
        if self.name == "raytrace":
            return raytrace.unrefract_rad(elevation_obs_rad, meteo, **self._site())
        return two_term.unrefract_rad(elevation_obs_rad, meteo)

    def refract_rad(self, elevation_true_rad, meteo: Meteo) -> np.ndarray:
        """Vacuum elevation → observed elevation [rad]."""
        if self.name == "raytrace":
            return raytrace.refract_rad(elevation_true_rad, meteo, **self._site())
        return two_term.refract_rad(elevation_true_rad, meteo)

    def uncertainty_rad(self, elevation_obs_rad, meteo: Meteo) -> np.ndarray:
        """Refraction-model uncertainty [rad] of observed elevations (see the module notes)."""
        e = np.asarray(elevation_obs_rad, dtype=float)
        traced = raytrace.refraction_of_observed_rad(e, meteo, **self._site())
        if self.name == "two_term":
            return np.abs(traced - two_term.refraction_of_observed_rad(e, meteo))
        off = raytrace.refraction_of_observed_rad(
            e, meteo, **self._site(self.lapse_rate_k_m - LAPSE_RATE_UNCERTAINTY_K_M))
        return np.abs(off - traced)

    def describe(self) -> dict:
        """The provenance of the model: its name, formula and (ray trace) site and lapse rate."""
        if self.name == "raytrace":
            return {"name": "raytrace", "model": raytrace.MODEL_NAME, "height_m": self.height_m,
                    "latitude_deg": self.latitude_deg, "lapse_rate_k_m": self.lapse_rate_k_m,
                    "uncertainty": "change for a lapse rate 1 K/km off"}
        return {"name": "two_term", "model": two_term.MODEL_NAME + ", the default",
                "uncertainty": "|ray trace - two-term| at each reading's elevation and meteo"}
