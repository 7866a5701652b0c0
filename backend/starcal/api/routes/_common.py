"""Helpers the routers share: loading rows or 404, reference checks, the reduction call."""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from fastapi import Request
from sqlalchemy.orm import Session

from ...db import eop_store, repo
from ...db import models as m
from ...errors import InputError
from ...reductions import ReductionContext, reduce_document
from ..errors import ApiError, not_found

log = logging.getLogger("starcal.api")

#: reference fields of request bodies and the table each must point into
REFERENCES = {
    "instrument_id": (m.Instrument, "instrument"),
    "site_id": (m.Site, "site"),
    "base_point_id": (m.BasePoint, "base point"),
    "catalog_id": (m.StarCatalog, "catalog"),
    "campaign_id": (m.Campaign, "campaign"),
    "observer_id": (m.User, "user"),
}


def get_or_404(db: Session, model: type, ident: int, what: str) -> Any:
    row = db.get(model, ident)
    if row is None:
        raise not_found(what, ident)
    return row


def check_references(db: Session, values: dict[str, Any]) -> None:
    """422 naming the field when an ``*_id`` points at nothing."""
    for key, (model, what) in REFERENCES.items():
        ident = values.get(key)
        if ident is not None and db.get(model, ident) is None:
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


def reduction_context(request: Request, db: Session, catalog_id: int | None,
                      with_eop: bool = True) -> ReductionContext:
    """Context for a reduction: the EOP upload in use, and the catalog (default: Hipparcos-2).

    ``with_eop`` False: the catalog only (resolving targets at ingest needs no EOP)."""
    settings = request.app.state.settings
    catalog = None
    defaults = request.app.state.__dict__.setdefault("default_catalog_ids", set())
    if catalog_id is not None and catalog_id not in defaults:
        row = db.get(m.StarCatalog, catalog_id)
        if row is not None and row.is_default:
            defaults.add(row.id)
        elif row is not None:
            cache = request.app.state.__dict__.setdefault("catalog_cache", {})
            key = (row.id, row.n_stars, row.created_at)
            if key not in cache:
                cache[key] = repo.catalog_from_db(db, row.id)
            catalog = cache[key]
    if catalog is None and settings.catalog_max_mag != 6.5:
        from ...astro.stars import default_catalog

        catalog = default_catalog(settings.catalog_max_mag)
    upload = eop_store.active_upload(db) if with_eop else None
    eop_dir = eop_store.materialize(upload, settings.eop_dir / "uploads") if upload else None
    return ApiReductionContext(catalog=catalog, eop_dir=eop_dir, eop_upload=eop_store.upload_ref(upload))


def end_lookups(db: Session) -> None:
    """End the transaction of the lookups a stateless reduction made (catalog, EOP upload, stored
    model) before it computes: on SQLite every transaction holds the process's writer queue, so
    concurrent reductions would otherwise wait for each other and block ingest meanwhile."""
    db.rollback()


@dataclass
class ApiReductionContext(ReductionContext):
    """The context, and the EOP upload in use (from the database: the same in every process)."""

    eop_upload: dict | None = None


def run_reduction(doc: Any, ctx: ReductionContext) -> dict:
    """``reduce_document`` with every failure answered as 4xx (the input could not be reduced).

    The report's provenance names the EOP upload in use (``eop_upload``: id, file name,
    SHA-256; absent while no upload is in use and only the bundled table serves, so the
    report equals ``starcal reduce``'s)."""
    try:
        report = _with_upload(reduce_document(doc, ctx), ctx)
    except InputError:
        raise
    except Exception as exc:  # a reduction that cannot proceed on this input is the input's problem
        log.exception("reduction failed")
        raise ApiError(422, f"the reduction could not be computed from this input "
                            f"({type(exc).__name__}: {exc})", "sightings") from None
    return jsonable(report)


def _with_upload(report: dict, ctx: ReductionContext) -> dict:
    upload = getattr(ctx, "eop_upload", None)
    if upload is not None and isinstance(report.get("provenance"), dict):
        report["provenance"]["eop_upload"] = upload
    return report
