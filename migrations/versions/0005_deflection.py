"""base points: deflection of the vertical (ξ, η) for geodetic coordinates

A base point's latitude and longitude are astronomical, or geodetic (GNSS) with the
deflection of the vertical that converts them (Φ = φ + ξ, Λ = λ + η sec φ); existing rows
have neither and stay astronomical.

Revision ID: 0005_deflection
Revises: 0004_record_lifecycle
Create Date: 2026-12-16 00:00:00.000000
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0005_deflection"
down_revision = "0004_record_lifecycle"
branch_labels = None
depends_on = None


def upgrade() -> None:
    with op.batch_alter_table("base_points", schema=None) as batch_op:
        batch_op.add_column(sa.Column("deflection_xi_arcsec", sa.Double(), nullable=True))
        batch_op.add_column(sa.Column("deflection_eta_arcsec", sa.Double(), nullable=True))


def downgrade() -> None:
    with op.batch_alter_table("base_points", schema=None) as batch_op:
        batch_op.drop_column("deflection_eta_arcsec")
        batch_op.drop_column("deflection_xi_arcsec")
