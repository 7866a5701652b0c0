"""Multi-star approximate equal altitude: latitude, longitude and an altitude term per group.

Paper 001 eq. 1 (DESIGN §1d): sin h = sin φ sin δ + cos φ cos δ cos t, t = S − α + λ.
StarCal evaluates the same model with the full observed-place machinery:

1. ONE vectorized :func:`~starcal.astro.places.observed_places` call for every sighting
   at the approximate site (apparent place of date, Earth rotation from UTC + UT1−UTC,
   polar motion of the date — i.e. referred to the conventional pole —, diurnal
   aberration; unrefracted). Each direction is turned into an ITRS unit vector and the
   approximate site's diurnal aberration is removed: what remains depends on the
   instant only, not on the site.
2. Gauss–Newton on (φ, λ, c [, s]) per group: at a trial site the model elevation is the
   ITRS direction (plus that site's diurnal aberration) seen in the site's local frame —
   pure numpy, no further astropy call. Observation equation, readings unrefracted with
   each sighting's own T/P/RH/λ (ERFA model):

       h_read − h_model(φ, λ) = c + s·R      ∂h/∂φ = cos A,  ∂h/∂λ = cos φ sin A

   c is the altitude term (vertical index error + refraction residual), s the optional
   refraction scale (option ``refraction_scale``), R the refraction removed.
3. Outlier rule (stated in every report): after convergence the sighting with the largest
   |v| is rejected if |v| > k·m0' (k = option ``reject_sigma``, default 3), the group is
   solved again, and so on while at least 3 stars and more sightings than unknowns remain.
   m0' is the robust unit-weight error 1.4826·median|v − median v| over all the group's
   sightings (rejected ones included) at the current solution: on clean data it equals m0,
   a quarter of blunders can neither inflate it and mask themselves (as they inflate m0)
   nor, once rejected, shrink it and start a rejection cascade. Every rejection is listed
   with its residual; more than 1/5 rejected flags the group.

A recorded time that is late by τ (personal equation) moves λ west by 1.0027·τ seconds of
time, because the sky turns at the sidereal rate: dλ = λ_known − λ (eq. 2).

The azimuth readings are not used (a total station need not be oriented); quadrants come
from the model azimuths. With xp = yp = 0 the solution would be referred to the CIP; the
report states the polar-motion reduction applied (:func:`polar_motion_shift`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from datetime import UTC, datetime, timedelta

import numpy as np

from ..astro.places import Site, observed_places
from ..astro.spherical import ARCSEC_PER_RAD
from ..errors import InputError, Problem
from ..exchange import Document
from ..standards import RuleSet, difference_limit, load_rule_set
from . import least_squares, low_elevation
from .common import Readings, ReductionContext, provenance
from .skipping import prepare_skipping

SECONDS_OF_TIME_PER_RAD = 43200.0 / math.pi
#: Earth's rotation rate (ERFA pvtob), rad/s, and the speed of light, m/s
EARTH_ROTATION_RAD_S = 1.00273781191135448 * 2.0 * math.pi / 86400.0
SPEED_OF_LIGHT_M_S = 299_792_458.0
_WGS84_A_M = 6_378_137.0
_WGS84_E2 = 6.69437999014e-3

OPTIONS = {
    "grade": "grade of the rule set: 1 or 2 (default 2)",
    "rule_set": "standard whose rules are checked (default GB/T 17943-2000)",
    "relaxed_m0": "apply the relaxed unit-weight RMS limit (3.0\") of the standard",
    "refraction_scale": "also solve for a refraction scale factor",
    "reject_sigma": "reject sightings with |v| > reject_sigma·m0, iterated (default 3; 0 = none)",
    "keep_failed_groups": "keep groups that fail a precision rule in the point mean",
    "observer": "who observed (kept for the campaign check)",
    "instrument": "instrument used (kept for the campaign check)",
    "max_group_span_h": "longest span of one group accepted as input (default 12 h)",
    "skip_bad_sightings": "leave out sightings with bad fields and list them (CLI --skip-bad; "
                          "reductions.skipping)",
    **low_elevation.OPTIONS,
}
_MAX_ITERATIONS = 30
_CONVERGED_RAD = 1e-11
_MIN_STARS = 3


@dataclass
class GroupSolution:
    """One group's least-squares solution (radians inside)."""

    latitude_rad: float
    longitude_rad: float
    altitude_term_rad: float
    refraction_scale: float | None
    covariance: np.ndarray  # of (φ, λ, c [, s]), rad²
    unit_weight_rms_rad: float
    residual_rad: np.ndarray  # every sighting of the group, at the final solution
    used: np.ndarray  # bool
    azimuth_rad: np.ndarray
    rejections: list[tuple[int, float, float, int]] = field(default_factory=list)
    iterations: int = 0

    @property
    def sigma_latitude_rad(self) -> float:
        return float(np.sqrt(self.covariance[0, 0]))

    @property
    def sigma_longitude_rad(self) -> float:
        return float(np.sqrt(self.covariance[1, 1]))


# ---------------------------------------------------------------------------- geometry


def local_frame(latitude_rad, longitude_rad) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """East, north, up unit vectors (ITRS) of the vertical given by (φ, λ)."""
    sp, cp = np.sin(latitude_rad), np.cos(latitude_rad)
    sl, cl = np.sin(longitude_rad), np.cos(longitude_rad)
    east = np.array([-sl, cl, 0.0])
    north = np.array([-sp * cl, -sp * sl, cp])
    up = np.array([cp * cl, cp * sl, sp])
    return east, north, up


def diurnal_aberration_beta(latitude_rad: float, height_m: float) -> float:
    """v/c of the site's rotation velocity (eastward): ω (N + h) cos φ / c, WGS84."""
    n = _WGS84_A_M / math.sqrt(1.0 - _WGS84_E2 * math.sin(latitude_rad) ** 2)
    return EARTH_ROTATION_RAD_S * (n + height_m) * math.cos(latitude_rad) / SPEED_OF_LIGHT_M_S


def itrs_directions(
    azimuth_rad: np.ndarray, elevation_rad: np.ndarray, site: Site
) -> np.ndarray:
    """(N, 3) ITRS directions of topocentric (A, h) at ``site``, its diurnal aberration removed."""
    phi, lam = math.radians(site.latitude_deg), math.radians(site.longitude_deg)
    east, north, up = local_frame(phi, lam)
    ch = np.cos(elevation_rad)
    p = (
        (ch * np.sin(azimuth_rad))[:, None] * east
        + (ch * np.cos(azimuth_rad))[:, None] * north
        + np.sin(elevation_rad)[:, None] * up
    )
    p = p - diurnal_aberration_beta(phi, site.height_m) * east
    return p / np.linalg.norm(p, axis=1)[:, None]


def model_altaz(
    directions: np.ndarray, latitude_rad: float, longitude_rad: float, height_m: float
) -> tuple[np.ndarray, np.ndarray]:
    """Unrefracted azimuth and elevation [rad] of ITRS ``directions`` seen from (φ, λ)."""
    east, north, up = local_frame(latitude_rad, longitude_rad)
    p = directions + diurnal_aberration_beta(latitude_rad, height_m) * east
    p = p / np.linalg.norm(p, axis=1)[:, None]
    e, n, u = p @ east, p @ north, p @ up
    return np.mod(np.arctan2(e, n), 2.0 * np.pi), np.arctan2(u, np.hypot(e, n))


def polar_motion_shift(latitude_rad, longitude_rad, xp_arcsec, yp_arcsec) -> tuple[float, float]:
    """(Δφ, Δλ) [arcsec] of astronomical coordinates referred to the CIP minus those referred
    to the conventional pole: Δφ = x cos λ − y sin λ, Δλ = (x sin λ + y cos λ) tan φ
    (λ east-positive; x, y the IERS polar motion)."""
    dphi = xp_arcsec * np.cos(longitude_rad) - yp_arcsec * np.sin(longitude_rad)
    dlam = (xp_arcsec * np.sin(longitude_rad) + yp_arcsec * np.cos(longitude_rad)) * np.tan(latitude_rad)
    return float(dphi), float(dlam)


# ---------------------------------------------------------------------------- solution


def solve_group(
    directions: np.ndarray,
    elevation_rad: np.ndarray,
    refraction_rad: np.ndarray,
    star_key: np.ndarray,
    latitude0_rad: float,
    longitude0_rad: float,
    height_m: float,
    *,
    refraction_scale: bool = False,
    reject_sigma: float = 3.0,
) -> GroupSolution:
    """Gauss–Newton on (φ, λ, c [, s]) with the stated outlier rule (module docstring)."""
    n = elevation_rad.size
    n_unknowns = 4 if refraction_scale else 3
    x = np.array([latitude0_rad, longitude0_rad, 0.0] + ([0.0] if refraction_scale else []))
    used = np.ones(n, dtype=bool)
    rejections: list[tuple[int, float, float, int]] = []
    iterations = 0
    while True:
        for _ in range(_MAX_ITERATIONS):
            iterations += 1
            az, h = model_altaz(directions[used], x[0], x[1], height_m)
            v = elevation_rad[used] - h - x[2]
            cols = [np.cos(az), np.cos(x[0]) * np.sin(az), np.ones(az.size)]
            if refraction_scale:
                v = v - x[3] * refraction_rad[used]
                cols.append(refraction_rad[used])
            fit = least_squares.solve(np.column_stack(cols), v)
            x = x + fit.dx
            if abs(fit.dx[0]) < _CONVERGED_RAD and abs(fit.dx[1]) < _CONVERGED_RAD:
                break
        else:
            raise InputError(
                "the equal-altitude solution did not converge from the approximate site: give "
                "site.latitude_deg / longitude_deg within a few degrees and check the targets",
                "site",
            )
        az_all, h_all = model_altaz(directions, x[0], x[1], height_m)
        v_all = elevation_rad - h_all - x[2] - (x[3] * refraction_rad if refraction_scale else 0.0)
        m0 = least_squares.unit_weight_rms(v_all[used], n_unknowns)
        if not reject_sigma or not np.isfinite(m0):
            break
        m0_robust = least_squares.robust_sigma(v_all)  # over the whole group: no shrinking cascade
        cand = np.where(used, np.abs(v_all), -1.0)
        worst = int(np.argmax(cand))
        if cand[worst] <= reject_sigma * m0_robust:
            break
        trial = used.copy()
        trial[worst] = False
        if np.unique(star_key[trial]).size < _MIN_STARS or trial.sum() <= n_unknowns + 1:
            break
        rejections.append((worst, float(v_all[worst]), float(m0_robust), len(rejections) + 1))
        used = trial
    return GroupSolution(
        latitude_rad=float(x[0]),
        longitude_rad=float(x[1]),
        altitude_term_rad=float(x[2]),
        refraction_scale=float(x[3]) if refraction_scale else None,
        covariance=m0**2 * fit.covariance_unit,
        unit_weight_rms_rad=m0,
        residual_rad=v_all,
        used=used,
        azimuth_rad=az_all,
        rejections=rejections,
        iterations=iterations,
    )


# ---------------------------------------------------------------------------- the report


@dataclass
class _Options:
    grade: int
    rule_set: RuleSet
    relaxed_m0: bool
    refraction_scale: bool
    reject_sigma: float
    keep_failed_groups: bool
    observer: str | None
    instrument: str | None
    max_group_span_h: float


def _options(doc: Document) -> _Options:
    opts = doc.options or {}
    problems = [
        Problem(f"options.{k}", f"unknown option; known: {', '.join(sorted(OPTIONS))}")
        for k in opts if k not in OPTIONS
    ]

    def flag(name: str) -> bool:
        v = opts.get(name, False)
        if not isinstance(v, bool):
            problems.append(Problem(f"options.{name}", "must be true or false"))
            return False
        return v

    def number(name: str, default: float, lo: float, hi: float) -> float:
        v = opts.get(name, default)
        if isinstance(v, bool) or not isinstance(v, int | float) or not (lo <= v <= hi):
            problems.append(Problem(f"options.{name}", f"must be a number from {lo:g} to {hi:g}"))
            return default
        return float(v)

    def text(name: str) -> str | None:
        v = opts.get(name)
        if v is not None and not isinstance(v, str):
            problems.append(Problem(f"options.{name}", "must be a text"))
            return None
        return v

    flag("skip_bad_sightings")  # validated here, applied by reductions.skipping
    reject = number("reject_sigma", 3.0, 0.0, 100.0)
    if 0 < reject < 2.0:
        problems.append(Problem("options.reject_sigma", "use 0 (no rejection) or at least 2"))
    out = dict(
        relaxed_m0=flag("relaxed_m0"),
        refraction_scale=flag("refraction_scale"),
        reject_sigma=reject,
        keep_failed_groups=flag("keep_failed_groups"),
        observer=text("observer"),
        instrument=text("instrument"),
        max_group_span_h=number("max_group_span_h", 12.0, 0.1, 48.0),
    )
    grade = opts.get("grade", 2)
    if grade not in (1, 2, "1", "2"):
        problems.append(Problem("options.grade", "must be 1 or 2"))
        grade = 2
    rule_set_name = opts.get("rule_set")
    if problems:
        raise InputError.collect(problems)
    rs = load_rule_set(rule_set_name, grade)
    return _Options(grade=int(grade), rule_set=rs, **out)


def _star_keys(readings: Readings) -> np.ndarray:
    hip = readings.stars.hip
    return np.array(
        [f"HIP {h}" if h else t for h, t in zip(hip, readings.targets, strict=True)], dtype=object
    )


def _group_labels(doc: Document, rows: np.ndarray, source: np.ndarray) -> tuple[np.ndarray, list[str]]:
    labels = [doc.sightings[i].group for i in rows]
    notes = []
    if all(g is None for g in labels):
        notes.append("no sighting names a group: all sightings were reduced as one group '1'")
        labels = ["1"] * len(labels)
    missing = [int(i) for i, g in zip(source, labels, strict=True) if g is None]
    if missing:
        raise InputError.collect([
            Problem(f"sightings[{i}].group", "some sightings name a group and this one does not: "
                    "give every sighting its group label") for i in missing
        ])
    return np.array(labels, dtype=object), notes


def _validate_groups(labels, keys, mjd: np.ndarray, readings: Readings, opts: _Options, n_unknowns: int):
    problems = []
    for g in _ordered_unique(labels):
        sel = labels == g
        first = int(readings.index[np.flatnonzero(sel)[0]])
        n_stars = np.unique(keys[sel]).size
        if n_stars < _MIN_STARS:
            problems.append(Problem(
                f"sightings[{first}].group",
                f"group {g!r} has {n_stars} star(s): at least {_MIN_STARS} stars are needed to solve "
                "latitude, longitude and the altitude term (the standard asks for 12 to 16)"))
        if sel.sum() <= n_unknowns + 1:
            problems.append(Problem(
                f"sightings[{first}].group",
                f"group {g!r} has {int(sel.sum())} sightings: more than {n_unknowns + 1} are needed"))
        span_h = (mjd[sel].max() - mjd[sel].min()) * 24.0
        if span_h > opts.max_group_span_h:
            problems.append(Problem(
                f"sightings[{first}].group",
                f"the sightings of group {g!r} lie {span_h / 24.0:.2f} days apart: one group is one "
                f"session (at most {opts.max_group_span_h:g} h); give each session its own group label"))
    if problems:
        raise InputError.collect(problems)


def _ordered_unique(labels) -> list[str]:
    seen: dict[str, None] = {}
    for g in labels:
        seen.setdefault(g, None)
    return list(seen)


def _quadrant(az_rad: float) -> str:
    return ("NE", "SE", "SW", "NW")[int(np.mod(az_rad, 2 * np.pi) // (np.pi / 2)) % 4]


def _iso(t: datetime) -> str:
    return t.astimezone(UTC).strftime("%Y-%m-%dT%H:%M:%S.%fZ")


def _night(utc_first: datetime, longitude_deg: float) -> str:
    """The local date of the evening a session belongs to (local mean time − 12 h)."""
    dt = utc_first.astimezone(UTC) + timedelta(hours=longitude_deg / 15.0 - 12.0)
    return dt.date().isoformat()


def _wrap_deg(lon_deg: float) -> float:
    return float((lon_deg + 180.0) % 360.0 - 180.0)


def reduce(doc: Document, ctx: ReductionContext) -> dict:
    """Equal-altitude report: group solutions, the point result, personal equation, checks."""
    opts = _options(doc)
    if doc.site is None:
        raise InputError(
            "equal altitude needs an approximate site (latitude_deg, longitude_deg, height_m) to "
            "start from: a map or tablet GNSS position is enough", "site")
    doc, readings, skipped = prepare_skipping(doc, ctx, need_utc=True)
    # report every sighting by its position in the submitted document
    rows_in_doc = readings.index
    if doc.skipped:
        readings.index = np.array([doc.source_index(int(k)) for k in rows_in_doc], dtype=int)
    stamps = [doc.sightings[int(k)].utc for k in rows_in_doc]
    mjd = np.asarray(readings.utc.mjd, dtype=float)
    labels, group_notes = _group_labels(doc, rows_in_doc, readings.index)
    keys = _star_keys(readings)
    n_unknowns = 4 if opts.refraction_scale else 3
    _validate_groups(labels, keys, mjd, readings, opts, n_unknowns)

    site0 = Site(doc.site.latitude_deg, _wrap_deg(doc.site.longitude_deg), doc.site.height_m)
    places = observed_places(readings.stars, readings.utc, site0, eo=readings.eo)
    directions = itrs_directions(places.azimuth_rad, places.elevation_unrefracted_rad, site0)

    warnings = list(readings.eo.warnings) + list(readings.notes) + group_notes
    groups, solutions = [], {}
    checks: list[dict] = []
    for g in _ordered_unique(labels):
        rows = np.flatnonzero(labels == g)
        sol = solve_group(
            directions[rows], readings.elevation_rad[rows], readings.refraction_rad[rows], keys[rows],
            math.radians(site0.latitude_deg), math.radians(site0.longitude_deg), site0.height_m,
            refraction_scale=opts.refraction_scale, reject_sigma=opts.reject_sigma,
        )
        solutions[g] = sol
        rep, values = _group_report(g, rows, sol, readings, keys, opts, mjd, stamps)
        gchecks = opts.rule_set.evaluate("group", values, relaxed=opts.relaxed_m0, group=g)
        discard = [c["rule"] for c in gchecks
                   if not c["passed"] and opts.rule_set.rule(c["rule"]).discard_group]
        rep["failed_rules"] = [c["rule"] for c in gchecks if not c["passed"]]
        rep["rejected_group"] = bool(discard)
        rep["used_in_point"] = not discard or opts.keep_failed_groups
        warnings.extend(f"group {g!r}: {reason}" for reason in rep["flag_reasons"])
        empty = [q for q, k in rep["stars_per_quadrant"].items() if k == 0]
        if empty:
            warnings.append(f"group {g!r} has no star in quadrant {', '.join(empty)}: spread the stars over "
                            "the four quadrants (§4), or latitude, longitude and the altitude term correlate")
        if discard:
            warnings.append(
                f"group {g!r} fails {', '.join(discard)}: "
                + ("kept in the point mean as asked (keep_failed_groups)" if opts.keep_failed_groups
                   else "left out of the point mean (a rejected star group)"))
        checks.extend(gchecks)
        groups.append(rep)

    if doc.known_longitude_deg is not None:
        for r in groups:  # each group's own dλ (paper table 5 lists the groups)
            dlon = ((_wrap_deg(doc.known_longitude_deg) - r["longitude_deg"] + 180.0) % 360.0) - 180.0
            r["personal_equation_s"] = round(dlon * 240.0, 6)
    used = [r for r in groups if r["used_in_point"]]
    if not used:
        warnings.append("no group meets the precision rules: the point result uses every group")
        used = groups
    point, pvalues, pgroup_values = _point(used, groups, solutions, readings, opts, doc)
    checks.extend(opts.rule_set.evaluate("point", pvalues))
    for g, vals in pgroup_values:
        checks.extend(opts.rule_set.evaluate("point_group", vals, n=len(used), group=g))
    if point["n_groups_used"] == 1:
        warnings.append("a single group: the point's errors are that group's formal errors "
                        "(eq. 9 needs two or more groups)")

    first, last = int(np.argmin(mjd)), int(np.argmax(mjd))
    epoch = stamps[first] + timedelta(days=float(np.mean(mjd) - mjd[first]))
    report = {
        "method": "equal_altitude",
        **{k: point[k] for k in ("latitude_deg", "longitude_deg", "sigma_latitude_arcsec",
                                 "sigma_longitude_s", "unit_weight_rms_arcsec")},
        **{k: v for k, v in point.items() if k.startswith(("personal_equation", "sigma_personal",
                                                           "known_", "latitude_difference"))},
        "n_groups": len(groups),
        "n_sightings": int(readings.index.size),
        "n_rejected": int(sum(len(r["rejected"]) for r in groups)),
        "observer": opts.observer,
        "instrument": opts.instrument,
        "first_utc": _iso(stamps[first]),
        "last_utc": _iso(stamps[last]),
        "epoch_utc": _iso(epoch),
        "point": point,
        "groups": groups,
        "rule_set": opts.rule_set.describe(opts.relaxed_m0),
        "checks": checks,
        "passed": all(c["passed"] for c in checks),
        "outlier_rule": (
            f"iterated: the largest |v| is rejected while |v| > {opts.reject_sigma:g}·m0', m0' = "
            "1.4826·median|v - median v| over all the group's sightings (robust m0), keeping at least "
            f"{_MIN_STARS} stars; more than 1/5 rejected flags the group" if opts.reject_sigma
            else "none (reject_sigma = 0)"),
        "skipped": skipped,
        "warnings": warnings,
        "provenance": provenance(
            ctx, readings,
            model=("observed places (IAU 2006/2000A apparent place of date, Earth rotation from "
                   "UTC + UT1-UTC, polar motion to the conventional pole, diurnal aberration) from one "
                   "vectorized astropy/ERFA call at the approximate site, re-viewed from each trial "
                   "site; Gauss-Newton on latitude, longitude, altitude term"
                   + (", refraction scale" if opts.refraction_scale else "")),
            approximate_site={"latitude_deg": site0.latitude_deg, "longitude_deg": site0.longitude_deg,
                              "height_m": site0.height_m},
        ),
    }
    return report


def _group_report(g: str, rows: np.ndarray, sol: GroupSolution, readings: Readings, keys, opts,
                  mjd_all: np.ndarray, stamps: list[datetime]):
    used = sol.used
    v_as = sol.residual_rad * ARCSEC_PER_RAD
    gkeys = keys[rows]
    stars = []
    per_quadrant = {"NE": 0, "SE": 0, "SW": 0, "NW": 0}
    counts = []
    for key in _ordered_unique(gkeys):
        s = gkeys == key
        su = s & used
        az = float(np.arctan2(np.sin(sol.azimuth_rad[s]).mean(), np.cos(sol.azimuth_rad[s]).mean()))
        q = _quadrant(az)
        per_quadrant[q] += 1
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
        })
    rejected = [
        {
            "index": int(readings.index[rows[i]]),
            "target": readings.targets[int(rows[i])],
            "residual_arcsec": round(float(v_as[i]), 4),
            "reason": (f"|v| = {abs(v) * ARCSEC_PER_RAD:.2f}\" > {opts.reject_sigma:g}·m0' = "
                       f"{opts.reject_sigma * m0 * ARCSEC_PER_RAD:.2f}\" (rejection {k})"),
        }
        for i, v, m0, k in sol.rejections
    ]
    n = int(rows.size)
    frac = len(rejected) / n
    mjd = mjd_all[rows]
    first, last = int(rows[np.argmin(mjd)]), int(rows[np.argmax(mjd)])
    duration_min = float((mjd.max() - mjd.min()) * 1440.0)
    lat_deg = math.degrees(sol.latitude_rad)
    lon_deg = _wrap_deg(math.degrees(sol.longitude_rad))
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
        "stars_per_quadrant": per_quadrant,
        "stars": stars,
        "rejected": rejected,
        "rejected_fraction": round(frac, 6),
        "flagged": bool(flag_reasons),
        "flag_reasons": flag_reasons,
        "first_utc": _iso(stamps[first]),
        "last_utc": _iso(stamps[last]),
        "duration_min": round(duration_min, 4),
        "night": _night(stamps[first], lon_deg),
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


def _point(used: list[dict], groups: list[dict], solutions, readings, opts: _Options, doc: Document):
    """Mean of the groups, eq. 9 spread, deviations (table 5) and eq. 6-8 limits."""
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
    if n >= 2:
        m_lat = float(np.sqrt((dev_lat_as**2).sum() / (n * (n - 1))))
        m_lon = float(np.sqrt((dev_lon_s**2).sum() / (n * (n - 1))))
        source = "eq. 9: sqrt(sum v^2 / (n (n - 1))) over the group results"
    else:
        m_lat, m_lon = formal_lat, formal_lon
        source = "the single group's formal errors (eq. 9 needs n >= 2)"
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
        "longitude_deg": _wrap_deg(lon_mean),
        "sigma_latitude_arcsec": round(m_lat, 5),
        "sigma_longitude_s": round(m_lon, 6),
        "sigma_source": source,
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
    if doc.known_longitude_deg is not None:
        known = _wrap_deg(doc.known_longitude_deg)
        dlon = ((known - lon_mean + 180.0) % 360.0) - 180.0
        point["known_longitude_deg"] = doc.known_longitude_deg
        point["personal_equation_s"] = round(dlon * 240.0, 6)
        point["sigma_personal_equation_s"] = round(m_lon, 6)
    if doc.known_latitude_deg is not None:
        point["known_latitude_deg"] = doc.known_latitude_deg
        point["latitude_difference_arcsec"] = round((doc.known_latitude_deg - lat_mean) * 3600.0, 4)
    pvalues = {
        "max_groups_per_night": max(nights.values()),
        "n_nights": len(nights),
        "n_groups": n,
        "rejected_group_fraction": n_rejected_groups / len(groups),
        "sigma_latitude_arcsec": m_lat,
        "sigma_longitude_s": m_lon,
    }
    return point, pvalues, pgroup_values
