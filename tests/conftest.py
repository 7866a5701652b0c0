"""Suite-wide fixtures: the data files in tests/data, and the CI rule that nothing skips."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from starcal.db.scratch import ENGINES, postgres_problem, scratch_database

REPO = Path(__file__).resolve().parents[1]
#: real data from other projects, with their licences (tests/data/README.md)
DATA = REPO / "tests" / "data"
IN_CI = os.environ.get("CI", "").lower() in ("1", "true", "yes")


@pytest.fixture(scope="session")
def data_dir() -> Path:
    """tests/data: the MMT pointing run and the OS bright-star catalog (see its README)."""
    return DATA


@pytest.fixture(scope="session")
def test_output() -> Path:
    """A folder for screenshots, PDFs and other artefacts the tests leave behind."""
    out = REPO / "test-output"
    out.mkdir(exist_ok=True)
    return out


@pytest.fixture(scope="module", params=ENGINES)
def scratch_db(request, tmp_path_factory):
    """(engine, URL) of a fresh, empty database: a new SQLite file or a new PostgreSQL schema.

    PostgreSQL comes from STARCAL_TEST_DATABASE_URL; unreachable, the test fails (never skips).
    """
    if request.param == "postgresql":
        problem = postgres_problem()
        if problem:
            pytest.fail(f"{problem}; set STARCAL_TEST_DATABASE_URL (required, CI or not)")
    with scratch_database(request.param, tmp_path_factory.mktemp("db")) as url:
        yield request.param, url
