"""eop_uploads: measured_until_mjd and predicted_from_mjd, backfilled from the stored files

Each upload's last day with measured UT1-UTC and polar motion (IERS flag ``I``, or Bulletin
B values) and first day with a predicted one (flag ``P``), as astropy reads the file. Every
upload keeps its file's text (``content``), so existing rows are re-parsed here; a text that
astropy cannot read (none should: uploads were checked) leaves both NULL. The computation is
written out here (not imported) so that this migration does what it did when it was written;
it is the same as ``starcal.astro.eop.measured_and_predicted``.

Revision ID: 0009_eop_coverage
Revises: 0008_instrument_camera
Create Date: 2026-12-16 00:00:00.000000
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import sqlalchemy as sa
from alembic import op

revision = "0009_eop_coverage"
down_revision = "0008_instrument_camera"
branch_labels = None
depends_on = None


def _split(content: str) -> tuple[float | None, float | None]:
    """(measured_until_mjd, predicted_from_mjd) of a finals2000A text; (None, None) if unreadable."""
    import numpy as np
    from astropy.utils import iers

    try:
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "finals2000A.data"
            path.write_text(content, encoding="utf-8")
            table = iers.IERS_A.open(str(path))
            mjd = np.asarray(table["MJD"].value, dtype=float)
            ut1 = np.char.strip(np.asarray(table["UT1Flag"], dtype=str))
            pm = np.char.strip(np.asarray(table["PolPMFlag"], dtype=str))
    except Exception:  # noqa: BLE001 - any parse failure: unknown, NULL
        return None, None
    predicted = (ut1 == "P") | (pm == "P")
    measured = np.isin(ut1, ("I", "B")) & np.isin(pm, ("I", "B"))
    return (float(mjd[measured].max()) if measured.any() else None,
            float(mjd[predicted].min()) if predicted.any() else None)


def upgrade() -> None:
    with op.batch_alter_table("eop_uploads", schema=None) as batch_op:
        batch_op.add_column(sa.Column("measured_until_mjd", sa.Double(), nullable=True))
        batch_op.add_column(sa.Column("predicted_from_mjd", sa.Double(), nullable=True))
    bind = op.get_bind()
    uploads = sa.table("eop_uploads", sa.column("id", sa.Integer), sa.column("content", sa.Text),
                       sa.column("measured_until_mjd", sa.Double),
                       sa.column("predicted_from_mjd", sa.Double))
    ids = [row_id for (row_id,) in bind.execute(sa.select(uploads.c.id).order_by(uploads.c.id))]
    for row_id in ids:  # one text at a time (each may be a few MB)
        content = bind.execute(sa.select(uploads.c.content).where(uploads.c.id == row_id)).scalar_one()
        until, since = _split(content or "")
        if until is not None or since is not None:
            bind.execute(uploads.update().where(uploads.c.id == row_id)
                         .values(measured_until_mjd=until, predicted_from_mjd=since))


def downgrade() -> None:
    with op.batch_alter_table("eop_uploads", schema=None) as batch_op:
        batch_op.drop_column("predicted_from_mjd")
        batch_op.drop_column("measured_until_mjd")
