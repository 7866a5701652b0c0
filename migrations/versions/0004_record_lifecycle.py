"""record lifecycle: what an approval pinned, the context frozen at submission, EOP activation

Adds ``sessions.approved_reduction_version``, ``sessions.approved_report_sha256`` and
``sessions.frozen_context``, and ``eop_uploads.activated_at`` (existing uploads count as
activated when they were uploaded, so the newest stays in use).

Revision ID: 0004_record_lifecycle
Revises: 0003
Create Date: 2026-12-16 00:00:00.000000
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0004_record_lifecycle"
down_revision = "0003"
branch_labels = None
depends_on = None


def upgrade() -> None:
    with op.batch_alter_table("sessions", schema=None) as batch_op:
        batch_op.add_column(sa.Column("approved_reduction_version", sa.Integer(), nullable=True))
        batch_op.add_column(sa.Column("approved_report_sha256", sa.String(length=64), nullable=True))
        batch_op.add_column(sa.Column("frozen_context", sa.JSON(), nullable=True))
    with op.batch_alter_table("eop_uploads", schema=None) as batch_op:
        batch_op.add_column(sa.Column("activated_at", sa.DateTime(), nullable=True))
    op.execute("UPDATE eop_uploads SET activated_at = created_at")


def downgrade() -> None:
    with op.batch_alter_table("eop_uploads", schema=None) as batch_op:
        batch_op.drop_column("activated_at")
    with op.batch_alter_table("sessions", schema=None) as batch_op:
        batch_op.drop_column("frozen_context")
        batch_op.drop_column("approved_report_sha256")
        batch_op.drop_column("approved_reduction_version")
