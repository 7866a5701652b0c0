"""The PostgreSQL e2e server is real: ``starcal serve`` on its own fresh schema of
STARCAL_TEST_DATABASE_URL, migrated to head at start by the server itself, reporting
``postgresql``; what the API is told lands in that schema, not elsewhere.

The browser flows marked ``both_engines`` (offline sync, the review loop, approval, a register
round trip) run on this server in their ``[postgresql]`` runs."""

from __future__ import annotations

import httpx
import pytest
from alembic.script import ScriptDirectory
from e2e_support import ADMIN_PASSWORD
from sqlalchemy.engine import make_url
from starcal.db.migrate import alembic_config

pytestmark = [pytest.mark.browser, pytest.mark.postgres]


def test_pg_server_runs_migrated_on_its_own_schema(pg_server):
    health = httpx.get(f"{pg_server.url}/api/v1/health", timeout=10).json()
    assert health["database"] == "postgresql" and health["database_ok"] is True
    options = make_url(pg_server.effective_database_url).query["options"]
    schema = options.removeprefix("-csearch_path=")
    assert schema.startswith("sc_") and schema != "public"
    assert pg_server.scalar("SELECT current_schema()") == schema
    # migrated by `starcal serve` at start: the schema's alembic_version is the repository's head
    head = ScriptDirectory.from_config(alembic_config(pg_server.effective_database_url)).get_current_head()
    assert pg_server.scalar(f'SELECT version_num FROM "{schema}".alembic_version') == head
    # an account made over the API is a row of this schema's users table
    token = httpx.post(f"{pg_server.url}/api/v1/auth/token", timeout=30,
                       data={"username": "admin", "password": ADMIN_PASSWORD}).json()["access_token"]
    name = f"pg-check-{schema[-6:]}"
    r = httpx.post(f"{pg_server.url}/api/v1/users", headers={"Authorization": f"Bearer {token}"},
                   json={"username": name, "password": "pg-check-password-1", "role": "observer"}, timeout=30)
    assert r.status_code == 201, r.text
    assert pg_server.scalar(f'SELECT role FROM "{schema}".users WHERE username = :n', n=name) == "observer"
