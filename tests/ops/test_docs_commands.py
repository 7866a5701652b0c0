"""Docs as tests: every `starcal` command line in a fenced ``sh`` block of the README, of
docs/*.md and of examples/README.md runs, in order, and exits 0 (as skyfield tests its docs).

Lines run from a scratch directory that looks like the repository root to them
(``examples/`` and ``tests/data`` linked in, ``.venv`` linked to this environment,
``finals2000A.all`` copied from astropy-iers-data: the README shows loading it), with a
scratch STARCAL_DATA_DIR. ``starcal serve`` is not run here (it does not return; the wheel
and serve tests start it), except ``serve --migrate-only``. A line may say what it prints with
a trailing comment ``# → TEXT``: TEXT must then be in its output. A runnable line may not hold
a placeholder such as ``[--json]`` or ``<file>``. A plain line (no pipe, redirection,
variable or ``.venv/bin/`` prefix) runs in this process, through ``starcal.cli.main`` with
its words as argv, which saves a Python start-up per line; the others run with bash.
"""

from __future__ import annotations

import logging
import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import astropy_iers_data
import pytest
from ops_support import REPO
from starcal.cli import main
from starcal.config import get_settings

DOCS = [REPO / "README.md", *sorted((REPO / "docs").glob("*.md")), REPO / "examples" / "README.md"]
FENCE = re.compile(r"^```sh\n(.*?)^```", re.S | re.M)
ENV_ASSIGNMENT = re.compile(r"^[A-Z_][A-Z0-9_]*=\S*$")
PLACEHOLDER = re.compile(r"\[--|<[^>]+>|\.\.\.|\bFILE\b|\bPRE\.json|\bPOST\.json")
EXPECT = re.compile(r"#\s*→\s*(.+)$")
SHELL = re.compile(r"[|<>$;&`]")


def command_lines(text: str) -> list[str]:
    """The logical lines (backslash continuations joined) of every ``sh`` block."""
    lines = []
    for block in FENCE.findall(text):
        current = ""
        for raw in block.splitlines():
            current += raw.rstrip()
            if current.endswith("\\"):
                current = current[:-1] + " "
                continue
            if current.strip():
                lines.append(current.strip())
            current = ""
    return lines


def program(line: str) -> tuple[str, list[str]]:
    """(command word, its arguments) after leading VAR=value assignments; '' if not parseable."""
    try:
        words = shlex.split(line, comments=True)
    except ValueError:
        return "", []
    while words and ENV_ASSIGNMENT.match(words[0]):
        words = words[1:]
    return (words[0], words[1:]) if words else ("", [])


def runnable(line: str) -> bool:
    word, args = program(line)
    if Path(word).name != "starcal":
        return False
    return not (args[:1] == ["serve"] and "--migrate-only" not in args)


def doc_commands() -> list[tuple[Path, list[str]]]:
    return [(doc, [line for line in command_lines(doc.read_text(encoding="utf-8")) if runnable(line)])
            for doc in DOCS]


def test_the_docs_have_commands_to_run():
    found = dict(doc_commands())
    assert len(found[REPO / "README.md"]) >= 8
    assert found[REPO / "examples" / "README.md"]
    assert sum(len(v) for v in found.values()) >= 20


@pytest.fixture
def workdir(tmp_path_factory) -> Path:
    """A fresh one per document: the files a document writes (backups, fit.json) stay its own."""
    work = tmp_path_factory.mktemp("docs")
    (work / "tests").mkdir()
    (work / "tests" / "data").symlink_to(REPO / "tests" / "data")
    (work / "examples").symlink_to(REPO / "examples")
    (work / ".venv").symlink_to(Path(sys.prefix))
    shutil.copy(astropy_iers_data.IERS_A_FILE, work / "finals2000A.all")
    return work


def run_line(line: str, workdir: Path, env: dict, monkeypatch, capsys) -> tuple[int, str, str]:
    """(exit status, stdout, stderr) of one documented command line."""
    code = line.split("#")[0]
    words = shlex.split(code)
    if words[0] == "starcal" and not SHELL.search(code) and not ENV_ASSIGNMENT.match(words[0]):
        root = logging.getLogger()
        saved = list(root.handlers), root.level  # `serve --migrate-only` configures logging
        with monkeypatch.context() as m:
            m.chdir(workdir)
            m.setenv("STARCAL_DATA_DIR", env["STARCAL_DATA_DIR"])
            m.delenv("STARCAL_DATABASE_URL", raising=False)
            get_settings.cache_clear()
            try:
                rc = main(words[1:])
            except SystemExit as exc:  # --help, --version
                rc = exc.code if isinstance(exc.code, int) else 1
            finally:
                get_settings.cache_clear()
                root.handlers[:] = saved[0]
                root.setLevel(saved[1])
        out, err = capsys.readouterr()
        return rc, out, err
    proc = subprocess.run(["bash", "-c", line], cwd=workdir, env=env, capture_output=True, text=True,
                          timeout=300)
    return proc.returncode, proc.stdout, proc.stderr


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: str(p.relative_to(REPO)))
def test_every_command_line_of_the_doc_runs(doc, workdir, tmp_path, monkeypatch, capsys):
    lines = dict(doc_commands())[doc]
    env = {**os.environ, "STARCAL_DATA_DIR": str(tmp_path / "data"),
           "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"}
    env.pop("STARCAL_DATABASE_URL", None)
    for line in lines:
        assert not PLACEHOLDER.search(line.split("#")[0]), f"{doc.name}: placeholder in a command: {line}"
        rc, out, err = run_line(line, workdir, env, monkeypatch, capsys)
        where = f"{doc.relative_to(REPO)}: {line}"
        assert rc == 0, f"{where}\nexit {rc}\n{err}"
        assert "Traceback" not in err, f"{where}\n{err}"
        if ">" not in line.split("#")[0]:
            assert out.strip(), f"{where}: printed nothing"
        expected = EXPECT.search(line)
        if expected:
            assert expected.group(1).strip() in out, f"{where}\n{out}"


def test_placeholders_and_serve_lines_are_recognised():
    assert not runnable("starcal serve --host 0.0.0.0")
    assert runnable("starcal serve --migrate-only")
    assert runnable("STARCAL_DATA_DIR=/tmp/x .venv/bin/starcal eop show --utc 2024-01-01T00:00:00Z")
    assert not runnable("make serve") and not runnable("curl -s http://127.0.0.1:8000/api/v1/health")
    assert PLACEHOLDER.search("starcal serve [--port 8000]")
    assert PLACEHOLDER.search("starcal reduce <file>") and not PLACEHOLDER.search("starcal reduce a.json")
    joined = command_lines("```sh\nstarcal observe --target Polaris \\\n   --json\n```\n")
    assert [line.split() for line in joined] == [["starcal", "observe", "--target", "Polaris", "--json"]]
