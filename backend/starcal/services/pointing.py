"""Pointing models: fitting one (TPOINT file, time-angle document or stored session), correcting
readings by one, and keeping fitted or typed-in models per instrument."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from sqlalchemy.orm import Session

from ..db import models as m
from ..db import pointing_models as store
from ..db import sessions as session_store
from ..db import sightings
from ..errors import InputError
from ..exchange import Document, parse_document
from ..ranges import MAX_ID
from ..reductions import pointing_model as pm
from ..reductions import pointing_session as ps
from . import pointing_models
from . import sessions as session_service
from .common import commit, get_or_404, jsonable
from .context import end_lookups, reduction_context
from .errors import ApiError


def fit_inputs(state: Any, db: Session, document: dict | None,
               session_id: int | None) -> tuple[Document | None, Any]:
    """The document and context a fit needs (none for a TPOINT file); the look-ups' transaction
    ends before the fit computes."""
    doc, ctx = None, None
    if document is not None:
        try:
            doc = parse_document(document)
        except InputError as exc:
            for p in exc.problems:
                p.field = f"document.{p.field}" if p.field else "document"
            raise
        ctx = reduction_context(state, db, None)
    elif session_id is not None:
        s = get_or_404(db, m.ObservationSession, session_id, "session")
        _raw, doc = session_service.parsed_document(db, s, field="session_id")
        ctx = reduction_context(state, db, s.catalog_id)
    end_lookups(db)
    return doc, ctx


def fit(state: Any, db: Session, body: Any) -> dict:
    """Fit the model; the report equals ``starcal pointing fit --json``. Nothing is stored."""
    doc, ctx = fit_inputs(state, db, body.document, body.session_id)
    common = {"iterate": body.iterate, "clip_sigma": body.clip_sigma,
              "correlation_limit": body.correlation_limit, "fixed": body.fixed}
    if body.tpoint is not None:
        report = ps.fit_tpoint_text(body.tpoint, body.terms, excluded=body.excluded or (),
                                    azimuth_convention=body.azimuth_convention, **common)
    else:
        report = ps.fit_document(doc, ctx, body.terms, excluded=body.excluded, **common)
    if body.session_id is not None:  # so a model stored from this report can say where it came from
        report["source"]["session_id"] = body.session_id
    return jsonable(report)


def correct(db: Session, model: dict | None, pointing_model_id: int | None, azimuth_deg: list[float],
            elevation_deg: list[float]) -> dict:
    """Readings corrected by a model (raw → ideal): the model inline or stored, exactly one."""
    if (model is None) == (pointing_model_id is None):
        raise ApiError(422, "give exactly one of model ({term: arcsec}) or pointing_model_id (a stored "
                            "model)", "pointing_model_id" if model is not None else "model")
    if len(azimuth_deg) != len(elevation_deg):
        raise ApiError(422, f"{len(azimuth_deg)} azimuths but {len(elevation_deg)} "
                            "elevations: give one of each per reading", "elevation_deg")
    stored = None
    if pointing_model_id is not None:
        stored = pointing_models.resolve(db, pointing_model_id, "pointing_model_id")
        terms = ps.check_model(stored.terms, "pointing_model_id")
    else:
        terms = ps.check_model(model, "model")
    az, el = pm.correct_readings(np.radians(azimuth_deg), np.radians(elevation_deg), terms)
    bad = np.flatnonzero(~(np.isfinite(az) & np.isfinite(el)))
    if bad.size:
        raise ApiError(422, "the model diverges at this elevation (tan E, sec E near the zenith): "
                            "correct readings below 89.9°", f"elevation_deg[{int(bad[0])}]")
    return {"azimuth_deg": np.degrees(az).tolist(), "elevation_deg": np.degrees(el).tolist(),
            "model": terms, "pointing_model_id": stored.id if stored else None,
            "pointing_model_name": stored.name if stored else None}


def _from_fit(fit_report: dict[str, Any]) -> dict[str, Any]:
    """The columns a fit report gives: terms, errors, sky RMS, n, source (fields ``fit.*``)."""
    if fit_report.get("method", "pointing_model") != "pointing_model":
        raise InputError(f"not a pointing-model fit report (method {fit_report.get('method')!r}): send the "
                         "answer of POST /api/v1/pointing/fit", "fit.method")
    terms = ps.check_model(fit_report.get("terms"), "fit.terms")
    rms = fit_report.get("sky_rms_arcsec")
    if rms is not None and (isinstance(rms, bool) or not isinstance(rms, int | float)
                            or not math.isfinite(rms) or rms < 0):
        raise InputError("must be a finite, non-negative number of arcseconds", "fit.sky_rms_arcsec")
    n = fit_report.get("n")
    if n is not None and (isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= MAX_ID):
        raise InputError("must be the number of points fitted (a positive integer)", "fit.n")
    src = fit_report.get("source") if isinstance(fit_report.get("source"), dict) else {}
    if src.get("kind") == "tpoint":
        caption = str(src.get("caption") or "").strip()
        source = f"tpoint file: {caption}" if caption else "tpoint file"
    elif src.get("kind") == "time_angle":
        sid = src.get("session_id")
        source = f"session {sid}" if isinstance(sid, int) else "time-angle document"
    else:
        source = "fit"
    return {"terms": terms, "errors": ps.check_errors(fit_report.get("errors"), "fit.errors", terms),
            "sky_rms_arcsec": None if rms is None else float(rms), "n_points": n, "source": source[:200]}


def create_model(db: Session, who: Any, instrument_id: int, body: Any) -> m.PointingModel:
    """Keep a model for the instrument: ``{name, terms, errors?}`` or ``{name, fit}``."""
    inst = get_or_404(db, m.Instrument, instrument_id, "instrument")
    if body.fit is not None:
        for key in ("terms", "errors"):
            if getattr(body, key) is not None:
                raise ApiError(422, f"give either fit (a fit report: its {key} are kept) or terms, "
                                    "not both", key)
        values = _from_fit(body.fit)
    elif body.terms is not None:
        terms = ps.check_model(body.terms, "terms")
        values = {"terms": terms, "errors": ps.check_errors(body.errors, "errors", terms),
                  "sky_rms_arcsec": None, "n_points": None, "source": "manual"}
    else:
        raise ApiError(422, "give terms ({term: arcsec}) or fit (the report of POST /api/v1/pointing/fit)",
                       "terms")
    if body.source:
        values["source"] = body.source
    row = store.create_pointing_model(db, who, inst, name=body.name, fit_report=body.fit, **values)
    commit(db)
    return row


def list_models(db: Session, instrument_id: int) -> list[m.PointingModel]:
    get_or_404(db, m.Instrument, instrument_id, "instrument")
    return list(store.list_pointing_models(db, instrument_id))


def get_model(db: Session, model_id: int) -> m.PointingModel:
    return get_or_404(db, m.PointingModel, model_id, "pointing model")


def tpoint_file(state: Any, db: Session, session_id: int) -> tuple[str, int]:
    """A time-angle session's face-left points as a TPOINT ALTAZ file (text, session id)."""
    from ..reductions.tpoint_export import time_angle_tpoint

    s = get_or_404(db, m.ObservationSession, session_id, "session")
    raw = session_store.session_document(db, s, sightings.list_sightings(db, s.id))
    doc = session_service.validate_document(raw)
    caption = f"StarCal session {s.id}" + (f" {s.title}" if s.title else "")
    return time_angle_tpoint(doc, reduction_context(state, db, s.catalog_id), caption), s.id
