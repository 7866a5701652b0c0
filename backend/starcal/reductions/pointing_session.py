"""Pointing-model reports from the two inputs a crew brings, and readings corrected by a model.

* a TPOINT ALTAZ file (:mod:`.tpoint_file`): ideal = the file's observed Az/El, raw = the
  encoder Az/El;
* a time-angle session (exchange document, ``method: "time_angle"``): ideal = each star's
  computed observed place (topocentric, refracted with the reading's meteo), raw = the
  reading as entered — the residuals of :mod:`.time_angle`, reused as they are; a frame
  burst is one point (its mean), so the formal errors count pointings, not frames.

Both give the report of :meth:`.pointing_model.PointingFit.to_dict` plus ``source`` and
``provenance``. :func:`correct_document` applies a stored model to an exchange document,
and :func:`reduce_with_model` runs a reduction before and after that correction
(``options.pointing_model`` of the arc-length method): how much of Δ the model explains.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from typing import Any

import numpy as np

from .. import __version__
from ..errors import InputError
from ..exchange import Document
from . import pointing_model as pm
from .common import ReductionContext
from .tpoint_file import read_tpoint

#: transiting a theodolite (face right) reverses these terms' effect
FACE_RIGHT_REVERSED = ("CA", "NPAE", "IE")


def _provenance(**extra) -> dict:
    return {"software": f"starcal {__version__}",
            "model": "TPOINT alt-az terms (Wallace), linear least squares on the sky, unit weights",
            **extra}


def fit_tpoint_text(
    text: str,
    terms: Iterable[str] = pm.BASIC_TERMS,
    *,
    excluded: Iterable[int] | Mapping[int, str] = (),
    iterate: bool = False,
    clip_sigma: float = 3.0,
    correlation_limit: float = 0.95,
    azimuth_convention: str | None = None,
    fixed: Mapping[str, float] | None = None,
) -> dict:
    """Report of a TPOINT ALTAZ file's fit (points indexed in file order, labelled by line)."""
    run = read_tpoint(text, azimuth_convention)
    data = pm.PointingData(run.observed_azimuth_rad, run.observed_elevation_rad, run.raw_azimuth_rad,
                           run.raw_elevation_rad, run.labels)
    f = pm.fit(data, terms, excluded=excluded, iterate=iterate, clip_sigma=clip_sigma,
               correlation_limit=correlation_limit, fixed=fixed)
    report = {"method": "pointing_model", **f.to_dict()}
    report["source"] = {"kind": "tpoint", **run.header()}
    report["warnings"] = list(run.notes) + report["warnings"]
    report["provenance"] = _provenance(
        ideal="the file's observed (refracted) Az/El", raw="the file's raw encoder Az/El")
    return report


def points_from_time_angle(doc: Document, ctx: ReductionContext) -> tuple[pm.PointingData, dict, dict]:
    """(points, the time-angle report, face-right points {index: reason}) of a session."""
    from . import time_angle

    if doc.method != "time_angle":
        raise InputError(f"a pointing model is fitted to a time-angle session (exact UTC and a surveyed "
                         f"site); this document's method is {doc.method!r}", "method")
    ta = time_angle.reduce(doc, ctx)
    rows = ta["sightings"]
    az = np.radians([r["computed_azimuth_deg"] for r in rows])
    el = np.radians([r["computed_elevation_deg"] for r in rows])
    raw_az = np.radians([r["azimuth_deg"] for r in rows])
    raw_el = np.radians([r["elevation_deg"] for r in rows])
    # a frame burst is one point (time_angle: its mean), labelled by its burst
    labels = [f"burst {r['burst']!r} (sightings[{r['sighting']}], {r['n_frames']} frames)" if "burst" in r
              else f"sightings[{r['sighting']}]" for r in rows]
    data = pm.PointingData(az, el, raw_az, raw_el, labels)
    face_r = {k: "face right: collimation, axis tilt and the vertical index change sign between faces; "
                 "the model is fitted to face-left readings (restore to include it anyway)"
              for k, r in enumerate(rows) if r.get("face") == "R"}
    return data, ta, face_r


def fit_document(
    doc: Document,
    ctx: ReductionContext,
    terms: Iterable[str] = pm.BASIC_TERMS,
    *,
    excluded: Iterable[int] | Mapping[int, str] | None = None,
    iterate: bool = False,
    clip_sigma: float = 3.0,
    correlation_limit: float = 0.95,
    fixed: Mapping[str, float] | None = None,
) -> dict:
    """Report of a time-angle session's fit. ``excluded`` (point indices) replaces the default
    exclusions (face-right readings); sightings flagged excluded never enter."""
    data, ta, face_r = points_from_time_angle(doc, ctx)
    if excluded is None:
        excluded = face_r
    f = pm.fit(data, terms, excluded=excluded, iterate=iterate, clip_sigma=clip_sigma,
               correlation_limit=correlation_limit, fixed=fixed)
    report = {"method": "pointing_model", **f.to_dict()}
    flagged = [i for i, s in enumerate(doc.sightings) if s.excluded]
    report["source"] = {"kind": "time_angle", "n_sightings": len(doc.sightings),
                        "sightings_flagged_excluded": flagged, "site": ta["site"]}
    report["warnings"] = list(ta["warnings"]) + report["warnings"]
    report["provenance"] = _provenance(
        ideal="computed observed places (time-angle reduction)", raw="the readings as entered",
        time_angle=ta["provenance"])
    return report


def check_model(model: Any, field: str = "pointing_model") -> dict[str, float]:
    """A stored model {term: arcsec} validated (InputError naming ``field``)."""
    if not isinstance(model, Mapping) or not model:
        raise InputError("give the model as {term: value_arcsec}, e.g. {\"IA\": 1209.2, \"IE\": -12.5}",
                         field)
    out: dict[str, float] = {}
    for name, value in model.items():
        try:
            (key,) = pm.check_terms([name])
        except InputError as exc:
            raise InputError(exc.problems[0].message, f"{field}.{name}") from None
        if isinstance(value, bool) or not isinstance(value, int | float) or not np.isfinite(value):
            raise InputError("must be a finite number of arcseconds", f"{field}.{name}")
        if abs(value) > 3 * 3600:
            raise InputError(f"{value:g}″ is over 3°: not a pointing-model term (values are arcseconds)",
                             f"{field}.{name}")
        out[key] = float(value)
    return out


def check_errors(errors: Any, field: str = "errors",
                 terms: Mapping[str, float] | None = None) -> dict[str, float | None] | None:
    """A model's formal errors {term: sigma_arcsec or null} validated (InputError naming
    ``field.TERM``); with ``terms``, every error must belong to one of them."""
    if errors is None:
        return None
    if not isinstance(errors, Mapping):
        raise InputError("give the errors as {term: sigma_arcsec or null}", field)
    out: dict[str, float | None] = {}
    for name, sigma in errors.items():
        try:
            (term,) = pm.check_terms([name])
        except InputError as exc:
            raise InputError(exc.problems[0].message, f"{field}.{name}") from None
        if terms is not None and term not in terms:
            raise InputError(f"{term} has an error but no value in the model's terms", f"{field}.{name}")
        if sigma is not None and (isinstance(sigma, bool) or not isinstance(sigma, int | float)
                                  or not np.isfinite(sigma) or sigma < 0):
            raise InputError("must be a finite, non-negative number of arcseconds (or null)",
                             f"{field}.{name}")
        out[term] = None if sigma is None else float(sigma)
    return out


def correct_document(doc: Document, model: Mapping[str, float]) -> Document:
    """A copy of ``doc`` with every reading corrected by ``model`` (raw → ideal, one vectorized call).

    Face-right readings are reduced by 180°, corrected with CA, NPAE and IE reversed (the
    telescope is transited), then given back their 180°.
    """
    model = check_model(model)
    out = doc.model_copy(deep=True)
    s = out.sightings
    az = np.radians([x.azimuth_deg for x in s])
    el = np.radians([x.elevation_deg for x in s])
    is_r = np.array([x.face == "R" for x in s], dtype=bool)
    caz, cel = pm.correct_readings(np.where(is_r, az - np.pi, az), el, model)
    if is_r.any():
        flipped = {k: (-v if k in FACE_RIGHT_REVERSED else v) for k, v in model.items()}
        raz, rel = pm.correct_readings(az[is_r] - np.pi, el[is_r], flipped)
        caz[is_r], cel[is_r] = raz + np.pi, rel
    for x, a, e in zip(s, np.degrees(caz), np.degrees(cel), strict=True):
        # keep the reading's own azimuth turn (a reading of 359.9° stays near 360°)
        x.azimuth_deg = float(x.azimuth_deg + ((a - x.azimuth_deg + 180.0) % 360.0 - 180.0))
        x.elevation_deg = float(e)
    return out


def reduce_with_model(doc: Document, ctx: ReductionContext,
                      reducer: Callable[[Document, ReductionContext], dict],
                      option: str = "pointing_model") -> dict:
    """Reduce ``doc`` after correcting its readings by ``doc.options[option]``, and say how
    much the model explains: the report of the corrected readings, with ``pointing_model``
    {terms, before (raw readings) and after summaries, explained_arcsec}."""
    field = f"options.{option}"
    model = check_model(doc.options.get(option), field)
    plain = doc.model_copy(deep=True)
    plain.options = {k: v for k, v in doc.options.items() if k != option}
    before = reducer(plain, ctx)
    after = reducer(correct_document(plain, model), ctx)
    keys = ("pointing_error_arcsec", "sigma_arcsec", "mean_daz_cos_el_arcsec", "mean_del_arcsec",
            "sigma_daz_cos_el_arcsec", "sigma_del_arcsec", "n_pairs", "n")
    summary = lambda rep: {k: rep[k] for k in keys if k in rep}  # noqa: E731
    b, a = summary(before), summary(after)
    explained = {}
    for k in ("pointing_error_arcsec", "mean_daz_cos_el_arcsec", "mean_del_arcsec"):
        if b.get(k) is not None and a.get(k) is not None:
            explained[k] = b[k] - a[k]
    if isinstance(after.get("options"), dict):
        after["options"][option] = model
    after["pointing_model"] = {
        "terms": model,
        "before": b,
        "after": a,
        "explained_arcsec": explained,
        "note": "the readings were corrected by the model (raw → ideal, TPOINT terms) before this "
                "reduction; 'before' is the same reduction of the readings as entered",
    }
    return after
