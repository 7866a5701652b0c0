"""What the services share: a row or 404, reference checks, reports as strict JSON."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from sqlalchemy.orm import Session

from ..db import models as m
from ..db.registers import get_row
from .errors import ApiError, not_found

#: reference fields of request bodies and the table each must point into
REFERENCES = {
    "instrument_id": (m.Instrument, "instrument"),
    "site_id": (m.Site, "site"),
    "base_point_id": (m.BasePoint, "base point"),
    "catalog_id": (m.StarCatalog, "catalog"),
    "campaign_id": (m.Campaign, "campaign"),
    "observer_id": (m.User, "user"),
}


def commit(db: Session) -> None:
    """Commit the request's one transaction (an IntegrityError answers 409 by the app's handler)."""
    db.commit()


def get_or_404(db: Session, model: type, ident: int, what: str) -> Any:
    row = get_row(db, model, ident)
    if row is None:
        raise not_found(what, ident)
    return row


def check_references(db: Session, values: dict[str, Any]) -> None:
    """422 naming the field when an ``*_id`` points at nothing."""
    for key, (model, what) in REFERENCES.items():
        ident = values.get(key)
        if ident is not None and get_row(db, model, ident) is None:
            raise ApiError(422, f"no {what} with id {ident}", key)


def jsonable(obj: Any) -> Any:
    """Reports as strict JSON: numpy scalars to Python, NaN/Inf to null."""
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj
