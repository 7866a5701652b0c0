"""The frontend's type check (`tsc --checkJs` over frontend/, tsconfig.json, run by `make lint`):
the code passes it, and it does fail on a JSDoc type broken the way real bugs are (a string for
a number in an API shape, an unknown property of an answer)."""

from __future__ import annotations

import json
import re
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
TSC = REPO / "node_modules" / ".bin" / "tsc"


def _tsc(*args: str, cwd: Path = REPO) -> subprocess.CompletedProcess:
    if not TSC.exists():
        pytest.fail("node_modules is missing: run `npm ci` at the repository root (make lint does)")
    return subprocess.run([str(TSC), *args], cwd=cwd, capture_output=True, text=True, timeout=600)


def test_make_lint_runs_tsc_after_npm_ci():
    make = (REPO / "Makefile").read_text()
    lint = re.search(r"^lint:(.*)\n((?:\t.*\n)+)", make, re.M)
    assert lint and "$(NODE_STAMP)" in lint.group(1)
    assert "\tnpx --no-install tsc -p tsconfig.json\n" in lint.group(2)
    assert re.search(r"^\$\(NODE_STAMP\): package.json package-lock.json.*\n\tnpm ci", make, re.M)
    assert "typescript" in json.loads((REPO / "package.json").read_text())["devDependencies"]
    config = json.loads((REPO / "tsconfig.json").read_text())["compilerOptions"]
    assert config["allowJs"] and config["checkJs"] and config["noEmit"]


def test_the_frontend_type_checks():
    proc = _tsc("-p", "tsconfig.json")
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_a_broken_api_shape_fails_the_check(tmp_path):
    (tmp_path / "bad.js").write_text(
        f'/** @typedef {{import("{REPO / "frontend" / "types" / "api"}").AuditEntry}} AuditEntry */\n'
        '/** @param {AuditEntry} e */\nexport const first = (e) => e.after.ids[0];\n'
        'first({ id: "12", at: "", user_id: null, username: "", api_key_id: null, action: "create",\n'
        '        entity: "sightings", entity_id: 12, before: null, after: null });\n'
        '/** @param {import("' + str(REPO / "frontend" / "types" / "api") + '").ReviewBundle} b */\n'
        'export const role = (b) => b.viewer.rol;\n')
    proc = _tsc("--allowJs", "--checkJs", "--noEmit", "--target", "ES2022", "--module", "ES2022",
                "--moduleResolution", "bundler", "bad.js", cwd=tmp_path)
    assert proc.returncode != 0
    assert "Type 'string' is not assignable to type 'number'" in proc.stdout
    assert "Property 'rol' does not exist" in proc.stdout


def test_every_frontend_page_is_in_the_check():
    """The admin pages (and every other page's scripts) are checked, not excluded."""
    files = _tsc("-p", "tsconfig.json", "--listFilesOnly").stdout.splitlines()
    listed = {Path(line).resolve() for line in files}
    for page in ("admin", "review", "js"):
        scripts = sorted((REPO / "frontend" / page).glob("*.js"))
        assert scripts, page
        missing = [s.name for s in scripts if s.resolve() not in listed]
        assert not missing, f"frontend/{page}: {missing} not type-checked; see tsconfig.json include/exclude"
