"""The equal-altitude plan (docs/design.md §1d): stars crossing one altitude, balanced by quadrant."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from astropy.time import Time, TimeDelta

from ..astro.catalog import Catalog
from ..astro.places import Site, observed_places
from ..astro.refraction import Meteo, refract_rad, standard_atmosphere
from ..astro.spherical import EARTH_ROTATION_RAD_S
from ..astro.stars import default_catalog
from ..errors import InputError, Problem
from .common import bright, check_site, chinese_name, grid, iso, site_dict, stars_by_grid

QUADRANTS = ("NE", "SE", "SW", "NW")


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


def plan_equal_altitude(
    site: Site,
    start_utc: Time,
    options: EqualAltitudePlanOptions | None = None,
    catalog: Catalog | None = None,
    meteo: Meteo | None = None,
    eop_dir: Path | None = None,
) -> dict:
    """Stars crossing ``altitude_deg`` (as read) within the window, balanced over quadrants."""
    o = options or EqualAltitudePlanOptions()
    problems: list[Problem] = []
    check_site(site, problems)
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
    cand = bright(cat, o.max_mag)
    reach = (np.pi / 2 - np.abs(phi - cat.dec_rad[cand]) >= h_true) & (
        np.abs(phi + cat.dec_rad[cand]) - np.pi / 2 <= h_true)
    cand = cand[reach]
    sub = cat.take(cand)
    offsets = grid(o.window_s, o.grid_step_s)
    _az, el, eo = stars_by_grid(sub, start, offsets, site, eop_dir=eop_dir)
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
    max_rate = EARTH_ROTATION_RAD_S * np.cos(phi)
    ok = (t_s >= 0.0) & (t_s <= o.window_s) & (np.abs(rate) >= o.min_rate_fraction * max_rate)
    az_deg = np.degrees(op.azimuth_rad) % 360.0
    quad = np.floor(az_deg / 90.0).astype(int) % 4
    chosen = _balanced_pick(np.flatnonzero(ok), quad, stars.mag, t_s, o.n_stars, o.min_gap_s)
    chosen.sort(key=lambda j: t_s[j])
    out = []
    for j in chosen:
        out.append({
            "target": str(stars.label[j]),
            "name_zh": chinese_name(stars.hip[j]),
            "hip": int(stars.hip[j]),
            "mag": round(float(stars.mag[j]), 2),
            "crossing_utc": iso(start + TimeDelta(float(t_s[j]), format="sec")),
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
        "start_utc": iso(start),
        "window_s": o.window_s,
        "altitude_deg": o.altitude_deg,
        "unrefracted_altitude_deg": round(float(np.degrees(h_true)), 6),
        "site": site_dict(site),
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
