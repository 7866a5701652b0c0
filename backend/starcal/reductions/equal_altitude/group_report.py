"""A group's block of the report (paper 001 table 4: one group's result, its stars, rejections)."""

from __future__ import annotations

import math
from datetime import UTC, datetime, timedelta

import numpy as np

from ...astro.spherical import ARCSEC_PER_RAD
from ..common import Readings
from .groups import ordered_unique
from .model import SECONDS_OF_TIME_PER_RAD
from .solver import GroupSolution


def _quadrant(az_rad: float) -> str:
    return ("NE", "SE", "SW", "NW")[int(np.mod(az_rad, 2 * np.pi) // (np.pi / 2)) % 4]


def iso(t: datetime) -> str:
    return t.astimezone(UTC).strftime("%Y-%m-%dT%H:%M:%S.%fZ")


def night_of(utc_first: datetime, longitude_deg: float) -> str:
    """The local date of the evening a session belongs to (local mean time − 12 h)."""
    dt = utc_first.astimezone(UTC) + timedelta(hours=longitude_deg / 15.0 - 12.0)
    return dt.date().isoformat()


def wrap_deg(lon_deg: float) -> float:
    """Longitude in [−180°, 180°)."""
    return float((lon_deg + 180.0) % 360.0 - 180.0)


def _rejections(rows: np.ndarray, sol: GroupSolution, readings: Readings, k_sigma: float,
                identified: dict[str, dict | None]) -> list[dict]:
    """Every rejected sighting: the rejected stars' first (robust start), then single sightings."""
    v_as = sol.residual_rad * ARCSEC_PER_RAD
    out = []
    for sr in sol.star_rejections:
        ident = identified.get(sr.star)
        for i in sr.rows:
            out.append({
                "index": int(readings.index[rows[i]]),
                "target": readings.targets[int(rows[i])],
                "residual_arcsec": round(float(v_as[i]), 4),
                "reason": (f"wrong star? at the solution without {sr.star} its sightings' median |v| = "
                           f"{sr.median_abs_residual_rad * ARCSEC_PER_RAD:.2f}\" > {k_sigma:g}·m0' = "
                           f"{k_sigma * sr.scale_rad * ARCSEC_PER_RAD:.2f}\": every sighting of the star "
                           f"rejected (star rejection {sr.order})"),
                "rejected_as": "star",
                "identified_as": ident,
            })
    for i, v, m0, k in sol.rejections:
        out.append({
            "index": int(readings.index[rows[i]]),
            "target": readings.targets[int(rows[i])],
            "residual_arcsec": round(float(v_as[i]), 4),
            "reason": (f"|v| = {abs(v) * ARCSEC_PER_RAD:.2f}\" > {k_sigma:g}·m0' = "
                       f"{k_sigma * m0 * ARCSEC_PER_RAD:.2f}\" (rejection {k})"),
            "rejected_as": "sighting",
            "identified_as": None,
        })
    return out


def group_report(g: str, rows: np.ndarray, sol: GroupSolution, readings: Readings, keys, opts,
                 mjd_all: np.ndarray, stamps: list[datetime], identified: dict[str, dict | None]):
    """The group's report block and the values its rules are checked on."""
    used = sol.used
    v_as = sol.residual_rad * ARCSEC_PER_RAD
    gkeys = keys[rows]
    stars = []
    per_quadrant = {"NE": 0, "SE": 0, "SW": 0, "NW": 0}
    counts = []
    rejected_stars = {sr.star for sr in sol.star_rejections}
    for key in ordered_unique(gkeys):
        s = gkeys == key
        su = s & used
        az = float(np.arctan2(np.sin(sol.azimuth_rad[s]).mean(), np.cos(sol.azimuth_rad[s]).mean()))
        q = _quadrant(az)
        per_quadrant[q] += int(su.any())
        counts.append(int(s.sum()))
        stars.append({
            "target": readings.targets[int(rows[np.flatnonzero(s)[0]])],
            "hip": int(readings.stars.hip[int(rows[np.flatnonzero(s)[0]])]),
            "n_sightings": int(s.sum()),
            "n_used": int(su.sum()),
            "azimuth_deg": round(float(np.degrees(np.mod(az, 2 * np.pi))), 3),
            "quadrant": q,
            "mean_residual_arcsec": round(float(v_as[su].mean()), 4) if su.any() else None,
            "rms_residual_arcsec": round(float(np.sqrt((v_as[su] ** 2).mean())), 4) if su.any() else None,
            "rejected_as_star": key in rejected_stars,
            "identified_as": identified.get(key) if key in rejected_stars else None,
        })
    rejected = _rejections(rows, sol, readings, opts.reject_sigma, identified)
    n = int(rows.size)
    frac = len(rejected) / n
    mjd = mjd_all[rows]
    first, last = int(rows[np.argmin(mjd)]), int(rows[np.argmax(mjd)])
    duration_min = float((mjd.max() - mjd.min()) * 1440.0)
    lat_deg = math.degrees(sol.latitude_rad)
    lon_deg = wrap_deg(math.degrees(sol.longitude_rad))
    cov = sol.covariance
    corr = cov[0, 1] / math.sqrt(cov[0, 0] * cov[1, 1])
    flag_reasons = []
    if frac > 0.2:
        flag_reasons.append(f"{len(rejected)} of {n} sightings rejected: more than 1/5 of the group")
    rep = {
        "group": g,
        "latitude_deg": lat_deg,
        "longitude_deg": lon_deg,
        "sigma_latitude_arcsec": round(sol.sigma_latitude_rad * ARCSEC_PER_RAD, 5),
        "sigma_longitude_s": round(sol.sigma_longitude_rad * SECONDS_OF_TIME_PER_RAD, 6),
        "unit_weight_rms_arcsec": round(sol.unit_weight_rms_rad * ARCSEC_PER_RAD, 4),
        "altitude_term_arcsec": round(sol.altitude_term_rad * ARCSEC_PER_RAD, 4),
        "sigma_altitude_term_arcsec": round(math.sqrt(cov[2, 2]) * ARCSEC_PER_RAD, 4),
        "correlation_latitude_longitude": round(float(corr), 4),
        "n_sightings": int(used.sum()),
        "n_sightings_total": n,
        "n_stars": len(stars),
        "n_stars_rejected": len(rejected_stars),
        "stars_per_quadrant": per_quadrant,
        "stars": stars,
        "rejected": rejected,
        "rejected_fraction": round(frac, 6),
        "flagged": bool(flag_reasons),
        "flag_reasons": flag_reasons,
        "first_utc": iso(stamps[first]),
        "last_utc": iso(stamps[last]),
        "duration_min": round(duration_min, 4),
        "night": night_of(stamps[first], lon_deg),
        "mean_elevation_deg": round(float(np.degrees(readings.elevation_obs_rad[rows].mean())), 4),
        "iterations": sol.iterations,
    }
    if sol.refraction_scale is not None:
        rep["refraction_scale"] = round(sol.refraction_scale, 6)
        rep["sigma_refraction_scale"] = round(math.sqrt(cov[3, 3]), 6)
        corr_cs = cov[2, 3] / math.sqrt(cov[2, 2] * cov[3, 3])
        rep["correlation_altitude_term_refraction_scale"] = round(float(corr_cs), 4)
        if abs(corr_cs) > 0.99:
            flag_reasons.append(
                f"the refraction scale and the altitude term correlate at {corr_cs:+.3f}: at one altitude "
                "they cannot be told apart; sight stars at two altitudes or leave refraction_scale off")
            rep["flagged"] = True
    values = {
        "min_sightings_per_star": min(counts),
        "max_sightings_per_star": max(counts),
        "n_stars": len(stars),
        "n_sightings": n,
        "duration_min": duration_min,
        "unit_weight_rms_arcsec": sol.unit_weight_rms_rad * ARCSEC_PER_RAD,
        "sigma_longitude_s": sol.sigma_longitude_rad * SECONDS_OF_TIME_PER_RAD,
        "sigma_latitude_arcsec": sol.sigma_latitude_rad * ARCSEC_PER_RAD,
        "rejected_fraction": frac,
    }
    return rep, values


