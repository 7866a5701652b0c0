"""The arc-length plan (docs/design.md §1a): stars in an elevation band, spread in azimuth.

Each star carries its *untimed* (classic mode) tolerance against Polaris, the largest |Δt|
between the Polaris and the star sighting for which the sky rotation changes the arc by less
than 1" (and 0.5"): cos d(Δt) = sin δ0 sin δ1 + cos δ0 cos δ1 cos(α1 − α0 − ω Δt), apparent
places of date.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from astropy.time import Time, TimeDelta

from ..astro.catalog import Catalog
from ..astro.places import Site, apparent_places
from ..astro.spherical import ARCSEC_PER_RAD, EARTH_ROTATION_RAD_S, arc_rad
from ..astro.stars import default_catalog
from ..errors import InputError, Problem
from .common import (
    POLARIS_HIP,
    bright,
    check_site,
    chinese_name,
    grid,
    iso,
    site_dict,
    stars_by_grid,
)
from .ephemeris import BRIGHT_MAX_MAG, arc_ephemeris, bright_floor_deg, bright_in_view

#: the paper's fixed untimed rule, for reference: 5 min 24 s for 1", 3 min 49 s for 0.5"
PAPER_TOLERANCE_1AS_S = 324.0
PAPER_TOLERANCE_05AS_S = 229.0
#: largest tolerance searched [s]; longer ones are reported as this value with ``capped``
MAX_TOLERANCE_S = 1800


@dataclass(frozen=True)
class ArcPlanOptions:
    """Choices of the arc-length planner (angles in degrees, times in seconds)."""

    min_elevation_deg: float = 15.0
    max_elevation_deg: float = 70.0
    n_stars: int = 12
    max_mag: float = 4.0
    window_s: float = 3600.0
    far_from_polaris: bool = False  # only stars more than 90° from Polaris
    min_arc_from_polaris_deg: float = 10.0
    long_tolerance_s: float = 120.0  # a pair at least this tolerant is marked "long"
    grid_step_s: float = 600.0
    bright_table: bool = True  # carry the bright-star table in the ephemeris (planning.ephemeris)


def untimed_tolerance_s(
    ra0_rad, dec0_rad, ra_rad, dec_rad, limit_arcsec: float, max_s: int = MAX_TOLERANCE_S
) -> np.ndarray:
    """Classic-mode tolerance [s] of each pair (Polaris α0, δ0; star α, δ; apparent of date).

    The smallest |Δt| (either sign, 1 s steps, both sightings' order) at which the arc between
    Polaris at one instant and the star at the other differs from the simultaneous arc by
    ``limit_arcsec``: |d(Δt) − d(0)| with cos d(Δt) = sin δ0 sin δ + cos δ0 cos δ cos(α − α0 − ωΔt).
    ``max_s`` when the limit is not reached within ±``max_s``.
    """
    ra, dec = np.atleast_1d(ra_rad)[:, None], np.atleast_1d(dec_rad)[:, None]
    dt = np.arange(1, max_s + 1, dtype=float)[None, :]
    d0 = arc_rad(ra0_rad, dec0_rad, ra, dec)
    limit = limit_arcsec / ARCSEC_PER_RAD
    out = np.full(ra.shape[0], float(max_s))
    for sign in (1.0, -1.0):  # two array passes (star after / before Polaris), not a star loop
        d = arc_rad(ra0_rad + sign * EARTH_ROTATION_RAD_S * dt, dec0_rad, ra, dec)
        over = np.abs(d - d0) > limit
        first = np.where(over.any(axis=1), over.argmax(axis=1).astype(float), float(max_s))
        out = np.minimum(out, first)  # argmax index k is Δt = k + 1 s: last good Δt is k
    return out


def plan_arc_length(
    site: Site, start_utc: Time, options: ArcPlanOptions | None = None, catalog: Catalog | None = None,
    eop_dir: Path | None = None,
) -> dict:
    """Stars for a Polaris → star → Polaris night starting at ``start_utc`` (JSON-ready dict)."""
    o = options or ArcPlanOptions()
    problems: list[Problem] = []
    check_site(site, problems)
    if not (0.0 <= o.min_elevation_deg < o.max_elevation_deg <= 89.0):
        problems.append(Problem("min_elevation_deg",
                                "the band needs 0 ≤ min_elevation_deg < max_elevation_deg ≤ 89"))
    if not (1 <= o.n_stars <= 60):
        problems.append(Problem("n_stars", "choose between 1 and 60 stars"))
    if not (60.0 <= o.window_s <= 6 * 3600.0):
        problems.append(Problem("window_s", "the window must be between 60 s and 6 h"))
    if problems:
        raise InputError.collect(problems)
    cat = catalog if catalog is not None else default_catalog()
    start = Time(start_utc, scale="utc")
    pol = cat.index_of_hip(POLARIS_HIP)
    if pol is None:
        raise InputError("the catalog holds no Polaris (HIP 11767)", "catalog")
    # the bright-star table's stars ride on the candidates' grid (its window samples)
    cand = bright(cat, max(o.max_mag, BRIGHT_MAX_MAG) if o.bright_table else o.max_mag)
    cand = cand[cand != pol]
    idx = np.concatenate([[pol], cand])
    sub = cat.take(idx)
    offsets = grid(o.window_s, o.grid_step_s)
    az, el, eo = stars_by_grid(sub, start, offsets, site, eop_dir=eop_dir)
    mid = start + TimeDelta(o.window_s / 2.0, format="sec")
    ra, dec, _ = apparent_places(sub, mid + TimeDelta(np.zeros(len(sub)), format="sec"),
                                 eop_dir=eop_dir)
    el_deg = np.degrees(el)
    polaris_el_deg = el_deg[0]
    in_band = np.all((el_deg >= o.min_elevation_deg) & (el_deg <= o.max_elevation_deg), axis=1)
    arc_deg = np.degrees(arc_rad(ra[0], dec[0], ra, dec))
    ok = in_band & (arc_deg >= o.min_arc_from_polaris_deg) & (sub.mag <= o.max_mag)
    ok[0] = False
    if o.far_from_polaris:
        ok &= arc_deg > 90.0
    k = np.flatnonzero(ok)
    tol1 = untimed_tolerance_s(ra[0], dec[0], ra[k], dec[k], 1.0)
    tol05 = untimed_tolerance_s(ra[0], dec[0], ra[k], dec[k], 0.5)
    jmid = offsets.size // 2
    az_mid = np.degrees(az[k, jmid]) % 360.0
    # spread: one star per azimuth sector, the most tolerant (then brightest) in each
    sector = np.floor(az_mid / (360.0 / o.n_stars)).astype(int)
    order = np.lexsort((sub.mag[k], -np.minimum(tol1, MAX_TOLERANCE_S), sector))
    chosen = []
    seen: set[int] = set()
    for j in order:  # a walk over the sorted candidate indices (bookkeeping, no ERFA)
        if sector[j] not in seen:
            seen.add(int(sector[j]))
            chosen.append(int(j))
    chosen.sort(key=lambda j: az_mid[j])
    stars = []
    for j in chosen:
        i = int(k[j])
        stars.append({
            "target": str(sub.label[i]),
            "name_zh": chinese_name(sub.hip[i]),
            "hip": int(sub.hip[i]),
            "mag": round(float(sub.mag[i]), 2),
            "azimuth_deg": round(float(az_mid[j]), 3),
            "elevation_deg": round(float(el_deg[i, jmid]), 3),
            "elevation_start_deg": round(float(el_deg[i, 0]), 3),
            "elevation_end_deg": round(float(el_deg[i, -1]), 3),
            "arc_from_polaris_deg": round(float(arc_deg[i]), 3),
            "delta_ra_deg": round(float(np.degrees((ra[i] - ra[0]) % (2 * np.pi))), 3),
            "tolerance_1as_s": float(tol1[j]),
            "tolerance_05as_s": float(tol05[j]),
            "tolerance_capped": bool(tol1[j] >= MAX_TOLERANCE_S),
            "long_tolerance": bool(tol1[j] >= o.long_tolerance_s),
            "apparent_ra_deg": round(float(np.degrees(ra[i])), 6),
            "apparent_dec_deg": round(float(np.degrees(dec[i])), 6),
            "ra_deg": round(float(np.degrees(sub.ra_rad[i])), 6),
            "dec_deg": round(float(np.degrees(sub.dec_rad[i])), 6),
        })
    sequence = []
    for s in stars:
        sequence += [{"target": "Polaris", "role": "polaris"}, {"target": s["target"], "role": "star"}]
    if stars:
        sequence.append({"target": "Polaris", "role": "polaris"})
    planned = np.array([0] + [int(k[j]) for j in chosen], dtype=int)
    bright_cat, bright_info = None, None
    if o.bright_table:
        floor_deg = bright_floor_deg(o.min_elevation_deg)
        view = bright_in_view(sub.mag, el_deg, floor_deg)
        view[planned] = False
        bright_cat = sub.take(np.flatnonzero(view))
        bright_info = {"elevation_floor_deg": floor_deg,
                       "rule": (f"catalog stars with mag ≤ {BRIGHT_MAX_MAG:g} whose unrefracted "
                                f"elevation reaches {floor_deg:g}° during the window, not planned")}
    return {
        "method": "arc_length",
        "start_utc": iso(start),
        "window_s": o.window_s,
        "site": site_dict(site),
        "options": {**o.__dict__},
        "polaris": {
            "target": "Polaris", "hip": POLARIS_HIP, "name_zh": chinese_name(POLARIS_HIP),
            "azimuth_deg": round(float(np.degrees(az[0, jmid]) % 360.0), 3),
            "elevation_deg": round(float(polaris_el_deg[jmid]), 3),
            "apparent_ra_deg": round(float(np.degrees(ra[0])), 6),
            "apparent_dec_deg": round(float(np.degrees(dec[0])), 6),
            "ra_deg": round(float(np.degrees(sub.ra_rad[0])), 6),
            "dec_deg": round(float(np.degrees(sub.dec_rad[0])), 6),
        },
        "stars": stars,
        "sequence": sequence,
        "n_candidates": int(k.size),
        "paper_tolerance_1as_s": PAPER_TOLERANCE_1AS_S,
        "paper_tolerance_05as_s": PAPER_TOLERANCE_05AS_S,
        "notes": _arc_notes(stars, o, polaris_el_deg[jmid]),
        "eop": eo.provenance(),
        "ephemeris": arc_ephemeris(sub.take(planned), site, start, o.window_s, eop_dir=eop_dir,
                                   bright=bright_cat, bright_info=bright_info),
    }


def _arc_notes(stars: list[dict], o: ArcPlanOptions, polaris_el_deg: float) -> list[str]:
    notes = []
    if polaris_el_deg < 5.0:
        notes.append("Polaris is below 5° here: the arc-length method needs Polaris in view")
    if len(stars) < o.n_stars:
        notes.append(f"only {len(stars)} of {o.n_stars} azimuth sectors hold a usable star: widen the "
                     "elevation band or raise max_mag")
    return notes
