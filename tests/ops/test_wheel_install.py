"""The wheel: built from a copy of the source, installed (not editable) in a fresh venv, run
from a directory with nothing of StarCal in it: `starcal --version`, and `starcal serve`
answering the UI at /, the API under /api/v1 and the docs at /docs.

The fresh venv gets no dependencies of its own: a .pth file adds this environment's
site-packages after the venv's (so nothing is downloaded), and StarCal itself must come from
the installed wheel — the test checks where it is imported from.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
import tomllib
import zipfile
from pathlib import Path

import httpx
import pytest
from ops_support import REPO, free_port, stop, wait_until_up

PASSWORD = "wheel-test-password-7"
#: the one place the version is written; the wheel, --version and /health must all say it
PROJECT_VERSION = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]["version"]
NOT_SOURCE = shutil.ignore_patterns(".git", ".venv", "build", "*.egg-info", "test-output", "starcal-data",
                                    "__pycache__", "node_modules", "tests")


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> dict:
    tmp = tmp_path_factory.mktemp("wheel")
    source = tmp / "source"
    shutil.copytree(REPO, source, ignore=NOT_SOURCE)
    dist = tmp / "dist"
    built = subprocess.run([sys.executable, "-m", "pip", "wheel", str(source), "--no-deps",
                            "--no-build-isolation", "--no-index", "-q", "-w", str(dist)],
                           capture_output=True, text=True, timeout=300)
    assert built.returncode == 0, built.stderr
    wheel = next(dist.glob("starcal-*.whl"))
    assert wheel.name.startswith(f"starcal-{PROJECT_VERSION}-")
    env = {k: v for k, v in os.environ.items() if not k.startswith(("STARCAL_", "PYTHON"))}
    venv = tmp / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True, timeout=120)
    python = venv / "bin" / "python"
    purelib = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"],
                             capture_output=True, text=True, check=True).stdout.strip()
    inst = subprocess.run([sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps",
                           "--no-index", "-q", str(wheel)],
                          capture_output=True, text=True, timeout=300, env=env)
    assert inst.returncode == 0, inst.stderr
    # then this environment's packages, after the venv's own: the dependencies (installed
    # first, pip cannot mistake this environment's editable StarCal for the wheel)
    Path(purelib, "zz_starcal_test_deps.pth").write_text(
        "\n".join({sysconfig.get_path("purelib"), sysconfig.get_path("platlib")}) + "\n")
    elsewhere = tmp / "elsewhere"
    elsewhere.mkdir()
    env.update(STARCAL_DATA_DIR=str(tmp / "data"), STARCAL_ADMIN_PASSWORD=PASSWORD,
               STARCAL_CATALOG_MAX_MAG="3.0")
    return {"wheel": wheel, "venv": venv, "python": python, "purelib": Path(purelib),
            "cwd": elsewhere, "env": env}


def test_the_wheel_carries_frontend_migrations_and_alembic_ini(installed):
    names = set(zipfile.ZipFile(installed["wheel"]).namelist())
    for path in ("starcal/share/frontend/index.html", "starcal/share/frontend/review/index.html",
                 "starcal/share/alembic.ini", "starcal/share/migrations/env.py",
                 "starcal/share/migrations/script.py.mako", "starcal/astro/data/star_names.csv"):
        assert path in names, path
    versions = {p.name for p in (REPO / "migrations" / "versions").glob("*.py")}
    assert {n.rsplit("/", 1)[1] for n in names if n.startswith("starcal/share/migrations/versions/")} \
        == versions
    assert any(n.endswith(".dist-info/licenses/LICENSE") for n in names)


def test_installed_starcal_is_the_wheel_and_prints_its_version(installed):
    where = subprocess.run([str(installed["python"]), "-c", "import starcal; print(starcal.__file__)"],
                           capture_output=True, text=True, cwd=installed["cwd"], env=installed["env"],
                           check=True).stdout.strip()
    assert Path(where).is_relative_to(installed["purelib"]), where
    out = subprocess.run([str(installed["venv"] / "bin" / "starcal"), "--version"], capture_output=True,
                         text=True, cwd=installed["cwd"], env=installed["env"], timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == f"starcal {PROJECT_VERSION}"


def test_installed_serve_answers_ui_api_and_docs_from_another_directory(installed):
    port = free_port()
    proc = subprocess.Popen([str(installed["venv"] / "bin" / "starcal"), "serve", "--port", str(port)],
                            cwd=installed["cwd"], env=installed["env"], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    base = f"http://127.0.0.1:{port}"
    try:
        health = wait_until_up(proc, base)
        assert health.status_code == 200
        assert health.json()["version"] == PROJECT_VERSION
        home = httpx.get(f"{base}/")
        assert home.status_code == 200
        assert home.text == (REPO / "frontend" / "index.html").read_text()
        review = httpx.get(f"{base}/review/")
        assert review.status_code == 200 and "<html" in review.text.lower()
        docs = httpx.get(f"{base}/docs")
        assert docs.status_code == 200 and "swagger" in docs.text.lower()
        token = httpx.post(f"{base}/api/v1/auth/token", data={"username": "admin", "password": PASSWORD})
        assert token.status_code == 200, token.text
        cats = httpx.get(f"{base}/api/v1/catalogs",
                         headers={"Authorization": f"Bearer {token.json()['access_token']}"})
        assert cats.status_code == 200 and cats.json(), cats.text
    finally:
        out = stop(proc)
    assert "Traceback" not in out, out
    assert not (installed["cwd"] / "starcal-data").exists()  # the data went to STARCAL_DATA_DIR
