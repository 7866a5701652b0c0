"""Star arc-length pointing calibration (seed 000; docs/design.md §1a), with the paper's gaps closed.

Each star sighting pairs with a Polaris sighting (:mod:`.pairing`). The measured arc K is
between the two readings, refraction removed from each with its own meteo
(:func:`.common.prepare`); the theoretical arc d between the two stars; the pointing error
is Δ = mean(d − K) and σ = sqrt(Σ (d − K − Δ)² / (n − 1)) — the residuals, not the paper's
misprinted K − Δ. Arcs use the Vincenty atan2 form (:func:`~starcal.astro.spherical.arc_rad`).

Modes (``options.mode``):

``compensated`` (default when every sighting carries UTC)
    d is between the two stars' topocentric, unrefracted directions, each at its own
    instant (one :func:`~starcal.astro.places.observed_places` call for all sightings): the
    sky's rotation between the readings and diurnal aberration are in the theory, so only
    Δt needs to be right (a tablet clock) and an approximate site suffices; without a site
    one is estimated (:mod:`.site_estimate`). The per-pair tolerance is then the clock
    error (either sign) that would cost 1" / 0.5", compared with
    ``options.time_uncertainty_s`` (default 1 s).
``classic``
    the paper: d from the geocentric apparent places of date (TETE), no rotation. Each
    pair gets its exact tolerance for 1" and 0.5" (:mod:`.tolerance`) in the direction of
    its own Δt, and is flagged when |Δt| exceeds it; the paper's fixed rule is shown for
    reference. Without UTC on the sightings, ``options.epoch_utc`` dates the places.

Faces (:mod:`.faces`): consecutive L/R readings of a target within ``options.face_window_s``
(default 600 s) are combined; the report gives the combined and each single-face result.

Per pair, ``d_minus_k_arcsec`` = d − K and ``residual_arcsec`` = d − K − Δ; the two ends of
K are ``polaris_azimuth_deg`` / ``polaris_elevation_deg`` and ``star_azimuth_deg`` /
``star_elevation_deg`` (readings reduced to face left, faces averaged, Polaris interpolated
when bracketed, refraction removed), ``polaris_face`` the face(s) of the Polaris end.

``options.fit_pointing_terms`` (research mode, :mod:`.arc_pointing`): TPOINT terms fitted to
the d − K of the pairs; the report's ``pointing_fit`` gives them, their errors and
correlations, the terms the arcs cannot see (``unobservable``) and the RMS before and after.
"""

from __future__ import annotations

from datetime import UTC, datetime
from typing import Any

import erfa
import numpy as np
from astropy.time import Time, TimeDelta

from ..astro.places import Site, apparent_places, gast_rad, observed_places
from ..astro.spherical import ARCSEC_PER_RAD, arc_rad
from ..astro.stars import resolve_targets
from ..errors import InputError
from ..exchange import Document
from . import bursts as frame_bursts
from . import low_elevation
from .arc_blunders import REJECT_SIGMA, screen, subset
from .common import Readings, ReductionContext, eop_override, provenance
from .faces import build_units, mean_direction, reduced_azimuth_rad
from .pairing import PAIRINGS, Pairs, pair_units
from .site_estimate import estimate_site
from .skipping import prepare_skipping
from .tolerance import OMEGA_RAD_S, PAPER_RULE_S, arc_change_rad, time_tolerance_s

MODES = ("compensated", "classic")
#: the paper's 1" tolerance (5 min 24 s): the longest unbracketed Polaris–star gap without a warning
MAX_GAP_S = PAPER_RULE_S["tolerance_1as_s"]
OPTION_DEFAULTS: dict[str, Any] = {
    "mode": None,
    "pairing": "auto",
    "bracket_max_s": 900.0,
    "face_window_s": 600.0,
    "time_uncertainty_s": 1.0,
    "reference_target": "Polaris",
    "epoch_utc": None,
    "skip_bad_sightings": False,
    "pointing_model": None,  # {term: arcsec}: reduce after correcting the readings (pointing_session)
    "fit_pointing_terms": None,  # [term, ...]: fit TPOINT terms to d − K (arc_pointing)
    "reject_outliers": True,  # wrong-star / blunder rejection of pairs (arc_blunders)
    "reject_sigma": REJECT_SIGMA,  # k of the arc rule
    "max_gap_s": MAX_GAP_S,  # compensated mode: warn when Polaris and star are further apart
}


def _number(opts: dict, name: str, minimum: float) -> float:
    value = opts[name]
    if isinstance(value, bool) or not isinstance(value, int | float) or not np.isfinite(value) \
            or value < minimum:
        raise InputError(f"must be a number ≥ {minimum:g} (seconds)", f"options.{name}")
    return float(value)


def options_of(doc: Document) -> tuple[dict, list[str]]:
    """The method options with defaults, validated; unknown option names become warnings."""
    opts = {**OPTION_DEFAULTS, **doc.options}
    warnings = [f"option {k!r} is not an arc_length option and was ignored"
                for k in doc.options if k not in OPTION_DEFAULTS and k not in low_elevation.OPTIONS]
    if opts["mode"] not in (None, *MODES):
        raise InputError(f"unknown mode {opts['mode']!r}: use 'compensated' or 'classic'", "options.mode")
    if opts["pairing"] not in PAIRINGS:
        raise InputError(f"unknown pairing {opts['pairing']!r}: use one of {', '.join(PAIRINGS)}",
                         "options.pairing")
    for name, minimum in (("bracket_max_s", 0.0), ("face_window_s", 0.0), ("time_uncertainty_s", 0.0),
                          ("max_gap_s", 0.0)):
        opts[name] = _number(opts, name, minimum)
    if not isinstance(opts["reject_outliers"], bool):
        raise InputError("must be true or false", "options.reject_outliers")
    value = opts["reject_sigma"]
    if isinstance(value, bool) or not isinstance(value, int | float) or not 2.0 <= value <= 100.0:
        raise InputError("must be a number from 2 to 100 (the k of |v| > k·s)", "options.reject_sigma")
    opts["reject_sigma"] = float(value)
    if not isinstance(opts["reference_target"], str) or not opts["reference_target"].strip():
        raise InputError("give the reference star's name, e.g. 'Polaris'", "options.reference_target")
    if opts["fit_pointing_terms"] is not None:
        opts["fit_pointing_terms"] = _fit_terms(opts["fit_pointing_terms"])
    return opts, warnings


def _fit_terms(value) -> list[str]:
    """``options.fit_pointing_terms``: a list of TPOINT term names (or one comma-separated text)."""
    field = "options.fit_pointing_terms"
    if isinstance(value, str):
        value = value.split(",")
    if not isinstance(value, list | tuple) or not all(isinstance(t, str) for t in value):
        raise InputError('give a list of term names, e.g. ["IE", "CA", "NPAE"]', field)
    from .pointing_model import check_terms

    try:
        return list(check_terms(value))
    except InputError as exc:
        raise InputError(exc.problems[0].message, field) from None


def _epoch(opts: dict) -> Time:
    value = opts["epoch_utc"]
    try:
        when = datetime.fromisoformat(str(value).replace("Z", "+00:00"))
    except ValueError:
        when = None
    if value is None or when is None or when.tzinfo is None:
        raise InputError("classic mode without UTC on the sightings needs the night's date here, "
                         "as ISO 8601 UTC (e.g. '2024-03-01T20:00:00Z')", "options.epoch_utc")
    return Time(when.astimezone(UTC).replace(tzinfo=None), scale="utc")


def _iso(t0: Time | None, t_s: np.ndarray) -> list[str | None]:
    if t0 is None:
        return [None] * len(t_s)
    return [s + "Z" for s in (t0 + TimeDelta(np.asarray(t_s, float), format="sec")).isot]


class _Night:
    """Everything per reading that the pair evaluation needs (readings in prepare order)."""

    def __init__(self, doc: Document, r: Readings, ref_key, opts: dict):
        self.doc, self.r, self.opts = doc, r, opts
        self.faces = [doc.sightings[i].face or "L" for i in r.index]
        self.labels = [doc.sightings[i].pair for i in r.index]
        self.key = np.array([int(h) if h else lab for h, lab in zip(r.stars.hip, r.stars.label, strict=True)],
                            dtype=object)
        self.is_ref = np.array([k == ref_key for k in self.key], dtype=bool)
        self.has_time = r.utc is not None
        self.t_s: np.ndarray = (r.utc - r.utc[0]).sec if r.utc is not None else np.full(len(r.index), np.nan)
        self.order = np.argsort(self.t_s, kind="stable") if self.has_time else np.arange(len(r.index))
        self.az = reduced_azimuth_rad(r.azimuth_rad, self.faces)
        self.el = r.elevation_rad
        # compensated: topocentric, unrefracted; classic: apparent places of date
        self.theory_az: np.ndarray | None = None
        self.theory_el: np.ndarray | None = None
        self.ra: np.ndarray | None = None
        self.dec: np.ndarray | None = None
        self.latitude_rad: float | None = None
        self.doc_index = np.array([doc.source_index(int(i)) for i in r.index])
        self.utc = r.utc  # per reading; a burst's reading is at its mean instant (collapse_bursts)
        self.members: dict[int, np.ndarray] = {}  # burst reading → the positions of its frames

    def frames(self, positions) -> list[int]:
        """Document indices of the readings at ``positions``, every frame of a burst."""
        out: set[int] = set()
        for p in np.atleast_1d(positions):
            out.update(int(self.doc_index[q]) for q in self.members.get(int(p), (int(p),)))
        return sorted(out)

    def collapse_bursts(self) -> None:
        """Each burst (its frames left after :mod:`.bursts` screened them) becomes one reading:
        the mean direction of its frames (unit vectors), at the mean of their instants, and
        the theory (compensated: the star's place at each frame's own instant; classic: its
        place of date) averaged over the same frames the same way, so the star's motion
        during the burst is in both and d − K is exact to first order in the instrument's
        error, like the face mean (:mod:`.faces`). The burst's first frame holds the mean;
        its other frames leave the time order, so pairs, faces and blunders are by burst."""
        labels = [self.doc.sightings[i].burst for i in self.r.index]
        groups: dict[str, list[int]] = {}
        for position, label in enumerate(labels):
            if label is not None:
                groups.setdefault(label, []).append(position)
        groups = {k: v for k, v in groups.items() if len(v) > 1}
        if not groups:
            return
        pairs = [("az", "el"), ("theory_az", "theory_el"), ("ra", "dec")]
        for lon_name, lat_name in pairs:
            if getattr(self, lon_name) is not None:
                setattr(self, lon_name, np.array(getattr(self, lon_name), dtype=float))
                setattr(self, lat_name, np.array(getattr(self, lat_name), dtype=float))
        self.t_s = np.array(self.t_s, dtype=float)
        drop = np.zeros(len(self.r.index), dtype=bool)
        reps, rep_t = [], []
        for label, pos_list in groups.items():
            pos = np.array(pos_list, dtype=int)
            if self.has_time:
                frame_bursts.check_span(label, self.t_s[pos], self.doc_index[pos])
            rep = int(pos[0])
            for lon_name, lat_name in pairs:
                lon, lat = getattr(self, lon_name), getattr(self, lat_name)
                if lon is not None:
                    lon[rep], lat[rep] = frame_bursts.mean_direction(lon[pos], lat[pos])
            self.t_s[rep] = float(np.mean(self.t_s[pos]))
            self.members[rep] = pos
            drop[pos[1:]] = True
            reps.append(rep)
            rep_t.append(self.t_s[rep])
        if self.utc is not None:
            self.utc = self.utc.copy()
            self.utc[reps] = self.utc[0] + TimeDelta(np.array(rep_t), format="sec")
        keep = np.flatnonzero(~drop)
        self.order = keep[np.argsort(self.t_s[keep], kind="stable")] if self.has_time else keep

    def units(self, only_face: str | None = None):
        return build_units(self.order, self.key, self.is_ref, self.t_s, self.faces, self.labels, self.az,
                           self.doc_index, combine=only_face is None,
                           window_s=self.opts["face_window_s"], only_face=only_face)


def _ends(units, pairs: Pairs, lon, lat):
    """Per-pair Polaris (interpolated when bracketed) and star directions."""
    lon_u, lat_u = units.combine(lon, lat)
    p_lon, p_lat = mean_direction(lon_u[pairs.ref_before], lat_u[pairs.ref_before],
                                  lon_u[pairs.ref_after], lat_u[pairs.ref_after], pairs.weight)
    return p_lon, p_lat, lon_u[pairs.star], lat_u[pairs.star]


def evaluate(night: _Night, units, pairs: Pairs, mode: str) -> dict:
    """Arcs, Δ, σ and tolerances of one set of pairs (arrays; see :func:`pair_rows`)."""
    pa, pe, sa, se = _ends(units, pairs, night.az, night.el)
    k_rad = arc_rad(pa, pe, sa, se)
    t_p = units.t_s[pairs.ref_before] + pairs.weight * (
        units.t_s[pairs.ref_after] - units.t_s[pairs.ref_before])
    t_s = units.t_s[pairs.star]
    dt = t_s - t_p
    if mode == "compensated":
        ta, te, tsa, tse = _ends(units, pairs, night.theory_az, night.theory_el)
        d_rad = arc_rad(ta, te, tsa, tse)
        h0, dec0 = erfa.ae2hd(ta, te, night.latitude_rad)
        h1, dec1 = erfa.ae2hd(tsa, tse, night.latitude_rad)
        h = h0 - h1  # = α1 − α0 − ωΔt: the clock error may go either way
        direction: float | np.ndarray = 0.0
    else:
        ra0, dec0, ra1, dec1 = _ends(units, pairs, night.ra, night.dec)
        d_rad = arc_rad(ra0, dec0, ra1, dec1)
        h = ra1 - ra0
        direction = np.where(np.isnan(dt) | (dt == 0), 0.0, np.sign(dt))
        turned = arc_change_rad(dec0, dec1, h, OMEGA_RAD_S * np.nan_to_num(dt))
    tol1 = time_tolerance_s(dec0, dec1, h, 1.0, direction)
    tol05 = time_tolerance_s(dec0, dec1, h, 0.5, direction)
    diff = (d_rad - k_rad) * ARCSEC_PER_RAD
    # the arc change classic mode leaves in d − K (the sky turned by ωΔt between the readings)
    rotation = np.zeros_like(diff) if mode == "compensated" else -turned * ARCSEC_PER_RAD
    n = diff.size
    delta = float(np.mean(diff))
    sigma = float(np.std(diff, ddof=1)) if n > 1 else None
    if mode == "compensated":
        within = np.full(n, night.opts["time_uncertainty_s"]) <= tol1
        within05 = np.full(n, night.opts["time_uncertainty_s"]) <= tol05
    else:
        within = np.where(np.isnan(dt), np.nan, np.abs(dt) <= tol1)
        within05 = np.where(np.isnan(dt), np.nan, np.abs(dt) <= tol05)
    return {"k_rad": k_rad, "d_rad": d_rad, "diff": diff, "delta": delta, "sigma": sigma, "dt": dt,
            "t_p": t_p, "t_s": t_s, "tol1": tol1, "tol05": tol05, "within": within, "within05": within05,
            "ends": (pa, pe, sa, se), "rotation_arcsec": rotation}


def _opt_float(x) -> float | None:
    return None if x is None or not np.isfinite(x) else float(x)


def _opt_bool(x) -> bool | None:
    return None if np.isnan(x) else bool(x)


def pair_rows(night: _Night, units, pairs: Pairs, ev: dict) -> list[dict]:
    t0 = night.r.utc[0] if night.r.utc is not None else None
    p_utc, s_utc = _iso(t0, ev["t_p"]), _iso(t0, ev["t_s"])
    ends_deg = [np.degrees(x) for x in ev["ends"]]
    rows = []
    for j in range(len(pairs)):
        s, b, a = pairs.star[j], pairs.ref_before[j], pairs.ref_after[j]
        members = sorted({int(units.first[s]), int(units.second[s])})
        refs = [units.first[b], units.second[b], units.first[a], units.second[a]]
        rows.append({
            "target": str(night.r.stars.label[members[0]] or night.r.targets[members[0]]),
            "polaris_utc": p_utc[j],
            "star_utc": s_utc[j],
            "dt_s": _opt_float(ev["dt"][j]),
            "measured_arc_deg": float(np.degrees(ev["k_rad"][j])),
            "theoretical_arc_deg": float(np.degrees(ev["d_rad"][j])),
            "d_minus_k_arcsec": float(ev["diff"][j]),
            "residual_arcsec": float(ev["diff"][j] - ev["delta"]),
            "tolerance_1as_s": _opt_float(ev["tol1"][j]),
            "tolerance_05as_s": _opt_float(ev["tol05"][j]),
            "within_tolerance": _opt_bool(ev["within"][j]),
            "within_tolerance_05as": _opt_bool(ev["within05"][j]),
            "pairing": pairs.kind[j],
            "face": units.face[s],
            "polaris_face": units.face[b] if units.face[a] == units.face[b] else
            f"{units.face[b]}/{units.face[a]}",
            "polaris_azimuth_deg": float(ends_deg[0][j] % 360.0),
            "polaris_elevation_deg": float(ends_deg[1][j]),
            "star_azimuth_deg": float(ends_deg[2][j] % 360.0),
            "star_elevation_deg": float(ends_deg[3][j]),
            "star_sightings": night.frames(members),
            "polaris_sightings": night.frames(refs),
        })
    return rows


def _summary(ev: dict, n: int) -> dict:
    return {
        "pointing_error_arcsec": ev["delta"],
        "sigma_arcsec": ev["sigma"],
        "n_pairs": n,
        "sigma_of_mean_arcsec": float(ev["sigma"] / np.sqrt(n)) if ev["sigma"] is not None else None,
    }


def _mode(doc: Document, opts: dict) -> str:
    if opts["mode"]:
        return opts["mode"]
    active = [s for s in doc.sightings if not s.excluded]
    return "classic" if active and all(s.utc is None for s in active) else "compensated"


def _site(doc: Document, night: _Night, warnings: list[str]) -> tuple[Site, dict]:
    r = night.r
    if doc.site is not None:
        s = doc.site
        return Site(s.latitude_deg, s.longitude_deg, s.height_m), {
            "latitude_deg": s.latitude_deg, "longitude_deg": s.longitude_deg, "height_m": s.height_m,
            "approximate": bool(s.approximate), "source": "document"}
    assert r.utc is not None and r.eo is not None  # compensated mode: every reading has its UTC
    ra, dec, _ = apparent_places(r.stars, r.utc, r.eo)
    est = estimate_site(r.elevation_rad, ra, dec, gast_rad(r.utc, r.eo), night.is_ref)
    warnings.append(
        f"no site given: {est.method}; latitude {est.latitude_deg:.3f}°, longitude "
        f"{est.longitude_deg:.3f}° used as an approximate site (the arc needs only Δt and an "
        "approximate site: see the method notes)")
    return Site(est.latitude_deg, est.longitude_deg, 0.0), {
        **est.to_dict(), "height_m": 0.0, "approximate": True, "source": "estimated from the readings"}


def reduce(doc: Document, ctx: ReductionContext) -> dict:
    """Arc-length report of ``doc`` (JSON-ready); :class:`InputError` names bad input."""
    if doc.options.get("pointing_model") is not None:
        from .pointing_session import reduce_with_model

        return reduce_with_model(doc, ctx, reduce)  # reduces before and after the model correction
    opts, warnings = options_of(doc)
    mode = _mode(doc, opts)
    doc, r, skipped = prepare_skipping(doc, ctx, need_utc=mode == "compensated")
    ref = resolve_targets([opts["reference_target"]], ctx.catalog, field="options.reference_target")
    ref_key = int(ref.hip[0]) if ref.hip[0] else ref.label[0]
    night = _Night(doc, r, ref_key, opts)
    site_info = None
    if mode == "compensated":
        site, site_info = _site(doc, night, warnings)
        night.latitude_rad = np.radians(site.latitude_deg)
        places = observed_places(r.stars, r.utc, site, meteo=None, eo=r.eo)
        night.theory_az, night.theory_el = places.azimuth_rad, places.elevation_unrefracted_rad
    else:
        utc = r.utc if r.utc is not None else _epoch(opts) + TimeDelta(np.zeros(len(r.index)), format="sec")
        night.ra, night.dec, eo = apparent_places(r.stars, utc, r.eo)
        r.eo = eo
    night.collapse_bursts()  # frame bursts: one reading each, pairs and blunders by burst
    units = night.units()
    every = pair_units(units, opts["pairing"], opts["bracket_max_s"], _unit_field(night, units))
    ev_every = evaluate(night, units, every, mode)
    k = opts["reject_sigma"] if opts["reject_outliers"] else 0.0
    scr = screen(night, units, every, ev_every, mode, k, _end_factors(night, units, every),
                 ctx.effective_catalog, site if mode == "compensated" else None, eop_override(doc),
                 ctx.eop_dir)
    if not scr.kept.any():
        raise InputError("every pair was rejected as a blunder: check the targets, or reduce with "
                         "options.reject_outliers = false to see the raw pairs", "sightings")
    pairs = subset(every, scr.kept)
    ev = evaluate(night, units, pairs, mode)
    rows = pair_rows(night, units, pairs, ev)
    rejected_pairs = subset(every, ~scr.kept)
    ev_rejected = {**evaluate(night, units, rejected_pairs, mode), "delta": ev["delta"]} \
        if len(rejected_pairs) else None
    rejected_rows = pair_rows(night, units, rejected_pairs, ev_rejected) if ev_rejected else []
    why = {e["index"]: e["reason"] for e in scr.entries}
    for p in rejected_rows:  # the review charts' flag (frontend/review/charts.js)
        p["rejected"] = True
        p["reason"] = next((why[i] for i in p["star_sightings"] + p["polaris_sightings"] if i in why), None)
    if scr.entries:
        named = _named(night, scr.entries)
        n_bad = len({e["index"] for e in scr.entries})
        warnings.append(f"{n_bad} sighting(s) rejected as wrong stars or blunders: "
                        f"{', '.join(named)}; {len(rejected_rows)} pair(s) left out of Δ and σ (see "
                        "'rejected' for what each reading fits)")
    if len(rejected_rows) * 5 > len(every):
        warnings.append(f"{len(rejected_rows)} of {len(every)} pairs rejected: more than 1/5 of the night")
    if mode == "compensated":
        _gap_guard(rows, opts["max_gap_s"], warnings)
    warnings.extend(r.eo.warnings if r.eo is not None else [])
    warnings.extend(r.notes)
    n_over = sum(1 for p in rows if p["within_tolerance"] is False)
    if mode == "classic" and n_over:
        warnings.append(f"{n_over} of {len(rows)} pairs exceed their 1\" time tolerance: the sky turned "
                        "too far between the readings; use compensated mode (give UTC) for these")
    if mode == "classic" and not night.has_time:
        warnings.append("no UTC on the sightings: the time tolerance of each pair cannot be checked")
    report = {
        "method": "arc_length",
        "mode": mode,
        "options": {**{k: opts[k] for k in OPTION_DEFAULTS}, "mode": mode},
        **_summary(ev, len(rows)),
        "n_over_tolerance": n_over,
        "pairs": rows,
        "rejected": scr.entries,
        "rejected_pairs": rejected_rows,
        "n_rejected_pairs": len(rejected_rows),
        "outlier_rule": scr.rule,
        "faces": _faces(night, mode, ev, len(rows), {e["index"] for e in scr.entries}),
        "paper_rule": {**PAPER_RULE_S, "note": "the paper's fixed rule, for reference only: it holds "
                       "for stars near Polaris' hour circle (ΔRA ≈ 0° or 180°); each pair's exact "
                       "tolerance is in its tolerance_1as_s / tolerance_05as_s"},
        "site": site_info,
        "warnings": warnings,
        "provenance": provenance(
            ctx, r, mode=mode, reference_star=str(ref.label[0]),
            site_approximate=None if site_info is None else site_info["approximate"],
            site_source=None if site_info is None else site_info["source"],
            earth_rate_rad_s=OMEGA_RAD_S,
            theory=("topocentric unrefracted directions of both stars at their own instants (ERFA "
                    "apco/atioq as astropy AltAz, IAU 2006/2000A, diurnal aberration included)"
                    if mode == "compensated"
                    else "geocentric apparent places of date (ERFA, as astropy TETE), sky rotation ignored"),
            time_uncertainty_s=opts["time_uncertainty_s"] if mode == "compensated" else None,
        ),
    }
    if opts["fit_pointing_terms"] is not None:
        report["pointing_fit"] = _pointing_fit(night, units, pairs, ev, opts["fit_pointing_terms"])
    if skipped:
        report["skipped"] = skipped
    return report


def _named(night: _Night, entries: list[dict]) -> list[str]:
    """The rejected sightings for the warning: "12 (Vega)", a burst as one item."""
    burst_of = {int(night.doc_index[p]): night.doc.sightings[int(i)].burst
                for p, i in enumerate(night.r.index)}
    bursts: dict[str, list[dict]] = {}
    out = set()
    for e in entries:
        label = burst_of.get(e["index"])
        if label is None:
            out.add(f"{e['index']} ({e['target']})")
        else:
            bursts.setdefault(label, []).append(e)
    for label, es in bursts.items():
        idx = sorted(e["index"] for e in es)
        out.add(f"burst {label!r} ({es[0]['target']}: {len(idx)} frames, sightings {idx[0]}..{idx[-1]})")
    return sorted(out)


def _end_factors(night: _Night, units, pairs: Pairs) -> dict:
    """Per pair end: face factor (CA, NPAE, IE reverse on face right) and refraction slope
    ∂E_free/∂E_read, as :func:`.arc_pointing.design_matrix` takes them."""
    def ends(values):  # per reading → per unit (face mean) → per pair end (Polaris interpolated)
        u = 0.5 * (values[units.first] + values[units.second])
        b, a = u[pairs.ref_before], u[pairs.ref_after]
        return b + pairs.weight * (a - b), u[pairs.star]

    h = 1e-6
    r = night.r
    el_read = r.elevation_obs_rad
    unrefract = r.refraction_model.unrefract_rad
    rate = (unrefract(el_read + h, r.meteo) - unrefract(el_read - h, r.meteo)) / (2 * h)
    face = np.array([-1.0 if f == "R" else 1.0 for f in night.faces])
    p_face, s_face = ends(face)
    p_rate, s_rate = ends(rate)
    return {"polaris_face": p_face, "star_face": s_face, "polaris_elevation_rate": p_rate,
            "star_elevation_rate": s_rate}


def _gap_guard(rows: list[dict], max_gap_s: float, warnings: list[str]) -> None:
    """Compensated mode: an unbracketed pair read more than ``max_gap_s`` apart is flagged
    (``over_max_gap``) and warned; a bracketed pair interpolates a linear drift away."""
    for j, p in enumerate(rows):
        bracketed = p["pairing"] in ("bracketed", "explicit_bracketed")
        gap = None if bracketed or p["dt_s"] is None else abs(p["dt_s"])
        p["over_max_gap"] = gap is not None and gap > max_gap_s
        if p["over_max_gap"]:
            warnings.append(
                f"pair {j + 1} ({p['target']}, sighting {p['star_sightings'][0]}): Polaris was read "
                f"{gap:.0f} s from the star, more than options.max_gap_s = {max_gap_s:g} s; the sky "
                "model compensates the stars' motion but not the instrument's drift (index, level, "
                "temperature) over the gap: read Polaris again just before the star, or bracket it")


def _pointing_fit(night: _Night, units, pairs: Pairs, ev: dict, terms: list[str]) -> dict:
    """Research mode: TPOINT terms from the pairs' d − K (:mod:`.arc_pointing`), with each end's
    face factor (CA, NPAE, IE reverse on face right) and refraction slope ∂E_free/∂E_read."""
    from .arc_pointing import fit_arc_terms

    pa, pe, sa, se = ev["ends"]
    fit = fit_arc_terms(pa, pe, sa, se, ev["diff"], terms, **_end_factors(night, units, pairs))
    out = fit.to_dict()
    out["note"] = ("research mode: TPOINT terms fitted to the pairs' d_minus_k_arcsec (ideal = raw + Δ); "
                   "terms the arcs cannot see are listed in 'unobservable' and not fitted; 'terms' can "
                   "be given back as options.pointing_model")
    return out


def _unit_field(night: _Night, units):
    def field_of(unit_index: int) -> str:
        return f"sightings[{int(night.doc_index[units.first[unit_index]])}]"
    return field_of


def _without(night: _Night, units, pairs: Pairs, bad_doc: set[int]) -> Pairs:
    """``pairs`` less those that use a rejected sighting (document index in ``bad_doc``)."""
    doc = night.doc_index
    def hit(u):
        return np.isin(doc[units.first[u]], list(bad_doc)) | np.isin(doc[units.second[u]], list(bad_doc))
    use_after = pairs.weight > 0
    bad = hit(pairs.star) | hit(pairs.ref_before) & (pairs.weight < 1) | hit(pairs.ref_after) & use_after
    return subset(pairs, ~bad)


def _faces(night: _Night, mode: str, ev_combined: dict, n: int, bad_doc: set[int]) -> dict | None:
    """Single-face and combined results when both faces were read."""
    present = set(night.faces)
    if present != {"L", "R"}:
        return None
    out: dict[str, Any] = {}
    for face in ("L", "R"):
        units = night.units(only_face=face)
        try:
            pairs = pair_units(units, "preceding" if night.opts["pairing"] == "preceding" else "auto",
                               night.opts["bracket_max_s"], _unit_field(night, units))
            pairs = _without(night, units, pairs, bad_doc)
            if not len(pairs):
                raise InputError("every pair of this face uses a rejected sighting", "sightings")
        except InputError as exc:
            out[face] = {"pointing_error_arcsec": None, "sigma_arcsec": None, "n_pairs": 0,
                         "note": str(exc)}
            continue
        out[face] = _summary(evaluate(night, units, pairs, mode), len(pairs))
    out["combined"] = _summary(ev_combined, n)
    return out
