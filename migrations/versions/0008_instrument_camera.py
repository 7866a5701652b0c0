"""instruments: the tracking camera (rotation, plate scale, field of view) for miss distances

Sightings may carry the tracker's miss distance in the camera frame; the instrument's
camera (``rotation_deg``, ``plate_scale_arcsec_per_px``, ``field_of_view_x_arcsec``,
``field_of_view_y_arcsec``) turns it into the star's direction. Existing instruments have
none.

Revision ID: 0008_instrument_camera
Revises: 0007_accounts
Create Date: 2026-12-16 00:00:00.000000
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0008_instrument_camera"
down_revision = "0007_accounts"
branch_labels = None
depends_on = None


def upgrade() -> None:
    with op.batch_alter_table("instruments", schema=None) as batch_op:
        batch_op.add_column(sa.Column("camera", sa.JSON(), nullable=True))


def downgrade() -> None:
    with op.batch_alter_table("instruments", schema=None) as batch_op:
        batch_op.drop_column("camera")
