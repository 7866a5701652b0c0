"""The import contracts of pyproject.toml (run by `make lint`): the core never imports db, api
or cli; routers never import each other; api sits above services above db; routers hold no
SQL; schemas and ranges are pure. The router contract must name every router the app mounts,
and `lint-imports` must keep every contract — stale exceptions are errors there."""

from __future__ import annotations

import os
import subprocess
import sys
import tomllib
from pathlib import Path

from ops_support import REPO
from starcal.api.app import ROUTERS

CONTRACTS = {c["id"]: c for c in tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["importlinter"]
             ["contracts"]}


def test_the_router_contract_names_every_router():
    assert CONTRACTS["routers"]["type"] == "independence"
    assert CONTRACTS["routers"]["modules"] == [f"starcal.api.routes.{name}" for name in ROUTERS]
    assert CONTRACTS["routers"]["unmatched_ignore_imports_alerting"] == "error"


def test_the_core_contract_covers_the_core():
    core = CONTRACTS["core"]
    assert core["type"] == "forbidden"
    assert set(core["source_modules"]) == {"starcal.astro", "starcal.reductions", "starcal.standards"}
    assert {"starcal.db", "starcal.api"} <= set(core["forbidden_modules"])


def test_the_web_layer_contracts():
    """api above services above db; routers never import SQLAlchemy (no SQL in a router)."""
    assert CONTRACTS["layers"]["layers"] == ["starcal.api", "starcal.services", "starcal.db"]
    assert CONTRACTS["routers"].get("ignore_imports", []) == []
    assert CONTRACTS["routes-no-orm"]["source_modules"] == ["starcal.api.routes"]
    assert CONTRACTS["routes-no-orm"]["forbidden_modules"] == ["sqlalchemy"]
    assert {"starcal.db", "starcal.services", "starcal.api"} <= set(CONTRACTS["pure"]["forbidden_modules"])


def test_lint_imports_keeps_the_contracts(tmp_path):
    tool = Path(sys.executable).with_name("lint-imports")
    path = os.pathsep.join([str(REPO / "backend"), os.environ.get("PYTHONPATH", "")])
    env = {**os.environ, "PYTHONPATH": path}
    proc = subprocess.run([str(tool), "--no-cache"], cwd=REPO, capture_output=True, text=True, timeout=300,
                          env=env)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert f"{len(CONTRACTS)} kept, 0 broken" in proc.stdout
