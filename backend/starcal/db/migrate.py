"""Apply the Alembic migrations (``migrations/``, see :mod:`starcal.resources`) from code: serve and tests."""

from __future__ import annotations

from alembic import command
from alembic.config import Config

from ..resources import alembic_ini, migrations_dir


def alembic_config(url: str) -> Config:
    cfg = Config(str(alembic_ini()))
    cfg.set_main_option("script_location", str(migrations_dir()))
    cfg.attributes["url"] = url
    return cfg


def upgrade(url: str, revision: str = "head") -> None:
    """Bring the database at ``url`` to ``revision`` (empty → head on first start)."""
    command.upgrade(alembic_config(url), revision)


def check(url: str) -> None:
    """Raise if the models and the migrated database differ (``alembic check``)."""
    command.check(alembic_config(url))
