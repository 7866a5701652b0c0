"""The type check of pyproject.toml's [tool.mypy] (run by `make lint`, hence by `make test`):
the package passes it, and it does fail on an unhandled None — the kind of bug it is there for."""

from __future__ import annotations

import re
import subprocess
import sys
import tomllib
from pathlib import Path

from ops_support import REPO

MYPY = Path(sys.executable).with_name("mypy")
CONFIG = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["mypy"]


def _mypy(*args: str, cache: Path) -> subprocess.CompletedProcess:
    return subprocess.run([str(MYPY), "--config-file", str(REPO / "pyproject.toml"), "--cache-dir",
                           str(cache), *args], cwd=REPO, capture_output=True, text=True, timeout=600)


def test_make_lint_runs_mypy():
    lint = re.search(r"^lint:.*\n((?:\t.*\n)+)", (REPO / "Makefile").read_text(), re.M)
    assert lint and "\t$(BIN)/mypy\n" in lint.group(1)
    assert CONFIG["packages"] == ["starcal"] and CONFIG["warn_unused_ignores"] is True


def test_the_package_type_checks(tmp_path):
    proc = _mypy(cache=tmp_path)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert proc.stdout.startswith("Success: no issues found")


def test_an_unhandled_none_fails_the_check(tmp_path):
    bad = tmp_path / "unhandled_none.py"
    bad.write_text("def height_m(site: dict[str, float] | None) -> float:\n    return site['height_m']\n")
    proc = _mypy(str(bad), cache=tmp_path / "cache")
    assert proc.returncode == 1
    assert 'Value of type "dict[str, float] | None" is not indexable  [index]' in proc.stdout
