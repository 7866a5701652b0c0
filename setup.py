"""Build hook: copy the top-level frontend/, migrations/ and alembic.ini into the wheel.

They stay at the top of the repository (where developers and Alembic expect them); a wheel
carries them as package data under ``starcal/share/``, found by :mod:`starcal.resources`.
Everything else about the package is declared in pyproject.toml.
"""

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

ROOT = Path(__file__).resolve().parent
SHARED_FILES = ("frontend", "migrations", "alembic.ini")


class BuildPyWithShare(build_py):
    def run(self):
        super().run()
        if getattr(self, "editable_mode", False):
            return  # an editable install reads them from the source tree
        share = Path(self.build_lib) / "starcal" / "share"
        for name in SHARED_FILES:
            source, target = ROOT / name, share / name
            if source.is_dir():
                shutil.copytree(source, target, dirs_exist_ok=True,
                                ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
            else:
                target.parent.mkdir(parents=True, exist_ok=True)
                shutil.copy2(source, target)


setup(cmdclass={"build_py": BuildPyWithShare})
