"""Low stars and the refraction model, one rule for every method (:func:`.common.prepare`).

Options (all methods): ``refraction_model`` ("two_term", the default, or "raytrace": see
:mod:`starcal.astro.refraction_model`), ``min_elevation_deg`` (default 5: readings below are
refused, each by name) and ``warn_elevation_deg`` (default 15: readings below are accepted
with a warning naming the sighting and its refraction-model uncertainty). Low readings are
listed in the provenance with elevation, refraction removed and that uncertainty (arcsec).
ERFA's two-term formula is 23″ short of the ray trace at 5°, 4.7″ at 7°, 0.7″ at 10°.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..astro.refraction import Meteo
from ..astro.refraction_model import DEFAULT_MODEL, MODELS, RefractionModel
from ..astro.spherical import ARCSEC_PER_RAD
from ..errors import InputError, Problem
from ..exchange import Document
from ..messages import message_of

OPTIONS = {
    "refraction_model": "'two_term' (ERFA refco, the default) or 'raytrace' (Hohenkerk & Sinclair)",
    "min_elevation_deg": "readings below are refused (default 5)",
    "warn_elevation_deg": "readings below are accepted with a warning and their uncertainty (default 15)",
}
MIN_ELEVATION_DEG = 5.0
WARN_ELEVATION_DEG = 15.0


@dataclass(frozen=True)
class ElevationLimits:
    min_elevation_deg: float = MIN_ELEVATION_DEG
    warn_elevation_deg: float = WARN_ELEVATION_DEG


def settings(doc: Document) -> tuple[RefractionModel, ElevationLimits]:
    """The document's refraction model (site height and latitude for the ray trace) and limits."""
    opts = doc.options or {}
    problems = []
    name = opts.get("refraction_model", DEFAULT_MODEL)
    if name not in MODELS:
        problems.append(Problem.of("low_elevation.unknown_model",
                                   "options.refraction_model",
                                   name=name,
                                   models=' or '.join(repr(m) for m in MODELS)))
        name = DEFAULT_MODEL

    def degrees(key: str, default: float) -> float:
        v = opts.get(key, default)
        if isinstance(v, bool) or not isinstance(v, int | float) or not 0.0 <= v <= 90.0:
            problems.append(Problem.of("low_elevation.degrees", f"options.{key}"))
            return default
        return float(v)

    limits = ElevationLimits(degrees("min_elevation_deg", MIN_ELEVATION_DEG),
                             degrees("warn_elevation_deg", WARN_ELEVATION_DEG))
    if problems:
        raise InputError.collect(problems)
    site = doc.site
    model = RefractionModel(name, site.height_m if site else 0.0, site.latitude_deg if site else 45.0)
    return model, limits


def _rows(meteo: Meteo, mask: np.ndarray, n: int) -> Meteo:
    def take(v):
        return np.broadcast_to(np.asarray(v, dtype=float), (n,))[mask]
    return Meteo(take(meteo.pressure_hpa), take(meteo.temperature_c),
                 take(meteo.relative_humidity), take(meteo.wavelength_um))


def uncertainty_arcsec(model: RefractionModel, elevation_obs_rad: np.ndarray, meteo: Meteo,
                       mask: np.ndarray) -> np.ndarray:
    """Refraction-model uncertainty [arcsec] of the rows in ``mask`` (one vectorized call)."""
    n = elevation_obs_rad.size
    return model.uncertainty_rad(elevation_obs_rad[mask], _rows(meteo, mask, n)) * ARCSEC_PER_RAD


def refused(model, limits, fields: list[str], elevation_obs_rad, meteo) -> list[Problem]:
    """A problem for each reading below the minimum elevation, named by its field."""
    el_deg = np.degrees(elevation_obs_rad)
    low = el_deg < limits.min_elevation_deg
    if not low.any():
        return []
    unc = uncertainty_arcsec(model, elevation_obs_rad, meteo, low)
    return [
        Problem.of("low_elevation.below_minimum",
                   f"{fields[k]}.elevation_deg",
                   el_deg=el_deg[k],
                   min_elevation_deg=limits.min_elevation_deg,
                   u=u,
                   uncertainty=message_of("low_elevation.uncertainty_raytrace" if model.name == "raytrace"
                                          else "low_elevation.uncertainty_two_term"))
        for k, u in zip(np.flatnonzero(low), unc, strict=True)
    ]


def low_readings(model, limits, fields: list[str], targets: list[str], elevation_obs_rad,
                 refraction_rad, meteo) -> tuple[list[dict], list[str]]:
    """(the readings below the warning elevation with their uncertainty, one warning each)."""
    el_deg = np.degrees(elevation_obs_rad)
    low = el_deg < limits.warn_elevation_deg
    if not low.any():
        return [], []
    unc = uncertainty_arcsec(model, elevation_obs_rad, meteo, low)
    rows, warnings = [], []
    hint = ("; options.refraction_model = 'raytrace' removes the two-term error"
            if model.name == "two_term" else "")
    for k, u in zip(np.flatnonzero(low), unc, strict=True):
        rows.append({"field": fields[k], "target": targets[k], "elevation_deg": round(float(el_deg[k]), 6),
                     "refraction_arcsec": round(float(refraction_rad[k] * ARCSEC_PER_RAD), 4),
                     "refraction_uncertainty_arcsec": round(float(u), 4)})
        warnings.append(
            f"{fields[k]} ({targets[k]}) at {el_deg[k]:.2f}° is below {limits.warn_elevation_deg:g}° "
            f"(options.warn_elevation_deg): refraction-model uncertainty {u:.2f}\" "
            f"({model.describe()['uncertainty']}){hint}")
    return rows, warnings
