"""Migration 0009 on SQLite and PostgreSQL: existing IERS uploads get measured_until_mjd and
predicted_from_mjd from their stored file, as astropy reads it; an unreadable text gets NULL."""

from __future__ import annotations

from datetime import UTC, datetime
from pathlib import Path

import sqlalchemy as sa
from astropy.utils import iers
from starcal.db import migrate

LINES = [line for line in Path(iers.IERS_A_FILE).read_text().splitlines() if line[57:58].strip()]
TEXT = "\n".join(LINES[-700:])  # a year measured, then the predictions


def test_existing_uploads_are_backfilled(db_url, tmp_path):
    migrate.upgrade(db_url, "0008_instrument_camera")
    uploads = sa.table("eop_uploads", *(sa.column(c) for c in (
        "id", "filename", "sha256", "content", "description", "mjd_first", "mjd_last", "created_at",
        "activated_at", "measured_until_mjd", "predicted_from_mjd")))
    engine = sa.create_engine(db_url)
    try:
        with engine.begin() as conn:
            for i, content in ((1, TEXT), (2, "not an IERS file\n")):
                conn.execute(uploads.insert().values(
                    id=i, filename=f"f{i}.data", sha256="0" * 64, content=content, description="",
                    mjd_first=1.0, mjd_last=2.0, created_at=datetime(2026, 1, i, tzinfo=UTC),
                    activated_at=None))
        migrate.upgrade(db_url)
        with engine.connect() as conn:
            got = {r.id: (r.measured_until_mjd, r.predicted_from_mjd)
                   for r in conn.execute(sa.select(uploads).order_by(uploads.c.id))}
    finally:
        engine.dispose()
    path = tmp_path / "finals2000A.test"
    path.write_text(TEXT)
    table = iers.IERS_A.open(str(path))
    first_predicted = table.meta["predictive_index"]
    mjd = table["MJD"].value
    assert got[1] == (float(mjd[first_predicted - 1]), float(mjd[first_predicted]))
    assert got[2] == (None, None)
    migrate.check(db_url)
