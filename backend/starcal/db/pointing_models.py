"""Pointing models stored per instrument."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from . import models as m
from .audit import audit, snapshot
from .base import utcnow


def get_pointing_model(db: Session, model_id: int) -> m.PointingModel | None:
    return db.get(m.PointingModel, model_id)


def create_pointing_model(db: Session, actor: Any, instrument: m.Instrument, *, name: str,
                          terms: dict, errors: dict | None = None, sky_rms_arcsec: float | None = None,
                          n_points: int | None = None, source: str = "manual",
                          fit_report: dict | None = None) -> m.PointingModel:
    """Store a pointing model for ``instrument`` (terms validated by the model class).

    The audit entry holds every column but ``fit_report`` (kept in the row itself, unchanged)."""
    row = m.PointingModel(
        instrument_id=instrument.id, name=name, terms=terms, errors=errors,
        sky_rms_arcsec=sky_rms_arcsec, n_points=n_points, source=source, fit_report=fit_report,
        created_by_id=getattr(actor, "user_id", None), created_at=utcnow(),
    )
    db.add(row)
    db.flush()
    audit(db, actor, "create", row, after={**snapshot(row, exclude=("fit_report",)),
                                           "fit_report": None if fit_report is None else "stored"})
    return row


def list_pointing_models(db: Session, instrument_id: int) -> Sequence[m.PointingModel]:
    """The instrument's stored models, newest first."""
    pm = m.PointingModel
    return db.scalars(select(pm).where(pm.instrument_id == instrument_id)
                      .order_by(pm.created_at.desc(), pm.id.desc())).all()

