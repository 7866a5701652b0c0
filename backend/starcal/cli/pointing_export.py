"""``starcal pointing export SESSION --tpoint``: a stored time-angle session as a TPOINT file.

From the server (``--server URL``, station key or account key in ``STARCAL_API_KEY``:
``GET /api/v1/exports/sessions/{id}.tpoint``), or else straight from the configured
database (``STARCAL_DATABASE_URL``, default the SQLite file of the data directory) with the
session's catalog and the EOP upload in use, as the server reduces it.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from ..errors import InputError
from . import refused_problem


def add_parser(psub) -> None:
    e = psub.add_parser("export", help="a stored time-angle session as a TPOINT ALTAZ file")
    e.add_argument("session", type=int, metavar="SESSION", help="session id")
    e.add_argument("--tpoint", action="store_true", required=True,
                   help="TPOINT ALTAZ format (south = 0°, east = 90°): the export format")
    e.add_argument("--server", default=None,
                   help="read it from this StarCal server (key in STARCAL_API_KEY); default: the database")
    e.add_argument("--output", "-o", type=Path, default=None, help="write to FILE (default stdout)")
    e.set_defaults(func=run_export)


def from_server(server: str, session_id: int) -> str:
    from ..client import Refused, StationClient, Unreachable

    key = os.environ.get("STARCAL_API_KEY", "").strip()
    if not key:
        raise InputError.of("pointing_export.no_key", "STARCAL_API_KEY")
    if not server.startswith(("http://", "https://")):
        raise InputError.of("pointing_export.server_url", "--server", server=server)
    with StationClient(server, key) as client:
        try:
            return client.request("GET", f"/api/v1/exports/sessions/{session_id}.tpoint").text
        except Refused as exc:
            field = "SESSION" if exc.status == 404 else None
            raise InputError.collect([refused_problem(d, d.get("field") or field, exc.status)
                                      for d in exc.detail]) from None
        except Unreachable as exc:
            raise InputError.of("pointing_export.unreachable", "--server", detail=str(exc)) from None


def from_database(session_id: int) -> str:
    from pydantic import ValidationError
    from sqlalchemy.exc import SQLAlchemyError

    from ..astro.stars import default_catalog
    from ..config import get_settings
    from ..db import catalogs, eop_store, sessions, sightings
    from ..db import models as m
    from ..db.session import Database
    from ..exchange import Document, problems_from_validation
    from ..reductions import ReductionContext
    from ..reductions.tpoint_export import time_angle_tpoint

    settings = get_settings()
    database = Database(settings.effective_database_url)
    try:
        with database.session() as db:
            s = db.get(m.ObservationSession, session_id)
            if s is None:
                raise InputError.of("pointing_export.no_session", "SESSION", session_id=session_id)
            raw = sessions.session_document(db, s, sightings.list_sightings(db, s.id))
            row = db.get(m.StarCatalog, s.catalog_id) if s.catalog_id is not None else None
            stored = row is not None and not catalogs.is_builtin(row)  # the built-in one: the bundled copy
            catalog = catalogs.catalog_from_db(db, row.id) if row is not None and stored else None
            if catalog is None and settings.catalog_max_mag != 6.5:
                catalog = default_catalog(settings.catalog_max_mag)
            upload = eop_store.active_upload(db)
            eop_dir = (eop_store.materialize(upload, settings.eop_dir / "uploads") if upload
                       else settings.eop_dir)
            caption = f"StarCal session {s.id}" + (f" {s.title}" if s.title else "")
    except SQLAlchemyError as exc:
        raise InputError.of("pointing_export.database", "SESSION",
                            detail=type(exc).__name__) from None
    finally:
        database.dispose()
    try:
        doc = Document.model_validate(raw)
    except ValidationError as exc:
        raise InputError.collect(problems_from_validation(exc)) from None
    return time_angle_tpoint(doc, ReductionContext(catalog=catalog, eop_dir=eop_dir), caption)


def run_export(args: argparse.Namespace) -> int:
    if args.session < 1:
        raise InputError.of("pointing_export.session_id", "SESSION")
    text = from_server(args.server, args.session) if args.server else from_database(args.session)
    if args.output is None:
        sys.stdout.write(text)
    else:
        args.output.write_text(text, encoding="utf-8")
    return 0
