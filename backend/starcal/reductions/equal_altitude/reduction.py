"""The equal-altitude reduction: document in, report out (groups, point, personal equation, checks)."""

from __future__ import annotations

import math
from datetime import datetime, timedelta

import numpy as np

from ...astro.places import Site, observed_places
from ...errors import InputError
from ...exchange import Document
from ..common import Readings, ReductionContext, provenance
from ..deflection import site_coordinates
from ..skipping import prepare_skipping
from .fit import MIN_STARS
from .group_report import group_report, iso, wrap_deg
from .groups import group_labels, ordered_unique, star_keys, validate_groups
from .model import itrs_directions
from .options import Options, parse_options
from .point import point_result
from .robust_start import Suspect, name_wrong_stars
from .solver import GroupSolution, solve_group


def _outlier_rule(opts) -> str:
    if not opts.reject_sigma:
        return "none (reject_sigma = 0)"
    star = (f"robust start: a star whose sightings' median |v| exceeds {opts.reject_sigma:g}·m0' at the "
            "solution of the other stars (leave one star out) is rejected as a star, at most a quarter of "
            "the stars; then " if opts.reject_stars else "")
    return (star + f"iterated: the largest |v| is rejected while |v| > {opts.reject_sigma:g}·m0', m0' = "
            "1.4826·median|v - median v| over the group's sightings (robust m0; rejected stars left out), "
            f"keeping at least {MIN_STARS} stars; more than 1/5 rejected flags the group")


def _identify_rejected_stars(solutions: dict[str, GroupSolution], labels: np.ndarray, readings: Readings,
                             site0: Site, opts: Options, ctx: ReductionContext) -> dict:
    """{group: {star key: identified_as}} for every star the robust start rejected."""
    suspects, where = [], []
    for g, sol in solutions.items():
        rows = np.flatnonzero(labels == g)
        for sr in sol.star_rejections:
            first = int(rows[sr.rows[0]])
            x = np.array([sol.latitude_rad, sol.longitude_rad, sol.altitude_term_rad]
                         + ([sol.refraction_scale] if sol.refraction_scale is not None else []))
            suspects.append(Suspect(rows[sr.rows], float(readings.stars.ra_rad[first]),
                                    float(readings.stars.dec_rad[first]), int(readings.stars.hip[first]),
                                    x, site0.height_m, sol.unit_weight_rms_rad))
            where.append((g, sr.star))
    out: dict = {g: {} for g in solutions}
    if not suspects:
        return out
    utc, eo = readings.timed()
    found = name_wrong_stars(suspects, ctx.effective_catalog, utc, readings.elevation_rad,
                             readings.refraction_rad, site0, opts.reject_sigma, eo)
    for (g, star), ident in zip(where, found, strict=True):
        out[g][star] = ident
    return out


def _stamps(doc: Document, rows: np.ndarray) -> list[datetime]:
    """The UTC of the sightings ``rows`` of ``doc`` (each has one: prepared with need_utc)."""
    out = []
    for k in rows:
        t = doc.sightings[int(k)].utc
        if t is None:
            raise ValueError(f"sightings[{int(k)}] has no UTC: prepare the readings with need_utc=True")
        out.append(t)
    return out


def _known(doc: Document, coords, latitude_deg: float) -> tuple[float | None, float | None]:
    """Astronomical known (Φ, Λ) of the base point; a missing latitude takes the solved one for sec φ."""
    lat_given = doc.known_latitude_deg
    lon_given = doc.known_longitude_deg
    lat, lon = coords.astronomical(lat_given if lat_given is not None else latitude_deg,
                                   lon_given if lon_given is not None else 0.0)
    return (lat if lat_given is not None else None), (lon if lon_given is not None else None)


def reduce(doc: Document, ctx: ReductionContext) -> dict:
    """Equal-altitude report: group solutions, the point result, personal equation, checks."""
    opts = parse_options(doc)
    if doc.site is None:
        raise InputError(
            "equal altitude needs an approximate site (latitude_deg, longitude_deg, height_m) to "
            "start from: a map or tablet GNSS position is enough", "site")
    given = doc.site
    coords = site_coordinates(given)
    doc, readings, skipped = prepare_skipping(doc, ctx, need_utc=True)
    utc, eo = readings.timed()
    # report every sighting by its position in the submitted document
    rows_in_doc = readings.index
    if doc.skipped:
        readings.index = np.array([doc.source_index(int(k)) for k in rows_in_doc], dtype=int)
    stamps = _stamps(doc, rows_in_doc)
    mjd = np.asarray(utc.mjd, dtype=np.float64)
    labels, group_notes = group_labels(doc, rows_in_doc, readings.index)
    keys = star_keys(readings)
    n_unknowns = 4 if opts.refraction_scale else 3
    validate_groups(labels, keys, mjd, readings, opts, n_unknowns)

    lat0, lon0 = coords.astronomical(given.latitude_deg, given.longitude_deg)
    site0 = Site(lat0, wrap_deg(lon0), given.height_m)
    places = observed_places(readings.stars, utc, site0, eo=eo)
    directions = itrs_directions(places.azimuth_rad, places.elevation_unrefracted_rad, site0)

    warnings = list(eo.warnings) + list(readings.notes) + group_notes
    solutions = {}
    for g in ordered_unique(labels):
        rows = np.flatnonzero(labels == g)
        solutions[g] = solve_group(
            directions[rows], readings.elevation_rad[rows], readings.refraction_rad[rows], keys[rows],
            math.radians(site0.latitude_deg), math.radians(site0.longitude_deg), site0.height_m,
            refraction_scale=opts.refraction_scale, reject_sigma=opts.reject_sigma,
            reject_stars=opts.reject_stars,
        )
    identified = _identify_rejected_stars(solutions, labels, readings, site0, opts, ctx)

    groups, checks = [], []
    for g, sol in solutions.items():
        rows = np.flatnonzero(labels == g)
        rep, values = group_report(g, rows, sol, readings, keys, opts, mjd, stamps, identified[g])
        gchecks = opts.rule_set.evaluate("group", values, relaxed=opts.relaxed_m0, group=g)
        discard = [c["rule"] for c in gchecks
                   if not c["passed"] and opts.rule_set.rule(c["rule"]).discard_group]
        rep["failed_rules"] = [c["rule"] for c in gchecks if not c["passed"]]
        rep["rejected_group"] = bool(discard)
        rep["used_in_point"] = not discard or opts.keep_failed_groups
        warnings.extend(f"group {g!r}: {reason}" for reason in rep["flag_reasons"])
        for star in rep["stars"]:
            if star["rejected_as_star"]:
                ident = star["identified_as"]
                warnings.append(
                    f"group {g!r}: all {star['n_sightings']} sightings of {star['target']} rejected: they "
                    "disagree with the other stars (a wrong star?)"
                    + (f"; they fit {ident['name']} (HIP {ident['hip']}) to {ident['residual_arcsec']:g}\""
                       if ident else "; no catalog star near it explains them"))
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

    used = [r for r in groups if r["used_in_point"]]
    if not used:
        warnings.append("no group meets the precision rules: the point result uses every group")
        used = groups
    known_lat, known_lon = _known(doc, coords, float(np.mean([r["latitude_deg"] for r in used])))
    if known_lon is not None:
        for r in groups:  # each group's own dλ (paper table 5 lists the groups)
            dlon = ((wrap_deg(known_lon) - r["longitude_deg"] + 180.0) % 360.0) - 180.0
            r["personal_equation_s"] = round(dlon * 240.0, 6)
    point, pvalues, pgroup_values = point_result(used, groups, solutions, readings, opts,
                                                 known_lat, known_lon)
    checks.extend(opts.rule_set.evaluate("point", pvalues))
    for g, vals in pgroup_values:
        checks.extend(opts.rule_set.evaluate("point_group", vals, n=len(used), group=g))
    if point["sigma_kind"] == "formal":
        warnings.append(f"{point['n_groups_used']} group(s) used: the point's σ are the formal errors of the "
                        "mean (eq. 9 has n - 1 degrees of freedom and needs at least 3 groups)")
    coordinates = coords.describe("the known coordinates (known_latitude_deg / known_longitude_deg) and "
                                  "the approximate site")
    if coords.geodetic:
        coordinates["given"] = {"known_latitude_deg": doc.known_latitude_deg,
                                "known_longitude_deg": doc.known_longitude_deg,
                                "site_latitude_deg": given.latitude_deg,
                                "site_longitude_deg": given.longitude_deg}
        coordinates["astronomical"] = {"known_latitude_deg": known_lat, "known_longitude_deg": known_lon,
                                       "site_latitude_deg": site0.latitude_deg,
                                       "site_longitude_deg": site0.longitude_deg}
    rejected = [{k: r[k] for k in ("index", "target", "residual_arcsec", "reason", "identified_as")}
                for g in groups for r in g["rejected"]]

    first, last = int(np.argmin(mjd)), int(np.argmax(mjd))
    epoch = stamps[first] + timedelta(days=float(np.mean(mjd) - mjd[first]))
    report = {
        "method": "equal_altitude",
        **{k: point[k] for k in ("latitude_deg", "longitude_deg", "sigma_latitude_arcsec",
                                 "sigma_longitude_s", "sigma_kind", "unit_weight_rms_arcsec")},
        **{k: v for k, v in point.items() if k.startswith(("personal_equation", "sigma_personal",
                                                           "known_", "latitude_difference"))},
        "coordinates": coordinates,
        "n_groups": len(groups),
        "n_sightings": int(readings.index.size),
        "n_rejected": len(rejected),
        "rejected": rejected,
        "observer": opts.observer,
        "instrument": opts.instrument,
        "first_utc": iso(stamps[first]),
        "last_utc": iso(stamps[last]),
        "epoch_utc": iso(epoch),
        "point": point,
        "groups": groups,
        "rule_set": opts.rule_set.describe(opts.relaxed_m0),
        "checks": checks,
        "passed": all(c["passed"] for c in checks),
        "outlier_rule": _outlier_rule(opts),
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
