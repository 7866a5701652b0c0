"""Migration 0010 on SQLite and PostgreSQL: the register tables (sites, base points, instruments,
campaigns, catalogs) never give a deleted row's id again.

On SQLite the tables are rebuilt with AUTOINCREMENT from 0009 with rows in them, rows of other
tables referring to them and a catalog's stars (ON DELETE CASCADE): every row, column, index,
constraint, server default and foreign key is kept, sqlite_sequence starts past the largest id
held or recorded as deleted in the audit log, and down / up again keeps it all. On PostgreSQL
the migration changes nothing. A migration that leaves a dangling foreign key is not committed.
"""

from __future__ import annotations

import sqlite3
from datetime import datetime

import pytest
import sqlalchemy as sa
from alembic import command
from starcal.db import migrate, registers
from starcal.db import models as m
from starcal.db.base import Base
from starcal.db.scratch import scratch_database

REGISTERS = ("sites", "base_points", "instruments", "campaigns", "catalogs")
BEFORE = "0009_eop_coverage"
WHEN = datetime(2026, 12, 1, 12, 0, 0)


def test_the_models_ask_for_autoincrement_on_every_deletable_register():
    asked = {t.name for t in Base.metadata.tables.values() if t.dialect_options["sqlite"]["autoincrement"]}
    assert asked == set(REGISTERS) == {model.__tablename__ for model in registers.REFERRERS}
    # rendered for SQLite (alembic check does not compare table options: the sqlite_master test does)
    ddl = str(sa.schema.CreateTable(m.Site.__table__).compile(dialect=sa.dialects.sqlite.dialect()))
    assert "PRIMARY KEY AUTOINCREMENT" in ddl


def table_sql(engine: sa.Engine) -> dict[str, str]:
    with engine.connect() as conn:
        return dict(conn.execute(sa.text("SELECT name, sql FROM sqlite_master WHERE type = 'table'")).all())


def schema(engine: sa.Engine) -> dict[str, dict]:
    """Every table's columns (type, null, server default), primary key columns, foreign keys,
    unique and check constraints and indexes, as the database reports them."""
    insp = sa.inspect(engine)
    out = {}
    for name in sorted(insp.get_table_names()):
        if name == "alembic_version":
            continue
        out[name] = {
            "columns": [(c["name"], str(c["type"]), c["nullable"], c.get("default"))
                        for c in insp.get_columns(name)],
            "pk": insp.get_pk_constraint(name)["constrained_columns"],
            "fks": sorted((f["name"], tuple(f["constrained_columns"]), f["referred_table"],
                           tuple(f["referred_columns"]), tuple(sorted(f["options"].items())))
                          for f in insp.get_foreign_keys(name)),
            "uniques": sorted((u["name"], tuple(u["column_names"]))
                              for u in insp.get_unique_constraints(name)),
            "checks": sorted((c["name"], " ".join(c["sqltext"].split()))
                             for c in insp.get_check_constraints(name)),
            "indexes": sorted((i["name"], tuple(i["column_names"]), bool(i["unique"]))
                              for i in insp.get_indexes(name)),
        }
    return out


def contents(engine: sa.Engine) -> dict[str, list]:
    meta = sa.MetaData()
    meta.reflect(engine)
    with engine.connect() as conn:
        return {name: sorted(tuple(r) for r in conn.execute(sa.select(t)))
                for name, t in meta.tables.items() if name != "alembic_version"}


def fill(engine: sa.Engine) -> dict[str, int]:
    """Rows at 0009: registers, rows referring to them, stars, an audited delete; their ids."""
    meta = sa.MetaData()
    meta.reflect(engine)
    t = meta.tables

    def add(conn, table: str, /, **values) -> int:
        return conn.execute(t[table].insert().values(**values)).inserted_primary_key[0]

    with engine.begin() as conn:
        ids = {"user": add(conn, "users", username="obs", full_name="", role="observer", password_hash="x",
                           active=True, created_at=WHEN)}
        for k in range(3):
            ids["site"] = add(conn, "sites", name=f"site {k}", latitude_deg=40.0 + k, longitude_deg=117.6,
                              height_m=900.0, approximate=False, notes="", created_at=WHEN)
        ids["base_point"] = add(conn, "base_points", name="BP", site_id=ids["site"], latitude_deg=40.4,
                                longitude_deg=117.6, height_m=0.0, sigma_latitude_arcsec=0.1,
                                sigma_longitude_s=0.01, deflection_xi_arcsec=1.5, deflection_eta_arcsec=-2.0,
                                source="", created_at=WHEN)
        ids["instrument"] = add(conn, "instruments", kind="theodolite", model="T3", serial="T3-1", owner="",
                                notes="", created_at=WHEN, pe_grade=1, camera={"rotation_deg": 1.0})
        ids["catalog"] = add(conn, "catalogs", name="cat", description="", source_format="csv",
                             is_default=True, n_stars=2, created_at=WHEN)
        for hip in (32349, 11767):
            add(conn, "stars", catalog_id=ids["catalog"], hip=hip, name="", ra_deg=1.0, dec_deg=2.0,
                pmra_cosdec_masyr=0.0, pmdec_masyr=0.0, parallax_mas=0.0, rv_kms=0.0, epoch_jd_tt=2451545.0)
        ids["campaign"] = add(conn, "campaigns", name="C1", observer_id=ids["user"],
                              instrument_id=ids["instrument"], base_point_id=ids["base_point"], notes="",
                              created_at=WHEN)
        ids["session"] = add(conn, "sessions", title="", method="arc_length", status="submitted",
                             observer_id=ids["user"], instrument_id=ids["instrument"], site_id=ids["site"],
                             base_point_id=ids["base_point"], catalog_id=ids["catalog"],
                             campaign_id=ids["campaign"], campaign_phase="pre", options={}, notes="",
                             created_at=WHEN, updated_at=WHEN, review_comment="")
        add(conn, "sightings", session_id=ids["session"], client_id="c1", target="HIP 32349", azimuth_deg=1.0,
            elevation_deg=45.0, raw={"target": "HIP 32349"}, created_at=WHEN, excluded=False)
        add(conn, "pointing_models", instrument_id=ids["instrument"], name="pm", terms={"IE": 1.0}, source="",
            created_at=WHEN)
        # the newest instrument deleted under 0009 (its hook numbered new rows past it)
        gone = add(conn, "instruments", kind="other", model="", serial="gone", owner="", notes="",
                   created_at=WHEN)
        conn.execute(t["instruments"].delete().where(t["instruments"].c.id == gone))
        add(conn, "audit_log", at=WHEN, username="sup", action="delete", entity="instruments", entity_id=gone)
        ids["deleted_instrument"] = gone
    return ids


def new_row(conn, name: str) -> int:
    n = conn.execute(sa.text(f"SELECT COUNT(*) FROM {name}")).scalar()
    row = {
        "sites": dict(name=f"new site {n}", latitude_deg=1.0, longitude_deg=2.0, height_m=0.0,
                      approximate=False, notes="", created_at=WHEN),
        "base_points": dict(name=f"new bp {n}", latitude_deg=1.0, longitude_deg=2.0, height_m=0.0, source="",
                            created_at=WHEN),
        "instruments": dict(kind="other", model="", serial=f"new {n}", owner="", notes="", created_at=WHEN),
        "campaigns": dict(name=f"new campaign {n}", notes="", created_at=WHEN),
        "catalogs": dict(name=f"new cat {n}", description="", source_format="csv", is_default=False,
                         n_stars=0, created_at=WHEN),
    }[name]
    table = sa.table(name, *(sa.column(k) for k in ("id", *row)))
    return conn.execute(table.insert().values(**row).returning(table.c.id)).scalar_one()


def test_upgrade_from_0009_keeps_everything_and_never_reuses_an_id(scratch_db):
    kind, url = scratch_db
    migrate.upgrade(url, BEFORE)
    engine = sa.create_engine(url)
    try:
        ids = fill(engine)
        shape, rows = schema(engine), contents(engine)
        migrate.upgrade(url)
        assert schema(engine) == shape
        assert contents(engine) == rows
        migrate.check(url)
        if kind == "sqlite":
            sql = table_sql(engine)
            assert {name for name, text in sql.items() if "AUTOINCREMENT" in (text or "")} == set(REGISTERS)
            with engine.connect() as conn:
                seq = dict(conn.execute(sa.text("SELECT name, seq FROM sqlite_sequence")).all())
            assert seq["instruments"] == ids["deleted_instrument"]  # past the audited delete
            assert {k: seq[k] for k in ("sites", "base_points", "campaigns", "catalogs")} == \
                {"sites": ids["site"], "base_points": ids["base_point"], "campaigns": ids["campaign"],
                 "catalogs": ids["catalog"]}
        with engine.begin() as conn:
            assert new_row(conn, "instruments") > ids["deleted_instrument"]
            for name in REGISTERS:  # at the db level: delete the newest row, insert: a new id
                newest = new_row(conn, name)
                conn.execute(sa.text(f"DELETE FROM {name} WHERE id = :id"), {"id": newest})
                assert new_row(conn, name) == newest + 1

        rows = contents(engine)
        command.downgrade(migrate.alembic_config(url), BEFORE)
        assert schema(engine) == shape
        assert contents(engine) == rows
        if kind == "sqlite":
            assert not [name for name, text in table_sql(engine).items() if "AUTOINCREMENT" in (text or "")]
        migrate.upgrade(url)
        assert schema(engine) == shape
        assert contents(engine) == rows
        migrate.check(url)
        if kind == "sqlite":
            assert {name for name, text in table_sql(engine).items() if "AUTOINCREMENT" in (text or "")} == \
                set(REGISTERS)
            with engine.connect() as conn:
                assert conn.execute(sa.text("PRAGMA foreign_key_check")).all() == []
    finally:
        engine.dispose()


def test_a_fresh_database_has_autoincrement_exactly_where_the_models_ask(scratch_db, tmp_path):
    kind, _ = scratch_db
    with scratch_database(kind, tmp_path) as url:
        migrate.upgrade(url)
        engine = sa.create_engine(url)
        try:
            if kind == "sqlite":
                sql = table_sql(engine)
                for table in Base.metadata.tables.values():
                    asked = table.dialect_options["sqlite"]["autoincrement"]
                    assert ("AUTOINCREMENT" in sql[table.name]) == asked, table.name
            with engine.begin() as conn:
                for name in REGISTERS:
                    first = new_row(conn, name)
                    conn.execute(sa.text(f"DELETE FROM {name} WHERE id = :id"), {"id": first})
                    assert new_row(conn, name) == first + 1
        finally:
            engine.dispose()


def test_a_migration_leaving_a_dangling_foreign_key_commits_nothing(tmp_path):
    """SQLite: foreign keys are off while the tables are rebuilt; PRAGMA foreign_key_check
    before the commit refuses a database where a row names no row."""
    url = f"sqlite:///{tmp_path / 'dangling.sqlite3'}"
    migrate.upgrade(url, BEFORE)
    raw = sqlite3.connect(tmp_path / "dangling.sqlite3")  # foreign keys off by default
    raw.execute("INSERT INTO users (username, full_name, role, password_hash, active, created_at) "
                "VALUES ('obs', '', 'observer', 'x', 1, '2026-12-01 12:00:00')")
    raw.execute("INSERT INTO base_points (name, site_id, latitude_deg, longitude_deg, height_m, source, "
                "created_at) VALUES ('BP', 999, 1, 2, 0, '', '2026-12-01 12:00:00')")
    raw.commit()
    raw.close()
    with pytest.raises(RuntimeError, match="foreign key"):
        migrate.upgrade(url)
    engine = sa.create_engine(url)
    try:
        with engine.connect() as conn:
            assert conn.execute(sa.text("SELECT version_num FROM alembic_version")).scalar() == BEFORE
        assert not [name for name, text in table_sql(engine).items() if "AUTOINCREMENT" in (text or "")]
    finally:
        engine.dispose()
