"""Engines and sessions for SQLite (default, in the data directory) and PostgreSQL.

SQLite is opened in WAL mode with a busy timeout, foreign keys on, and every
transaction started with ``BEGIN IMMEDIATE`` so concurrent writers queue instead of
failing on a lock upgrade; within one process they queue on a Python lock (FIFO-ish
hand-over at commit) rather than on SQLite's sleeping busy handler. PostgreSQL URLs may
carry ``?options=-csearch_path%3D<schema>``
(the tests use one schema per run).
"""

from __future__ import annotations

import os
import sqlite3
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from sqlalchemy import Engine, create_engine, event
from sqlalchemy.engine import make_url
from sqlalchemy.orm import Session, sessionmaker

#: one writer lock per SQLite file: threads queue on it instead of polling SQLite's busy handler
_WRITE_LOCKS: dict[str, threading.Lock] = {}
_LOCKS_GUARD = threading.Lock()
WRITE_LOCK_TIMEOUT_S = 30.0


def _write_lock(path: str) -> threading.Lock:
    with _LOCKS_GUARD:
        return _WRITE_LOCKS.setdefault(path, threading.Lock())


class _QueuedConnection(sqlite3.Connection):
    """A pysqlite connection that releases the file's writer lock when its transaction ends."""

    write_lock: threading.Lock | None = None
    holds_lock = False

    def _release(self) -> None:
        if self.holds_lock:
            self.holds_lock = False
            self.write_lock.release()

    def commit(self) -> None:
        try:
            super().commit()
        finally:
            self._release()

    def rollback(self) -> None:
        try:
            super().rollback()
        finally:
            self._release()

    def close(self) -> None:
        try:
            super().close()
        finally:
            self._release()


def _create_private(path: Path) -> None:
    """Create the SQLite file readable by its owner only (0600; SQLite gives its -wal and
    -shm files the same mode). An existing file is left as it is."""
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    except FileExistsError:
        return
    os.close(fd)


def make_engine(url: str, *, pool_size: int = 10) -> Engine:
    """An engine for ``url`` with the pragmas StarCal relies on."""
    u = make_url(url)
    if u.get_backend_name() == "sqlite":
        if u.database and u.database != ":memory:":
            _create_private(Path(u.database))
        lock = _write_lock(str(Path(u.database).resolve()) if u.database else ":memory:")
        engine = create_engine(u, connect_args={"check_same_thread": False, "timeout": 30,
                                                "factory": _QueuedConnection})

        @event.listens_for(engine, "connect")
        def _pragmas(dbapi_conn, _record) -> None:
            dbapi_conn.write_lock = lock
            dbapi_conn.isolation_level = None  # let SQLAlchemy's "begin" event issue BEGIN
            cur = dbapi_conn.cursor()
            cur.execute("PRAGMA journal_mode=WAL")
            cur.execute("PRAGMA foreign_keys=ON")
            cur.execute("PRAGMA busy_timeout=30000")
            cur.execute("PRAGMA synchronous=NORMAL")
            cur.close()

        @event.listens_for(engine, "begin")
        def _begin(conn) -> None:
            dbapi_conn = conn.connection.dbapi_connection
            if not dbapi_conn.holds_lock:
                if not lock.acquire(timeout=WRITE_LOCK_TIMEOUT_S):
                    raise sqlite3.OperationalError("database is locked (writer queue timed out)")
                dbapi_conn.holds_lock = True
            try:
                conn.exec_driver_sql("BEGIN IMMEDIATE")
            except BaseException:
                dbapi_conn._release()
                raise

        return engine
    return create_engine(u, pool_size=pool_size, max_overflow=20, pool_pre_ping=True)


class Database:
    """An engine and its session factory; one per application."""

    def __init__(self, url: str, engine: Engine | None = None):
        self.url = url
        self.engine = engine or make_engine(url)
        self.sessionmaker = sessionmaker(self.engine, expire_on_commit=False, autoflush=True)

    @contextmanager
    def session(self) -> Iterator[Session]:
        """A session that commits on success and rolls back on any exception."""
        with self.sessionmaker() as s:
            try:
                yield s
                s.commit()
            except BaseException:
                s.rollback()
                raise

    def dispose(self) -> None:
        self.engine.dispose()


def reachable(database: Database) -> bool:
    """True when the database answers ``SELECT 1`` (any failure: not reachable)."""
    from sqlalchemy import text

    try:
        with database.engine.connect() as conn:
            conn.execute(text("SELECT 1"))
    except Exception:  # any failure means "not reachable" here, reported, not raised
        return False
    return True
