"""Where the files that are not Python live: the frontend, the Alembic migrations, alembic.ini.

In the repository they are the top-level ``frontend/``, ``migrations/`` and ``alembic.ini``
(also for an editable install). A built wheel carries copies of them as package data under
``starcal/share/`` (``setup.py`` puts them there at build time), so an installed StarCal
needs no source tree. The installed copy wins when present.
"""

from __future__ import annotations

from pathlib import Path

#: package data of an installed wheel
SHARE = Path(__file__).resolve().parent / "share"
#: the repository root, when running from a source tree
REPO = Path(__file__).resolve().parents[2]
#: names under SHARE (wheel) and under REPO (source tree)
NAMES = ("frontend", "migrations", "alembic.ini")


def _find(name: str) -> Path:
    installed = SHARE / name
    return installed if installed.exists() else REPO / name


def frontend_dir() -> Path:
    """The static tablet and review app served at ``/``."""
    return _find("frontend")


def migrations_dir() -> Path:
    """Alembic's script location (env.py, versions/)."""
    return _find("migrations")


def alembic_ini() -> Path:
    return _find("alembic.ini")
