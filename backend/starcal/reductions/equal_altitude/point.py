"""The point result over the groups: mean, eq. 9 spread, deviations (table 5), eq. 6-8 limits."""

from __future__ import annotations

import math

import numpy as np

from ...astro.spherical import ARCSEC_PER_RAD
from ...standards import difference_limit
from .group_report import wrap_deg
from .model import polar_motion_shift
from .options import Options

#: eq. 9 gives the point's σ from this many groups on (below: the formal errors of the mean)
MIN_GROUPS_EQ9 = 3


def _eq9(deviations: np.ndarray) -> float:
    """Eq. 9: m = sqrt(Σv² / (n(n − 1))) over the n group deviations (n ≥ 2)."""
    n = deviations.size
    return float(np.sqrt((deviations**2).sum() / (n * (n - 1))))


def point_result(used: list[dict], groups: list[dict], solutions, readings, opts: Options,
                 known_latitude_deg: float | None, known_longitude_deg: float | None):
    """Mean of the groups, its σ, deviations (table 5) and eq. 6-8 limits.

    σ by eq. 9, m = sqrt(Σv² / (n(n − 1))), from 3 groups on; with 1 or 2 groups the formal
    error of the mean, sqrt(Σσ_i²)/n (eq. 9 with n = 2 has one degree of freedom: its
    ratio to the true error has a Cauchy-like spread). ``sigma_kind`` says which.
    """
    n = len(used)
    lat = np.array([r["latitude_deg"] for r in used])
    lon0 = used[0]["longitude_deg"]
    lon = lon0 + np.array([((r["longitude_deg"] - lon0 + 180.0) % 360.0) - 180.0 for r in used])
    lat_mean, lon_mean = float(lat.mean()), float(lon.mean())
    dev_lat_as = (lat - lat_mean) * 3600.0
    dev_lon_s = (lon - lon_mean) * 240.0
    sig_lat = np.array([r["sigma_latitude_arcsec"] for r in used])
    sig_lon = np.array([r["sigma_longitude_s"] for r in used])
    formal_lat = float(np.sqrt((sig_lat**2).sum()) / n)
    formal_lon = float(np.sqrt((sig_lon**2).sum()) / n)
    eq9_lat = _eq9(dev_lat_as) if n >= 2 else None
    eq9_lon = _eq9(dev_lon_s) if n >= 2 else None
    if n >= MIN_GROUPS_EQ9:
        m_lat, m_lon, kind = _eq9(dev_lat_as), _eq9(dev_lon_s), "eq9"
        source = "eq. 9: sqrt(sum v^2 / (n (n - 1))) over the group results"
    else:
        m_lat, m_lon, kind = formal_lat, formal_lon, "formal"
        source = (f"the formal error of the mean of {n} group(s), sqrt(sum sigma_i^2) / n: eq. 9 needs at "
                  f"least {MIN_GROUPS_EQ9} groups (with 2 it has one degree of freedom)")
    sq, dof = 0.0, 0
    for r in used:
        sol = solutions[r["group"]]
        sq += float((sol.residual_rad[sol.used] ** 2).sum())
        dof += int(sol.used.sum()) - (4 if opts.refraction_scale else 3)
    pooled = math.sqrt(sq / dof) * ARCSEC_PER_RAD if dof > 0 else float("nan")

    params = opts.rule_set.params
    limits = {}
    for k in params.get("difference_limit_k", [2, 3]):
        limits[f"k{k}"] = {
            "k": k,
            "longitude_s": round(difference_limit(n, params["m_group_longitude_s"], k), 6),
            "latitude_arcsec": round(difference_limit(n, params["m_group_latitude_arcsec"], k), 6),
        }
    deviations = []
    pgroup_values = []
    for r, dl, dn in zip(used, dev_lat_as, dev_lon_s, strict=True):
        deviations.append({
            "group": r["group"],
            "latitude_arcsec": round(float(dl), 4),
            "longitude_s": round(float(dn), 5),
            **{f"within_{key}": bool(abs(dn) <= lim["longitude_s"] and abs(dl) <= lim["latitude_arcsec"])
               for key, lim in limits.items()},
        })
        pgroup_values.append((r["group"], {"abs_deviation_longitude_s": abs(float(dn)),
                                           "abs_deviation_latitude_arcsec": abs(float(dl))}))
    nights: dict[str, int] = {}
    for r in groups:
        nights[r["night"]] = nights.get(r["night"], 0) + 1
    n_rejected_groups = sum(r["rejected_group"] for r in groups)
    point = {
        "latitude_deg": lat_mean,
        "longitude_deg": wrap_deg(lon_mean),
        "sigma_latitude_arcsec": round(m_lat, 5),
        "sigma_longitude_s": round(m_lon, 6),
        "sigma_kind": kind,
        "sigma_source": source,
        "eq9_sigma_latitude_arcsec": round(eq9_lat, 5) if eq9_lat is not None else None,
        "eq9_sigma_longitude_s": round(eq9_lon, 6) if eq9_lon is not None else None,
        "formal_sigma_latitude_arcsec": round(formal_lat, 5),
        "formal_sigma_longitude_s": round(formal_lon, 6),
        "unit_weight_rms_arcsec": round(pooled, 4),
        "n_groups_used": n,
        "groups_used": [r["group"] for r in used],
        "groups_rejected": [r["group"] for r in groups if r["rejected_group"]],
        "nights": nights,
        "deviations": deviations,
        "difference_limits": {
            "formula": "k * sqrt((n + 1) / n) * m_group (eq. 6-8)",
            "n": n,
            "m_group_longitude_s": params["m_group_longitude_s"],
            "m_group_latitude_arcsec": params["m_group_latitude_arcsec"],
            **limits,
        },
    }
    eo = readings.eo
    xp, yp = float(np.mean(eo.xp_arcsec)), float(np.mean(eo.yp_arcsec))
    dphi, dlam = polar_motion_shift(math.radians(lat_mean), math.radians(lon_mean), xp, yp)
    point["polar_motion"] = {
        "xp_arcsec": round(xp, 6),
        "yp_arcsec": round(yp, 6),
        "reduction_latitude_arcsec": round(-dphi, 5),
        "reduction_longitude_s": round(-dlam / 15.0, 6),
        "note": "conventional-pole minus CIP-referred coordinates, applied inside the model",
    }
    if known_longitude_deg is not None:
        known = wrap_deg(known_longitude_deg)
        dlon = ((known - lon_mean + 180.0) % 360.0) - 180.0
        point["known_longitude_deg"] = known_longitude_deg
        point["personal_equation_s"] = round(dlon * 240.0, 6)
        point["sigma_personal_equation_s"] = round(m_lon, 6)
    if known_latitude_deg is not None:
        point["known_latitude_deg"] = known_latitude_deg
        point["latitude_difference_arcsec"] = round((known_latitude_deg - lat_mean) * 3600.0, 4)
    pvalues = {
        "max_groups_per_night": max(nights.values()),
        "n_nights": len(nights),
        "n_groups": n,
        "rejected_group_fraction": n_rejected_groups / len(groups),
        "sigma_latitude_arcsec": m_lat,
        "sigma_longitude_s": m_lon,
    }
    return point, pvalues, pgroup_values

