"""registers on SQLite: AUTOINCREMENT, so a deleted row's id is never given again

Without AUTOINCREMENT SQLite numbers a new row max(rowid) + 1: deleting the newest site,
base point, instrument, campaign or catalog would hand its id to the next one, and a field
device's cached id, or the audit trail, would then name another record. With it SQLite keeps
the largest id ever given in ``sqlite_sequence`` and numbers past it (sqlite.org/autoinc.html).
PostgreSQL: nothing to do, its sequences never give an id twice.

Each table is rebuilt in Alembic batch mode (``recreate="always"``) from the table as it stands
(reflected: columns, server defaults, primary key, unique, check and foreign key constraints,
indexes), with ``sqlite_autoincrement``. ``sqlite_sequence`` then starts at the larger of the
table's largest id and the largest id the audit log records as deleted from it: until this
migration an ORM hook numbered new rows past the deleted ones, and those ids stay given.

Dropping a table that others refer to needs SQLite's foreign keys off (a DROP TABLE deletes
every row first: the sessions' references would fail, and ON DELETE CASCADE would empty the
catalogs' stars). PRAGMA foreign_keys cannot change inside a transaction, so migrations/env.py
turns it off before the transaction, runs ``PRAGMA foreign_key_check`` before committing, and
turns it on again; this migration refuses to run with foreign keys on.

The downgrade rebuilds the tables without AUTOINCREMENT (their sqlite_sequence rows go with
the dropped tables).

Revision ID: 0010_register_autoincrement
Revises: 0009_eop_coverage
Create Date: 2026-12-16 00:00:00.000000
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0010_register_autoincrement"
down_revision = "0009_eop_coverage"
branch_labels = None
depends_on = None

#: the tables whose rows DELETE /api/v1/{sites,base-points,instruments,campaigns,catalogs} removes
TABLES = ("sites", "base_points", "instruments", "campaigns", "catalogs")


def _sqlite() -> sa.engine.Connection | None:
    """The connection when on SQLite (foreign keys checked off), else None."""
    if op.get_context().dialect.name != "sqlite":
        return None
    if op.get_context().as_sql:
        raise RuntimeError("0010 rebuilds SQLite tables from their reflected schema: run it online")
    bind = op.get_bind()
    if bind.exec_driver_sql("PRAGMA foreign_keys").scalar():
        raise RuntimeError("0010 drops and recreates tables other tables refer to: SQLite's "
                           "foreign keys must be off (migrations/env.py turns them off)")
    return bind


def _rebuild(autoincrement: bool) -> None:
    for name in TABLES:
        with op.batch_alter_table(name, recreate="always",
                                  table_kwargs={"sqlite_autoincrement": autoincrement}):
            pass


def _start_sequence(bind: sa.engine.Connection, name: str) -> None:
    """sqlite_sequence past every id ``name`` holds or the audit log records as deleted."""
    audit = sa.table("audit_log", sa.column("entity", sa.String), sa.column("action", sa.String),
                     sa.column("entity_id", sa.Integer))
    table = sa.table(name, sa.column("id", sa.Integer))
    top = max(bind.scalar(sa.select(sa.func.max(table.c.id))) or 0,
              bind.scalar(sa.select(sa.func.max(audit.c.entity_id))
                          .where(audit.c.entity == name, audit.c.action == "delete")) or 0)
    seq = bind.execute(sa.text("SELECT seq FROM sqlite_sequence WHERE name = :name"),
                       {"name": name}).scalar()
    if seq is None and top:
        bind.execute(sa.text("INSERT INTO sqlite_sequence (name, seq) VALUES (:name, :seq)"),
                     {"name": name, "seq": top})
    elif seq is not None and seq < top:
        bind.execute(sa.text("UPDATE sqlite_sequence SET seq = :seq WHERE name = :name"),
                     {"name": name, "seq": top})


def upgrade() -> None:
    bind = _sqlite()
    if bind is None:
        return
    _rebuild(True)
    for name in TABLES:
        _start_sequence(bind, name)


def downgrade() -> None:
    if _sqlite() is not None:
        _rebuild(False)
