"""Observing plans: which stars to sight, where and when (pure core, no I/O).

Two planners, both vectorized (one astropy/ERFA call for all stars × instants of a
time grid, never a loop over stars):

* :func:`plan_arc_length` — the star arc-length method (docs/design.md §1a): stars inside a usable
  elevation band for the whole window, spread in azimuth, each with its *untimed* (classic
  mode) tolerance against Polaris: the largest |Δt| between the Polaris and the star
  sighting for which the sky rotation changes the arc by less than 1" (and 0.5"), from
  cos d(Δt) = sin δ0 sin δ1 + cos δ0 cos δ1 cos(α1 − α0 − ω Δt) on apparent places of date.
  Optionally only stars more than 90° from Polaris (the paper's preference).
* :func:`plan_equal_altitude` — the multi-star equal-altitude method (docs/design.md §1d): 12–16
  stars that cross a chosen altitude (as read, refracted) within the hour, balanced over
  the four azimuth quadrants and spaced in time, with crossing instant and azimuth.

Each planned star carries its catalog place (``ra_deg``, ``dec_deg``: ICRS at the catalog
epoch, J1991.25 for Hipparcos-2), so the tablet keeps the catalog subset of its night; the
arc-length plan adds the apparent place of date used for the tolerances.
  Crossings are found on a coarse grid and refined by Newton steps (two more vectorized
  calls), to well under a second.
"""

from __future__ import annotations

from dataclasses import dataclass
from datetime import datetime

import numpy as np
from astropy.time import Time, TimeDelta

from .astro.catalog import Catalog
from .astro.names import names_table
from .astro.places import Site, apparent_places, observed_places
from .astro.refraction import (
    _CELMIN,
    _SELMIN,
    DEFAULT_WAVELENGTH_UM,
    MODEL_NAME,
    STANDARD_RELATIVE_HUMIDITY,
    Meteo,
    refract_rad,
    standard_atmosphere,
)
from .astro.spherical import ARCSEC_PER_RAD, EARTH_ROTATION_RAD_S, arc_rad
from .astro.stars import default_catalog
from .errors import InputError, Problem

POLARIS_HIP = 11767
#: ω: the Earth's rotation relative to the stars, rad per UT1 second (docs/design.md §1a)
OMEGA_RAD_S = EARTH_ROTATION_RAD_S
#: the paper's fixed untimed rule, for reference: 5 min 24 s for 1", 3 min 49 s for 0.5"
PAPER_TOLERANCE_1AS_S = 324.0
PAPER_TOLERANCE_05AS_S = 229.0
#: largest tolerance searched [s]; longer ones are reported as this value with ``capped``
MAX_TOLERANCE_S = 1800
QUADRANTS = ("NE", "SE", "SW", "NW")
#: ephemeris grid of the arc-length plan: step [s] and margin before / after the window [s].
#: 4-point Lagrange interpolation of the unit vectors on a 60 s grid errs by < 1e-5" (tested:
#: tests/core/test_plan_ephemeris.py); values are kept to 1e-9° (0.0000036").
EPHEMERIS_STEP_S = 60.0
EPHEMERIS_MARGIN_S = 1800.0
EPHEMERIS_DECIMALS = 9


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


@dataclass(frozen=True)
class EqualAltitudePlanOptions:
    """Choices of the equal-altitude planner."""

    altitude_deg: float = 45.0  # as read on the instrument (refracted)
    n_stars: int = 14
    max_mag: float = 5.0
    window_s: float = 3600.0
    min_gap_s: float = 150.0  # between the crossings of two chosen stars
    min_rate_fraction: float = 0.3  # of the fastest possible altitude rate 15°/h · cos φ
    grid_step_s: float = 300.0


def _check_site(site: Site, problems: list[Problem]) -> None:
    if not (-90.0 <= site.latitude_deg <= 90.0) or not np.isfinite(site.latitude_deg):
        problems.append(Problem("site.latitude_deg", "must be a number within [-90, 90] degrees"))
    if not (-180.0 <= site.longitude_deg <= 360.0) or not np.isfinite(site.longitude_deg):
        problems.append(Problem("site.longitude_deg", "must be a number within [-180, 360] degrees"))
    if not (-500.0 <= site.height_m <= 9000.0) or not np.isfinite(site.height_m):
        problems.append(Problem("site.height_m", "must be within [-500, 9000] m"))


def _grid(window_s: float, step_s: float) -> np.ndarray:
    """Offsets [s] from the start: 0, step, …, window (at least the two ends)."""
    n = max(int(np.ceil(window_s / step_s)), 1)
    return np.linspace(0.0, window_s, n + 1)


def _stars_by_grid(cat: Catalog, start: Time, offsets_s: np.ndarray, site: Site, eop_dir=None):
    """Observed places of every star at every grid instant: arrays (n_stars, n_times)."""
    n, m = len(cat), offsets_s.size
    stars = cat.take(np.repeat(np.arange(n), m))
    utc = start + TimeDelta(np.tile(offsets_s, n), format="sec")
    op = observed_places(stars, utc, site, eop_dir=eop_dir)
    return op.azimuth_rad.reshape(n, m), op.elevation_unrefracted_rad.reshape(n, m), op.eop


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
        d = arc_rad(ra0_rad + sign * OMEGA_RAD_S * dt, dec0_rad, ra, dec)
        over = np.abs(d - d0) > limit
        first = np.where(over.any(axis=1), over.argmax(axis=1).astype(float), float(max_s))
        out = np.minimum(out, first)  # argmax index k is Δt = k + 1 s: last good Δt is k
    return out


def _chinese_name(hip: int) -> str | None:
    entry = names_table().get(int(hip))
    return entry.chinese_name or None if entry else None


def _bright(cat: Catalog, max_mag: float) -> np.ndarray:
    return np.flatnonzero(np.isfinite(cat.mag) & (cat.mag <= max_mag))


def arc_ephemeris(
    cat: Catalog,
    site: Site,
    start_utc: Time,
    window_s: float,
    step_s: float = EPHEMERIS_STEP_S,
    margin_s: float = EPHEMERIS_MARGIN_S,
    eop_dir=None,
) -> dict:
    """Topocentric unrefracted Az/El of every star of ``cat`` on a regular time grid (JSON-ready).

    The theory of the arc-length method's compensated mode (observed places with zero
    pressure: diurnal aberration and polar motion in, refraction out), so that the tablet can
    interpolate each end of a pair at its own instant and compute a provisional residual
    offline. One vectorized ERFA call for all stars × instants. The grid runs from
    ``margin_s`` before the start to ``margin_s`` after the window's end, every ``step_s``.
    """
    start = Time(start_utc, scale="utc") - TimeDelta(margin_s, format="sec")
    n = int(np.ceil((window_s + 2.0 * margin_s) / step_s))
    offsets = np.arange(n + 1, dtype=float) * step_s
    az, el, eo = _stars_by_grid(cat, start, offsets, site, eop_dir=eop_dir)
    p_std, t_std = standard_atmosphere(site.height_m)
    start_dt = start.utc.to_datetime()
    return {
        "start_utc": _iso(start),
        "start_unix_ms": round((start_dt - _UNIX_EPOCH).total_seconds() * 1000.0, 3),
        "step_s": float(step_s),
        "n_times": int(offsets.size),
        "end_utc": _iso(start + TimeDelta(offsets[-1], format="sec")),
        "interpolation": "4-point Lagrange on the unit vectors (x north, y east, z up)",
        "theory": ("topocentric unrefracted directions (ERFA apco/atioq as astropy AltAz, zero "
                   "pressure, IAU 2006/2000A, diurnal aberration and polar motion included): the "
                   "compensated mode's theory"),
        "site": {"latitude_deg": site.latitude_deg, "longitude_deg": site.longitude_deg,
                 "height_m": site.height_m},
        "targets": [
            {"target": str(cat.label[i]), "hip": int(cat.hip[i]),
             "azimuth_deg": np.round(np.degrees(az[i]) % 360.0, EPHEMERIS_DECIMALS).tolist(),
             "elevation_deg": np.round(np.degrees(el[i]), EPHEMERIS_DECIMALS).tolist()}
            for i in range(len(cat))
        ],
        "refraction": {
            "model": MODEL_NAME,
            "removal": "ERFA atoiq: E = E_obs - (A + B tan^2 z) tan z, tan z = max(cos E, "
                       f"{_CELMIN:g}) / max(sin E, {_SELMIN:g}); A, B from ERFA refco",
            "wavelength_um": DEFAULT_WAVELENGTH_UM,
            "standard_pressure_hpa": round(float(p_std), 6),
            "standard_temperature_c": round(float(t_std), 6),
            "standard_relative_humidity": STANDARD_RELATIVE_HUMIDITY,
            "celmin": _CELMIN,
            "selmin": _SELMIN,
        },
        "provenance": {
            "catalog": {"name": cat.name, "description": cat.description},
            "eop": eo.provenance(),
        },
    }


def plan_arc_length(
    site: Site, start_utc: Time, options: ArcPlanOptions | None = None, catalog: Catalog | None = None,
    eop_dir=None,
) -> dict:
    """Stars for a Polaris → star → Polaris night starting at ``start_utc`` (JSON-ready dict)."""
    o = options or ArcPlanOptions()
    problems: list[Problem] = []
    _check_site(site, problems)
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
    cand = _bright(cat, o.max_mag)
    cand = cand[cand != pol]
    idx = np.concatenate([[pol], cand])
    sub = cat.take(idx)
    offsets = _grid(o.window_s, o.grid_step_s)
    az, el, eo = _stars_by_grid(sub, start, offsets, site, eop_dir=eop_dir)
    mid = start + TimeDelta(o.window_s / 2.0, format="sec")
    ra, dec, _ = apparent_places(sub, mid + TimeDelta(np.zeros(len(sub)), format="sec"),
                                 eop_dir=eop_dir)
    el_deg = np.degrees(el)
    polaris_el_deg = el_deg[0]
    in_band = np.all((el_deg >= o.min_elevation_deg) & (el_deg <= o.max_elevation_deg), axis=1)
    arc_deg = np.degrees(arc_rad(ra[0], dec[0], ra, dec))
    ok = in_band & (arc_deg >= o.min_arc_from_polaris_deg)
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
            "name_zh": _chinese_name(sub.hip[i]),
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
    return {
        "method": "arc_length",
        "start_utc": _iso(start),
        "window_s": o.window_s,
        "site": {"latitude_deg": site.latitude_deg, "longitude_deg": site.longitude_deg,
                 "height_m": site.height_m},
        "options": {**o.__dict__},
        "polaris": {
            "target": "Polaris", "hip": POLARIS_HIP, "name_zh": _chinese_name(POLARIS_HIP),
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
        "ephemeris": arc_ephemeris(sub.take(np.array([0] + [int(k[j]) for j in chosen], dtype=int)),
                                   site, start, o.window_s, eop_dir=eop_dir),
    }


def _arc_notes(stars: list[dict], o: ArcPlanOptions, polaris_el_deg: float) -> list[str]:
    notes = []
    if polaris_el_deg < 5.0:
        notes.append("Polaris is below 5° here: the arc-length method needs Polaris in view")
    if len(stars) < o.n_stars:
        notes.append(f"only {len(stars)} of {o.n_stars} azimuth sectors hold a usable star: widen the "
                     "elevation band or raise max_mag")
    return notes


_UNIX_EPOCH = datetime(1970, 1, 1)


def _iso(t: Time) -> str:
    return t.utc.isot + "Z" if "." in t.utc.isot else t.utc.isot + ".000Z"


def plan_equal_altitude(
    site: Site,
    start_utc: Time,
    options: EqualAltitudePlanOptions | None = None,
    catalog: Catalog | None = None,
    meteo: Meteo | None = None,
    eop_dir=None,
) -> dict:
    """Stars crossing ``altitude_deg`` (as read) within the window, balanced over quadrants."""
    o = options or EqualAltitudePlanOptions()
    problems: list[Problem] = []
    _check_site(site, problems)
    if not (10.0 <= o.altitude_deg <= 80.0):
        problems.append(Problem("altitude_deg", "choose an altitude between 10° and 80°"))
    if not (3 <= o.n_stars <= 40):
        problems.append(Problem("n_stars", "choose between 3 and 40 stars (the standard asks 12–16)"))
    if not (600.0 <= o.window_s <= 4 * 3600.0):
        problems.append(Problem("window_s", "the window must be between 10 min and 4 h"))
    if problems:
        raise InputError.collect(problems)
    cat = catalog if catalog is not None else default_catalog()
    start = Time(start_utc, scale="utc")
    phi = np.radians(site.latitude_deg)
    h0 = np.radians(o.altitude_deg)
    if meteo is None:
        p, t = standard_atmosphere(site.height_m)
        meteo = Meteo(float(p), float(t))
    # the unrefracted altitude that reads as h0
    h_true = float(h0 - (refract_rad(h0, meteo) - h0))
    # stars that can reach h_true at all: |φ − δ| ≤ 90° − h (upper culmination above h)
    cand = _bright(cat, o.max_mag)
    reach = (np.pi / 2 - np.abs(phi - cat.dec_rad[cand]) >= h_true) & (
        np.abs(phi + cat.dec_rad[cand]) - np.pi / 2 <= h_true)
    cand = cand[reach]
    sub = cat.take(cand)
    offsets = _grid(o.window_s, o.grid_step_s)
    _az, el, eo = _stars_by_grid(sub, start, offsets, site, eop_dir=eop_dir)
    f = el - h_true
    cross = (f[:, :-1] * f[:, 1:] <= 0.0) & (f[:, :-1] != f[:, 1:])
    has = cross.any(axis=1)
    rows = np.flatnonzero(has)
    seg = cross[rows].argmax(axis=1)
    f0, f1 = f[rows, seg], f[rows, seg + 1]
    step = offsets[1] - offsets[0]
    rate = (f1 - f0) / step  # rad/s
    t_s = offsets[seg] + step * f0 / (f0 - f1)
    stars = sub.take(rows)
    for _ in range(2):  # Newton refinement, vectorized over all crossing stars
        op = observed_places(stars, start + TimeDelta(t_s, format="sec"), site, eop_dir=eop_dir)
        t_s = t_s + (h_true - op.elevation_unrefracted_rad) / rate
    op = observed_places(stars, start + TimeDelta(t_s, format="sec"), site, eop_dir=eop_dir)
    max_rate = OMEGA_RAD_S * np.cos(phi)
    ok = (t_s >= 0.0) & (t_s <= o.window_s) & (np.abs(rate) >= o.min_rate_fraction * max_rate)
    az_deg = np.degrees(op.azimuth_rad) % 360.0
    quad = np.floor(az_deg / 90.0).astype(int) % 4
    chosen = _balanced_pick(np.flatnonzero(ok), quad, stars.mag, t_s, o.n_stars, o.min_gap_s)
    chosen.sort(key=lambda j: t_s[j])
    out = []
    for j in chosen:
        out.append({
            "target": str(stars.label[j]),
            "name_zh": _chinese_name(stars.hip[j]),
            "hip": int(stars.hip[j]),
            "mag": round(float(stars.mag[j]), 2),
            "crossing_utc": _iso(start + TimeDelta(float(t_s[j]), format="sec")),
            "crossing_offset_s": round(float(t_s[j]), 1),
            "azimuth_deg": round(float(az_deg[j]), 3),
            "quadrant": QUADRANTS[int(quad[j])],
            "rising": bool(rate[j] > 0),
            "elevation_rate_deg_min": round(float(np.degrees(rate[j]) * 60.0), 4),
            "ra_deg": round(float(np.degrees(stars.ra_rad[j])), 6),
            "dec_deg": round(float(np.degrees(stars.dec_rad[j])), 6),
        })
    counts = {q: sum(1 for s in out if s["quadrant"] == q) for q in QUADRANTS}
    notes = []
    if len(out) < o.n_stars:
        notes.append(f"only {len(out)} of {o.n_stars} stars cross {o.altitude_deg:g}° in the window with "
                     f"{o.min_gap_s:g} s between crossings: raise max_mag or change the altitude")
    empty = [q for q, c in counts.items() if c == 0]
    if empty:
        notes.append(f"no star in quadrant(s) {', '.join(empty)}: the solution will be poorly conditioned")
    return {
        "method": "equal_altitude",
        "start_utc": _iso(start),
        "window_s": o.window_s,
        "altitude_deg": o.altitude_deg,
        "unrefracted_altitude_deg": round(float(np.degrees(h_true)), 6),
        "site": {"latitude_deg": site.latitude_deg, "longitude_deg": site.longitude_deg,
                 "height_m": site.height_m},
        "options": {**o.__dict__},
        "stars": out,
        "quadrant_counts": counts,
        "n_candidates": int(ok.sum()),
        "n_searched": int(len(sub)),
        "notes": notes,
        "eop": eo.provenance(),
    }


def _balanced_pick(cand: np.ndarray, quad: np.ndarray, mag: np.ndarray, t_s: np.ndarray,
                   n: int, min_gap_s: float) -> list[int]:
    """Round-robin over the quadrants, brightest first, keeping ``min_gap_s`` between crossings.

    In each round the quadrant with the fewest candidates left chooses first, so a sparse
    quadrant is not crowded out of the hour by the bright stars of a rich one.
    """
    queues = [list(cand[quad[cand] == q][np.argsort(mag[cand[quad[cand] == q]])]) for q in range(4)]
    picked: list[int] = []
    while len(picked) < n and any(queues):
        for q in sorted(range(4), key=lambda q: len(queues[q])):
            queue = queues[q]
            while queue:
                j = int(queue.pop(0))
                if all(abs(t_s[j] - t_s[p]) >= min_gap_s for p in picked):
                    picked.append(j)
                    break
            if len(picked) >= n:
                break
    return picked
