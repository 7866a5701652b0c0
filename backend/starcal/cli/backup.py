"""``starcal backup FILE`` and ``starcal restore FILE``: the whole database (db/backup.py)."""

from __future__ import annotations

import argparse
from pathlib import Path


def register(sub) -> None:
    b = sub.add_parser("backup", help="back the database up to FILE (SQLite online backup; "
                                      "PostgreSQL: pg_dump custom format)")
    b.add_argument("file", type=Path, metavar="FILE")
    b.add_argument("--json", action="store_true")
    b.set_defaults(func=run_backup)
    r = sub.add_parser("restore", help="replace the database with the backup in FILE (stop the "
                                       "server first)")
    r.add_argument("file", type=Path, metavar="FILE")
    r.add_argument("--json", action="store_true")
    r.set_defaults(func=run_restore)


def _url() -> str:
    from ..config import get_settings

    return get_settings().effective_database_url


def run_backup(args: argparse.Namespace) -> int:
    from ..db.backup import backup
    from . import emit

    kind = backup(_url(), args.file)
    out = {"backup": str(args.file), "format": kind, "bytes": args.file.stat().st_size}
    emit(out, args.json, f"backed up to {args.file} ({kind}, {out['bytes']} bytes)")
    return 0


def run_restore(args: argparse.Namespace) -> int:
    from ..db.backup import restore
    from . import emit

    kind = restore(_url(), args.file)
    out = {"restored": str(args.file), "format": kind}
    emit(out, args.json, f"restored the database from {args.file} ({kind})")
    return 0
