"""Steps every reduction shares: targets → stars, times, meteo, refraction, provenance."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import erfa
import numpy as np
from astropy.time import Time

from .. import __version__
from ..astro import eop as eop_mod
from ..astro.catalog import Catalog
from ..astro.refraction import (
    DEFAULT_WAVELENGTH_UM,
    STANDARD_RELATIVE_HUMIDITY,
    Meteo,
    standard_atmosphere,
)
from ..astro.refraction_model import RefractionModel
from ..astro.stars import default_catalog, resolve_targets
from ..errors import InputError, Problem
from ..exchange import Document, SightingIn
from . import low_elevation
from .bursts import screen_document
from .low_elevation import ElevationLimits
from .miss_distance import corrected_readings_deg

#: how refraction meets the readings, unless a method says otherwise (provenance)
UNREFRACT_MODE = "removed from each reading with its own meteo (observed -> vacuum elevation)"


@dataclass
class ReductionContext:
    """What a reduction may use besides its input: the catalog and the user EOP directory."""

    catalog: Catalog | None = None
    eop_dir: Path | None = None

    @property
    def effective_catalog(self) -> Catalog:
        return self.catalog if self.catalog is not None else default_catalog()


@dataclass
class Readings:
    """N sightings as arrays, refraction removed, with the bookkeeping of how."""

    index: np.ndarray  # position of each row in doc.sightings
    targets: list[str]
    stars: Catalog
    azimuth_rad: np.ndarray
    elevation_obs_rad: np.ndarray
    elevation_rad: np.ndarray  # unrefracted
    refraction_rad: np.ndarray
    meteo: Meteo
    utc: Time | None
    eo: eop_mod.EarthOrientation | None
    notes: list[str] = field(default_factory=list)  # meteo fallbacks and low-elevation warnings
    miss_distance: dict | None = None  # how the readings were corrected by the tracker's offsets
    bursts: dict | None = None  # frame bursts: per-burst mean, scatter, count, rejected frames
    refraction_model: RefractionModel = field(default_factory=RefractionModel)
    limits: ElevationLimits = field(default_factory=ElevationLimits)
    low_elevation: list[dict] = field(default_factory=list)
    meteo_notes: list[str] = field(default_factory=list)

    def timed(self) -> tuple[Time, eop_mod.EarthOrientation]:
        """(utc, eo) of readings that have instants (every one, when prepared with ``need_utc``)."""
        if self.utc is None or self.eo is None:
            raise ValueError("these readings have no instants: prepare them with need_utc=True")
        return self.utc, self.eo


def eop_override(doc: Document) -> eop_mod.EopOverride | None:
    if doc.eop is None:
        return None
    return eop_mod.EopOverride(doc.eop.dut1_s, doc.eop.xp_arcsec, doc.eop.yp_arcsec)


def meteo_for(doc: Document, rows: list[SightingIn]) -> tuple[Meteo, list[str]]:
    """Each sighting's own T/P/RH/λ; missing values fall back to a standard atmosphere."""
    height = doc.site.height_m if doc.site else 0.0
    p_std, t_std = standard_atmosphere(height)
    notes: list[str] = []
    def pick(name: str, default: float) -> np.ndarray:
        vals = [getattr(s, name) for s in rows]
        missing = sum(v is None for v in vals)
        if missing:
            notes.append(
                f"{missing} of {len(rows)} sightings lack {name}: standard value {default:.4g} used"
                + (f" (ISA at {height:.0f} m)" if name in ("pressure_hpa", "temperature_c") else "")
            )
        return np.array([default if v is None else v for v in vals], dtype=float)
    meteo = Meteo(
        pressure_hpa=pick("pressure_hpa", float(p_std)),
        temperature_c=pick("temperature_c", float(t_std)),
        relative_humidity=pick("relative_humidity", STANDARD_RELATIVE_HUMIDITY),
        wavelength_um=pick("wavelength_um", DEFAULT_WAVELENGTH_UM),
    )
    return meteo, notes


def times_of(rows: list[SightingIn], index: np.ndarray, required: bool) -> Time | None:
    missing = [int(i) for i, s in zip(index, rows, strict=True) if s.utc is None]
    if missing and required:
        raise InputError.collect(
            [Problem(f"sightings[{i}].utc", "required by this method: give the instant in UTC")
             for i in missing]
        )
    if missing:
        return None
    return utc_times([s.utc for s in rows])


def utc_times(instants: list) -> Time:
    """UTC datetimes → one astropy Time via vectorized ``erfa.dtf2d`` (leap-second aware, µs kept),
    without astropy's per-object parsing."""
    fields = np.array(
        [(t.year, t.month, t.day, t.hour, t.minute, t.second + t.microsecond * 1e-6) for t in instants],
        dtype=float,
    ).reshape(-1, 6)
    y, mo, d, h, mi = (fields[:, k].astype(int) for k in range(5))
    jd1, jd2 = erfa.dtf2d("UTC", y, mo, d, h, mi, fields[:, 5])
    return Time(jd1, jd2, format="jd", scale="utc", precision=6)


def prepare(
    doc: Document, ctx: ReductionContext, *, need_utc: bool, include_excluded: bool = False
) -> Readings:
    """Validate and vectorize the sightings of ``doc`` (excluded ones left out)."""
    index = np.array(
        [i for i, s in enumerate(doc.sightings) if include_excluded or not s.excluded], dtype=int
    )
    if index.size == 0:
        raise InputError("every sighting is excluded: nothing to reduce", "sightings")
    rows = [doc.sightings[i] for i in index]
    bursts = None
    if any(s.burst is not None for s in rows):  # frame bursts: outlying frames rejected first
        keep, bursts = screen_document(doc, rows, index, *corrected_readings_deg(doc, rows, index)[:2])
        index, rows = index[keep], [r for r, k in zip(rows, keep, strict=True) if k]
    model, limits = low_elevation.settings(doc)
    meteo, meteo_notes = meteo_for(doc, rows)
    el_read = np.radians([s.elevation_deg for s in rows])  # as read: refused before any correction
    problems = low_elevation.refused(model, limits, [f"sightings[{i}]" for i in index], el_read, meteo)
    targets = [s.target for s in rows]
    stars: Catalog | None = None
    try:
        stars = resolve_targets(targets, ctx.catalog, field="sightings[{i}].target")
    except InputError as exc:
        # re-number the problems by the sighting's position in the document
        for p in exc.problems:
            if p.field and p.field.startswith("sightings["):
                k = int(p.field[len("sightings["):p.field.index("]")])
                p.field = f"sightings[{int(index[k])}]" + p.field[p.field.index("]") + 1:]
        problems.extend(exc.problems)
    if problems or stars is None:  # an unresolved target is a problem
        raise InputError.collect(problems)
    az_deg, el_deg, miss = corrected_readings_deg(doc, rows, index)  # the tracker's miss distance
    el_obs = np.radians(el_deg)
    el = model.unrefract_rad(el_obs, meteo)
    low, low_warnings = low_elevation.low_readings(
        model, limits, [f"sightings[{doc.source_index(int(i))}]" for i in index],
        [str(stars.label[k] or targets[k]) for k in range(len(targets))], el_obs, el_obs - el, meteo)
    utc = times_of(rows, index, need_utc)
    eo = eop_mod.earth_orientation(utc, eop_override(doc), ctx.eop_dir) if utc is not None else None
    return Readings(
        index=index,
        targets=targets,
        stars=stars,
        azimuth_rad=np.radians(az_deg) % (2 * np.pi),
        elevation_obs_rad=el_obs,
        elevation_rad=el,
        refraction_rad=el_obs - el,
        meteo=meteo,
        utc=utc,
        eo=eo,
        notes=meteo_notes + low_warnings,
        miss_distance=miss,
        bursts=bursts,
        refraction_model=model,
        limits=limits,
        low_elevation=low,
        meteo_notes=meteo_notes,
    )


def provenance(ctx: ReductionContext, readings: Readings, refraction_mode: str = UNREFRACT_MODE,
               **extra) -> dict:
    """The ``provenance`` block of every report: catalog, EOP, the refraction model and mode,
    the elevation limits and the low readings with their refraction-model uncertainty."""
    cat = readings.stars
    out = {
        "software": f"starcal {__version__}",
        "catalog": {"name": cat.name, "description": cat.description},
        "eop": readings.eo.provenance() if readings.eo is not None else None,
        "refraction": {
            **readings.refraction_model.describe(),
            "mode": refraction_mode,
            "wavelength_um": sorted({float(w) for w in np.atleast_1d(readings.meteo.wavelength_um)}),
            "min_elevation_deg": readings.limits.min_elevation_deg,
            "warn_elevation_deg": readings.limits.warn_elevation_deg,
            "low_elevation": list(readings.low_elevation),
            "notes": list(readings.meteo_notes),
        },
    }
    if readings.miss_distance is not None:
        out["miss_distance"] = readings.miss_distance
    if readings.bursts is not None:
        out["bursts"] = readings.bursts
    out.update(extra)
    return out
