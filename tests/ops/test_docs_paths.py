"""Docs cannot point at files that moved: every repository path the README and docs/*.md
name (``tests/…``, ``bench/…``, ``examples/…``, ``backend/…``, ``frontend/…``, ``docs/…``)
exists in the tree."""

from __future__ import annotations

import re

import pytest
from ops_support import REPO

DOCS = [REPO / "README.md", REPO / "CHANGELOG.md", *sorted((REPO / "docs").glob("*.md")),
        REPO / "examples" / "README.md"]
#: a path with a file extension under one of the repository's top-level folders
PATH = re.compile(r"(?<![\w./-])((?:tests|bench|examples|backend|frontend|docs|migrations|scripts)"
                  r"/[\w./-]*\.(?:py|js|mjs|md|json|csv|html|css|tpoint|all|txt|dat|toml|yml))\b")


def named_paths(text: str) -> set[str]:
    return {m.group(1).rstrip(".") for m in PATH.finditer(text)}


def test_the_path_pattern_finds_what_a_doc_names() -> None:
    text = "see `tests/core/astro/test_eop.py`, bench/ingest.py and docs/api.md. Not x/tests/a.py"
    assert named_paths(text) == {"tests/core/astro/test_eop.py", "bench/ingest.py", "docs/api.md"}


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: p.relative_to(REPO).as_posix())
def test_every_path_a_doc_names_exists(doc) -> None:
    missing = sorted(p for p in named_paths(doc.read_text(encoding="utf-8"))
                     if not (REPO / p).exists() and not (REPO / "backend" / p).exists())
    assert not missing, f"{doc.name} names files that do not exist: {missing}"
