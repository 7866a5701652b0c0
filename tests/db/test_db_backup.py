"""``starcal backup`` / ``starcal restore`` round-trip a whole database, on SQLite and PostgreSQL."""

from __future__ import annotations

import io
from contextlib import redirect_stderr, redirect_stdout
from datetime import UTC, datetime

import pytest
from sqlalchemy import select, text
from starcal.cli import main
from starcal.config import get_settings
from starcal.db import audit as audit_db
from starcal.db import eop_store, users
from starcal.db import models as m
from starcal.db import reductions as reductions_db
from starcal.db.base import Base


def contents(database) -> dict[str, list[tuple]]:
    """Every row of every table (and the schema revision), in primary-key order."""
    out = {}
    with database.session() as s:
        for table in Base.metadata.sorted_tables:
            out[table.name] = [tuple(r) for r in s.execute(select(table).order_by(*table.primary_key))]
        out["alembic_version"] = [tuple(r) for r in s.execute(text("SELECT * FROM alembic_version"))]
    return out


def fill(database) -> None:
    """Users, an approved session with sightings and two reduction versions, an EOP upload;
    every write audited."""
    when = datetime(2026, 3, 1, 21, 0, 5, 123456, tzinfo=UTC)
    with database.session() as s:
        obs = users.create_user(s, None, "obs-backup", "a-long-password-1", "observer", "Ö. Server")
        s.flush()
        actor = type("Actor", (), {"user_id": obs.id, "username": obs.username, "api_key_id": None})
        sess = audit_db.create(s, actor, m.ObservationSession(
            method="arc_length", observer_id=obs.id, title="night ☾", options={"skip_bad_sightings": False},
            site={"latitude_deg": 30.1, "longitude_deg": 117.2, "height_m": 12.5}, status="draft",
            created_at=when, updated_at=when))
        s.flush()
        ids = []
        for i in range(3):
            row = audit_db.create(s, actor, m.Sighting(
                session_id=sess.id, client_id=f"b-{i}", target="Polaris" if i % 2 == 0 else "HIP 32349",
                utc=when, azimuth_deg=0.1 + i / 3, elevation_deg=30.0 + 1e-9 * i,
                raw={"target": "Polaris", "azimuth_deg": 0.1 + i / 3}, created_by_id=obs.id,
                created_at=when))
            s.flush()
            ids.append(row.id)
        for v in (1, 2):
            reductions_db.store_reduction(s, actor, sess, {"v": v}, {"method": "arc_length", "value": 0.1 * v,
                                                            "provenance": {"eop": None}}, ids)
        eop_store.store_upload(s, actor, "finals2000A.data", "41684.00 I  0.1\n", "tiny", 41684.0, 41684.0)
        audit_db.update(s, actor, sess, {"status": "approved", "approved_reduction_version": 2,
                                     "approved_report_sha256": "ab" * 32}, action="status:approved")


@pytest.fixture
def cli_env(db_url, tmp_path, monkeypatch):
    monkeypatch.setenv("STARCAL_DATABASE_URL", db_url)
    monkeypatch.setenv("STARCAL_DATA_DIR", str(tmp_path / "data"))
    get_settings.cache_clear()
    yield
    get_settings.cache_clear()


def run(*argv) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = main(list(argv))
    return code, out.getvalue(), err.getvalue()


def test_backup_and_restore_round_trip(database, cli_env, tmp_path):
    fill(database)
    before = contents(database)
    assert before["sessions"] and len(before["reductions"]) == 2 and before["eop_uploads"]
    assert len(before["audit_log"]) >= 8
    file = tmp_path / "starcal.backup"
    code, out, err = run("backup", str(file))
    assert code == 0, err
    assert file.stat().st_size > 0 and "backed up" in out
    assert run("backup", str(file))[0] == 2  # never overwrites

    database.dispose()
    with database.session() as s:  # afterwards: audit and sightings deleted, a user added
        s.execute(text("DELETE FROM audit_log"))
        s.execute(text("DELETE FROM sightings"))
        users.create_user(s, None, "late-comer", "another-password-1", "observer")
    assert contents(database) != before
    database.dispose()
    code, out, err = run("restore", str(file))
    assert code == 0, err
    database.dispose()
    assert contents(database) == before


def test_restore_refuses_what_is_not_a_backup(database, cli_env, tmp_path):
    fill_marker = contents(database)
    junk = tmp_path / "junk.bin"
    junk.write_bytes(b"not a backup at all")
    code, _, err = run("restore", str(junk))
    assert code == 2 and "FILE:" in err and "junk.bin" in err
    code, _, err = run("restore", str(tmp_path / "missing.backup"))
    assert code == 2 and "no such file" in err
    assert contents(database) == fill_marker
