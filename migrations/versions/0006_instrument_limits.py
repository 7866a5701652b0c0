"""instrument limits: the instrument's own specification per method (history's "in specification")

Arc length: |Δ| and σ limits; time angle: RMS limits of ΔA·cosE and ΔE; equal altitude
(personal equation): the rule set and grade. All nullable: no limit set.

Revision ID: 0006_instrument_limits
Revises: 0005_deflection
Create Date: 2026-12-16 00:00:00.000000
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0006_instrument_limits"
down_revision = "0005_deflection"
branch_labels = None
depends_on = None

_FLOATS = ("arc_pointing_error_max_arcsec", "arc_sigma_max_arcsec", "ta_daz_cos_el_rms_max_arcsec",
           "ta_del_rms_max_arcsec")


def upgrade() -> None:
    with op.batch_alter_table("instruments", schema=None) as batch_op:
        for name in _FLOATS:
            batch_op.add_column(sa.Column(name, sa.Double(), nullable=True))
        batch_op.add_column(sa.Column("pe_rule_set", sa.String(length=100), nullable=True))
        batch_op.add_column(sa.Column("pe_grade", sa.Integer(), nullable=True))


def downgrade() -> None:
    with op.batch_alter_table("instruments", schema=None) as batch_op:
        for name in ("pe_grade", "pe_rule_set", *reversed(_FLOATS)):
            batch_op.drop_column(name)
