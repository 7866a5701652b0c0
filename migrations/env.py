"""Alembic environment: StarCal's metadata, batch mode on SQLite, type comparison on.

On SQLite every pending migration runs in one transaction with foreign keys off, so that batch
mode may drop and recreate a table other tables refer to (a DROP TABLE with foreign keys on
would fail on the references, or cascade into them). PRAGMA foreign_keys cannot change inside a
transaction: it is turned off before it, ``PRAGMA foreign_key_check`` runs before the commit
(any row it returns fails the upgrade: nothing is committed) and foreign keys are on again
after it (db/session.py turns them on for every connection).
"""

from __future__ import annotations

from alembic import context
from starcal.db import models  # noqa: F401  (registers the tables)
from starcal.db.base import Base
from starcal.db.session import make_engine

config = context.config
target_metadata = Base.metadata


def _url() -> str:
    url = config.attributes.get("url") or config.get_main_option("sqlalchemy.url")
    if url:
        return url
    from starcal.config import get_settings

    return get_settings().effective_database_url


def _configure(connection) -> None:
    context.configure(
        connection=connection,
        target_metadata=target_metadata,
        render_as_batch=connection.dialect.name == "sqlite",
        compare_type=True,
    )


def _run(connection) -> None:
    """The pending migrations on ``connection``; on SQLite in one transaction, foreign keys off
    (a connection already in a transaction keeps Alembic's own handling and its pragmas)."""
    if connection.dialect.name != "sqlite" or connection.in_transaction():
        _configure(connection)
        with context.begin_transaction():
            context.run_migrations()
        return
    raw = connection.connection.dbapi_connection  # PRAGMA outside SQLAlchemy's (auto)begin
    raw.execute("PRAGMA foreign_keys=OFF")
    try:
        if raw.execute("PRAGMA foreign_keys").fetchone()[0]:
            raise RuntimeError("SQLite kept its foreign keys on: not migrating")
        with connection.begin():
            _configure(connection)  # in the transaction: Alembic then begins and commits none of its own
            migrations = context.get_context()
            before = migrations.get_current_heads()
            context.run_migrations()
            if migrations.get_current_heads() != before:
                broken = connection.exec_driver_sql("PRAGMA foreign_key_check").fetchall()
                if broken:
                    raise RuntimeError("migration left rows whose foreign key names no row "
                                       f"(table, rowid, parent, fk): {broken[:20]}")
    finally:
        raw.execute("PRAGMA foreign_keys=ON")


def run_migrations_offline() -> None:
    url = _url()
    context.configure(url=url, target_metadata=target_metadata, literal_binds=True,
                      render_as_batch=url.startswith("sqlite"), compare_type=True)
    with context.begin_transaction():
        context.run_migrations()


def run_migrations_online() -> None:
    connection = config.attributes.get("connection")
    if connection is not None:
        _run(connection)
        return
    engine = make_engine(_url())
    try:
        with engine.connect() as conn:
            _run(conn)
    finally:
        engine.dispose()


if context.is_offline_mode():
    run_migrations_offline()
else:
    run_migrations_online()
