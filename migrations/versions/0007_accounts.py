"""accounts: token generation per user (revocable tokens) and station-key scopes

``users.token_generation`` is carried in every bearer token; logout, a password change, a
role change and (de)activation bump it, so every earlier token stops working.
``api_keys.scope`` limits what a station key may do within its account's rights; keys
made before this revision keep their account's rights (``account``); new keys default to ``ingest``.

Revision ID: 0007_accounts
Revises: 0006_instrument_limits
Create Date: 2026-12-16 00:00:00.000000
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0007_accounts"
down_revision = "0006_instrument_limits"
branch_labels = None
depends_on = None


def upgrade() -> None:
    with op.batch_alter_table("users", schema=None) as batch_op:
        batch_op.add_column(sa.Column("token_generation", sa.Integer(), server_default="0",
                                      nullable=False))
    with op.batch_alter_table("api_keys", schema=None) as batch_op:
        batch_op.add_column(sa.Column("scope", sa.String(length=16), server_default="account",
                                      nullable=False))
        batch_op.create_check_constraint("scope", "scope IN ('ingest', 'read', 'account')")


def downgrade() -> None:
    with op.batch_alter_table("api_keys", schema=None) as batch_op:
        batch_op.drop_constraint("scope", type_="check")
        batch_op.drop_column("scope")
    with op.batch_alter_table("users", schema=None) as batch_op:
        batch_op.drop_column("token_generation")
