"""The context a reduction runs in (catalog, EOP upload in use) and the reduction call itself.

``state`` is the app's state (``request.app.state``): its ``settings`` and the per-process
catalog caches live there."""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from sqlalchemy.orm import Session

from .. import methods
from ..config import Settings
from ..db import catalogs, eop_store
from ..db import models as m
from ..errors import InputError
from ..exchange import Document
from ..reductions import ReductionContext
from . import reports
from .common import jsonable
from .errors import ApiError

log = logging.getLogger("starcal.api")


class AppState(Protocol):
    """The app's state (``request.app.state``) as the services read it: the settings; its
    ``__dict__`` keeps the per-process catalog caches."""

    settings: Settings


@dataclass
class ApiReductionContext(ReductionContext):
    """The context, and the EOP upload in use (from the database: the same in every process)."""

    eop_upload: dict | None = None


def reduction_context(state: AppState, db: Session, catalog_id: int | None,
                      with_eop: bool = True) -> ReductionContext:
    """Context for a reduction: the EOP upload in use, and the catalog (the built-in Hipparcos-2
    one, or none named: the bundled copy).

    ``with_eop`` False: the catalog only (resolving targets at ingest needs no EOP)."""
    settings = state.settings
    catalog = None
    defaults = state.__dict__.setdefault("default_catalog_ids", set())
    if catalog_id is not None and catalog_id not in defaults:
        row = catalogs.get_catalog(db, catalog_id)
        if row is not None and catalogs.is_builtin(row):  # the bundled copy serves it
            defaults.add(row.id)
        elif row is not None:
            cache = state.__dict__.setdefault("catalog_cache", {})
            key = (row.id, row.n_stars, row.created_at)
            if key not in cache:
                cache[key] = catalogs.catalog_from_db(db, row.id)
            catalog = cache[key]
    if catalog is None and settings.catalog_max_mag != 6.5:
        from ..astro.stars import default_catalog

        catalog = default_catalog(settings.catalog_max_mag)
    upload, eop_dir = eop_in_use(state, db) if with_eop else (None, None)
    return ApiReductionContext(catalog=catalog, eop_dir=eop_dir, eop_upload=eop_store.upload_ref(upload))


def eop_in_use(state: AppState, db: Session) -> tuple[m.EopUpload | None, Path | None]:
    """The EOP upload in use (the database's, the same in every process) and the directory its
    table is kept in on this process (None: the bundled table only)."""
    upload = eop_store.active_upload(db)
    if upload is None:
        return None, None
    return upload, eop_store.materialize(upload, state.settings.eop_dir / "uploads")


def end_lookups(db: Session) -> None:
    """End the transaction of the lookups a stateless reduction made (catalog, EOP upload, stored
    model) before it computes: on SQLite every transaction holds the process's writer queue, so
    concurrent reductions would otherwise wait for each other and block ingest meanwhile."""
    db.rollback()


def run_reduction(doc: Document, ctx: ReductionContext) -> dict[str, Any]:
    """The method's reducer (from the registry, :mod:`starcal.methods`) with every failure
    answered as 4xx (the input could not be reduced); the report validated as its method's
    model (``starcal-report/1``).

    The report's provenance names the EOP upload in use (``eop_upload``: id, file name,
    SHA-256; absent while no upload is in use and only the bundled table serves, so the
    report equals ``starcal reduce``'s)."""
    spec = methods.get(doc.method)
    if spec is None:
        raise InputError.of("reductions.unknown_method", "method", method=doc.method)
    try:
        report = _with_upload(spec.reduce(doc, ctx), ctx)
    except InputError:
        raise
    except Exception as exc:  # a reduction that cannot proceed on this input is the input's problem
        log.exception("reduction failed")
        raise ApiError.of(422, "context.reduction_failed", "sightings", name=type(exc).__name__,
                          detail=str(exc)) from None
    return reports.validated(jsonable(report))


def _with_upload(report: dict, ctx: ReductionContext) -> dict:
    upload = getattr(ctx, "eop_upload", None)
    if upload is not None and isinstance(report.get("provenance"), dict):
        report["provenance"]["eop_upload"] = upload
    return report
