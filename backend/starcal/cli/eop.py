"""``starcal eop show|load|activate``: the Earth orientation StarCal uses, storing a newer IERS
table in the configured database (the store the API reads) and putting an earlier one back."""

from __future__ import annotations

import argparse
from pathlib import Path
from types import SimpleNamespace

from ._args import number, utc_instant


def register(sub) -> None:
    p = sub.add_parser("eop", help="Earth orientation: show values, load an IERS file")
    eop_sub = p.add_subparsers(dest="eop_command", required=True)
    show = eop_sub.add_parser("show", help="DUT1, xp, yp at an instant, with source")
    show.add_argument("--utc", required=True, type=utc_instant, help="instant, ISO 8601 UTC")
    show.add_argument("--dut1", type=number(-1, 1, " s"), help="override UT1-UTC, s")
    show.add_argument("--xp", type=number(-2, 2, '"'), help="override polar motion x, arcsec")
    show.add_argument("--yp", type=number(-2, 2, '"'), help="override polar motion y, arcsec")
    show.add_argument("--json", action="store_true")
    show.set_defaults(func=run_show)
    load = eop_sub.add_parser("load", help="check an IERS finals2000A / Bulletin A file, store it in "
                              "the database and put it in use")
    load.add_argument("file", type=Path)
    load.add_argument("--json", action="store_true")
    load.set_defaults(func=run_load)
    act = eop_sub.add_parser("activate", help="put an earlier upload back in use (rollback)")
    act.add_argument("upload_id", type=int)
    act.add_argument("--json", action="store_true")
    act.set_defaults(func=run_activate)


def run_show(args: argparse.Namespace) -> int:
    from astropy.time import Time

    from ..astro import eop
    from ..config import get_settings
    from . import emit

    utc = Time(args.utc.replace(tzinfo=None), scale="utc")
    override = eop.EopOverride(args.dut1, args.xp, args.yp)
    eo = eop.earth_orientation(utc, override, get_settings().eop_dir)
    out = {
        "utc": args.utc.strftime("%Y-%m-%dT%H:%M:%S.%fZ"),
        "dut1_s": float(eo.dut1_s), "xp_arcsec": float(eo.xp_arcsec), "yp_arcsec": float(eo.yp_arcsec),
        "source": eo.source, "sources": eo.sources,
        "predicted": bool(eo.predicted), "out_of_range": bool(eo.out_of_range),
        "warnings": eo.warnings,
    }
    state = "out of range" if out["out_of_range"] else ("predicted" if out["predicted"] else "measured")
    text = (
        f"UTC {out['utc']}\n  DUT1 {out['dut1_s']:+.7f} s   xp {out['xp_arcsec']:.6f}\"   "
        f"yp {out['yp_arcsec']:.6f}\"   ({state})\n  source: {'; '.join(eo.sources)}"
        + "".join(f"\n  warning: {w}" for w in eo.warnings)
    )
    emit(out, args.json, text)
    return 0


def _store():
    """(settings, database) of the configured database, migrated to head."""
    from ..config import get_settings
    from ..db.migrate import upgrade
    from ..db.session import Database

    settings = get_settings()
    settings.data_dir.mkdir(parents=True, exist_ok=True)
    upgrade(settings.effective_database_url)
    return settings, Database(settings.effective_database_url)


_CLI = SimpleNamespace(user_id=None, username="cli", api_key_id=None)


def _install_active(database, eop_dir: Path) -> None:
    """Install the upload in use as the user table of ``eop_dir`` (the offline commands read it)."""
    from ..db import eop_store

    with database.session() as s:
        row = eop_store.active_upload(s)
        if row is not None:  # None: no upload in use, the bundled table serves
            eop_store.install(row, eop_dir)


def _report(row) -> dict:
    return {"id": row.id, "filename": row.filename, "sha256": row.sha256,
            "description": row.description, "activated_at": row.activated_at.isoformat()}


def run_load(args: argparse.Namespace) -> int:
    """The same store as ``POST /api/v1/eop``: every app process on the database uses it."""
    from ..db import eop_store
    from ..errors import InputError
    from . import emit

    if not args.file.is_file():
        raise InputError(f"no such file: {args.file}", "FILE")
    try:
        content = args.file.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise InputError(f"{args.file} is not a text file (UTF-8)", "FILE") from None
    settings, database = _store()
    try:
        with database.session() as s:
            row = eop_store.receive(s, _CLI, args.file.name, content, field="FILE")
            s.flush()
            out = _report(row)
        _install_active(database, settings.eop_dir)
    finally:
        database.dispose()
    emit(out, args.json, f"stored {args.file} as upload {out['id']} (sha256 {out['sha256']}), now in "
                         f"use\n  {out['description']}")
    return 0


def run_activate(args: argparse.Namespace) -> int:
    from ..db import eop_store
    from ..db import models as m
    from ..errors import InputError
    from . import emit

    settings, database = _store()
    try:
        with database.session() as s:
            row = s.get(m.EopUpload, args.upload_id)
            if row is None:
                raise InputError(f"no EOP upload {args.upload_id}: `GET /api/v1/eop` lists them",
                                 "UPLOAD_ID")
            eop_store.activate(s, _CLI, row)
            s.flush()
            out = _report(row)
        _install_active(database, settings.eop_dir)
    finally:
        database.dispose()
    emit(out, args.json, f"upload {out['id']} ({out['filename']}, sha256 {out['sha256']}) is in use")
    return 0
