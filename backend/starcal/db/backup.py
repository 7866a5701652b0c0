"""Whole-database backup and restore: ``starcal backup FILE`` and ``starcal restore FILE``.

- SQLite: the online backup API (:meth:`sqlite3.Connection.backup`), safe while the server
  runs; the backup is itself a SQLite file.
- PostgreSQL: ``pg_dump --format=custom`` (restored with ``pg_restore --clean --if-exists
  --single-transaction``: all or nothing). A URL with ``options=-csearch_path=<schema>``
  backs up and restores that schema only.

A backup is written to a temporary name beside ``FILE`` and renamed when complete, and an
existing ``FILE`` is never overwritten. A restore replaces everything in the database with
the backup's content, then brings the schema to this version's head (an older backup
gains the newer columns). Stop the server before restoring.
"""

from __future__ import annotations

import os
import shutil
import sqlite3
import subprocess
from pathlib import Path
from urllib.parse import unquote

from sqlalchemy.engine import URL, make_url

from ..errors import InputError

SQLITE_MAGIC = b"SQLite format 3\x00"
PGDUMP_MAGIC = b"PGDMP"


def backup(url: str, target: Path) -> str:
    """Write a backup of the database at ``url`` to ``target``; returns the format used."""
    if target.exists():
        raise InputError.of("backup.target_exists", "FILE", target=target)
    if not target.parent.is_dir():
        raise InputError.of("backup.no_such_directory", "FILE", parent=target.parent)
    tmp = target.with_name(f".{target.name}.{os.getpid()}.partial")
    u = make_url(url)
    try:
        if u.get_backend_name() == "sqlite":
            _sqlite_backup(_sqlite_path(u), tmp)
            kind = "sqlite"
        else:
            _run(["pg_dump", "--format=custom", "--no-owner", "--file", str(tmp),
                  *_pg_args(u), *_schema_args(u)], u)
            kind = "pg_dump custom"
        tmp.replace(target)
    finally:
        tmp.unlink(missing_ok=True)
    return kind


def restore(url: str, source: Path) -> str:
    """Replace the database at ``url`` with the backup in ``source``; returns the format."""
    if not source.is_file():
        raise InputError.of("backup.no_such_file", "FILE", source=source)
    with source.open("rb") as f:
        head = f.read(16)
    u = make_url(url)
    if u.get_backend_name() == "sqlite":
        if head != SQLITE_MAGIC:
            raise InputError.of("backup.not_sqlite_backup", "FILE", source=source)
        _check_sqlite_backup(source)
        _sqlite_backup(source, _sqlite_path(u))
        kind = "sqlite"
    else:
        if not head.startswith(PGDUMP_MAGIC):
            raise InputError.of("backup.not_pg_dump", "FILE", source=source)
        _run(["pg_restore", "--clean", "--if-exists", "--no-owner", "--single-transaction",
              *_pg_args(u, dbname_flag=True), str(source)], u)
        kind = "pg_dump custom"
    from .migrate import upgrade

    upgrade(url)
    return kind


def _sqlite_path(u: URL) -> Path:
    if not u.database or u.database == ":memory:":
        raise InputError.of("backup.memory", "database_url")
    return Path(u.database)


def _sqlite_backup(source: Path, target: Path) -> None:
    src = sqlite3.connect(f"file:{source}?mode=ro", uri=True)
    dst = sqlite3.connect(target)
    try:
        src.backup(dst)
    finally:
        dst.close()
        src.close()


def _check_sqlite_backup(source: Path) -> None:
    con = sqlite3.connect(f"file:{source}?mode=ro", uri=True)
    try:
        names = {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
    finally:
        con.close()
    if "alembic_version" not in names or "sessions" not in names:
        raise InputError.of("backup.not_starcal", "FILE", source=source)


def _pg_args(u: URL, dbname_flag: bool = False) -> list[str]:
    args = []
    if u.host:
        args += ["--host", u.host]
    if u.port:
        args += ["--port", str(u.port)]
    if u.username:
        args += ["--username", u.username]
    args += ["--dbname", u.database or "postgres"] if dbname_flag else [u.database or "postgres"]
    return ["--no-password", *args]


def _schema_args(u: URL) -> list[str]:
    """``--schema`` when the URL sets a search_path (one schema per test run)."""
    options = unquote(str(u.query.get("options", "")))
    for part in options.split():
        if part.startswith("-csearch_path="):
            return ["--schema", part.split("=", 1)[1].split(",")[0]]
    return []


def _run(cmd: list[str], u: URL) -> None:
    if shutil.which(cmd[0]) is None:
        raise InputError.of("backup.tool_missing", "database_url", cmd=cmd[0])
    env = dict(os.environ)
    if u.password:
        env["PGPASSWORD"] = u.password
    done = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if done.returncode != 0:
        raise InputError.of("backup.failed", "FILE", cmd=cmd[0], detail=done.stderr.strip()[:2000])
