"""Logging: JSON records on request with the request id in every record, the X-Request-ID
header (the caller's when sane, else a new one), a JSON 500 with the request id and the
traceback logged under it, the start-up facts at info, a bad STARCAL_LOG_FORMAT refused."""

from __future__ import annotations

import io
import json
import logging
import os
import re
import subprocess
import sys

import pytest
from fastapi.testclient import TestClient
from starcal.api.app import create_app
from starcal.config import Settings
from starcal.db.bootstrap import bootstrap
from starcal.db.session import Database
from starcal.logs import configure_logging


@pytest.fixture
def json_log():
    """StarCal's handler in JSON mode on a buffer; the previous handlers are restored after."""
    root = logging.getLogger()
    before = list(root.handlers), root.level
    buffer = io.StringIO()
    configure_logging("json", "info", stream=buffer)
    yield lambda: [json.loads(line) for line in buffer.getvalue().splitlines()]
    for h in list(root.handlers):
        root.removeHandler(h)
    for h in before[0]:
        root.addHandler(h)
    root.setLevel(before[1])


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    data = tmp_path_factory.mktemp("logdata")
    settings = Settings(data_dir=data, warm_history_on_start=False)
    database = Database(settings.effective_database_url)
    bootstrap(database, admin_password="log-test-password", catalog_max_mag=2.0)
    app = create_app(settings, database)

    def says_something() -> dict:
        logging.getLogger("starcal.test").info("inside the request")
        return {"ok": True}

    def fails() -> dict:
        raise RuntimeError("a bug for the test")

    for path, endpoint in (("/test/log", says_something), ("/test/boom", fails)):
        app.add_api_route(path, endpoint)
        app.router.routes.insert(0, app.router.routes.pop())  # before the frontend mounted at /

    with TestClient(app, raise_server_exceptions=False) as c:
        yield c
    database.dispose()


def test_a_sane_request_id_is_kept_and_in_every_record(client, json_log):
    r = client.get("/test/log", headers={"X-Request-ID": "field-tablet-7:abc.123"})
    assert r.status_code == 200 and r.headers["x-request-id"] == "field-tablet-7:abc.123"
    records = [x for x in json_log() if x["logger"] == "starcal.test"]
    assert records == [{**records[0], "message": "inside the request", "level": "info",
                        "request_id": "field-tablet-7:abc.123"}]
    assert re.match(r"^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z$", records[0]["time"])


@pytest.mark.parametrize("bad", ["", "x" * 129, "has space", "semi;colon", "ünï"])
def test_an_insane_or_missing_request_id_is_replaced(client, bad):
    r = client.get("/api/v1/health", headers={"X-Request-ID": bad.encode("utf-8")} if bad else {})
    assert re.fullmatch(r"[0-9a-f]{32}", r.headers["x-request-id"]), r.headers["x-request-id"]
    other = client.get("/api/v1/health")
    assert other.headers["x-request-id"] != r.headers["x-request-id"]


def test_an_unexpected_error_is_a_json_500_with_the_request_id(client, json_log):
    r = client.get("/test/boom", headers={"X-Request-ID": "req-500"})
    assert r.status_code == 500
    assert r.headers["content-type"] == "application/json"
    assert r.headers["x-content-type-options"] == "nosniff" and r.headers["x-frame-options"] == "DENY"
    assert "frame-ancestors 'none'" in r.headers["content-security-policy"]
    body = r.json()
    assert body["request_id"] == "req-500" and r.headers["x-request-id"] == "req-500"
    assert body["detail"][0]["message"].startswith("internal server error")
    logged = [x for x in json_log() if x["level"] == "error"]
    assert len(logged) == 1 and logged[0]["request_id"] == "req-500"
    assert "RuntimeError: a bug for the test" in logged[0]["exc_info"]
    assert "GET /test/boom" in logged[0]["message"]


def test_outside_a_request_the_id_is_a_dash(json_log):
    logging.getLogger("starcal.test").warning("no request here")
    assert json_log()[-1]["request_id"] == "-"


def _serve_migrate_only(tmp_path, **env):
    full = {**os.environ, "STARCAL_DATA_DIR": str(tmp_path), "STARCAL_CATALOG_MAX_MAG": "2.0",
            "STARCAL_ADMIN_PASSWORD": "log-test-password", **env}
    full.pop("STARCAL_DATABASE_URL", None)
    return subprocess.run([sys.executable, "-m", "starcal.cli", "serve", "--migrate-only"], env=full,
                          capture_output=True, text=True, timeout=300)


def test_start_up_facts_are_logged_at_info_as_json(tmp_path):
    proc = _serve_migrate_only(tmp_path, STARCAL_LOG_FORMAT="json")
    assert proc.returncode == 0, proc.stderr
    records = [json.loads(line) for line in proc.stderr.splitlines()]
    messages = [r["message"] for r in records if r["logger"] == "starcal.serve" and r["level"] == "info"]
    from starcal import __version__

    assert messages[0] == f"starcal {__version__} starting"
    assert any(m.startswith("database: sqlite") and str(tmp_path) in m for m in messages), messages
    assert any(m.startswith("catalog: Hipparcos") for m in messages), messages
    assert any(m.startswith("Earth orientation: bundled IERS finals2000A") for m in messages), messages


def test_text_logs_by_default_and_a_bad_format_is_refused(tmp_path):
    proc = _serve_migrate_only(tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert re.search(r"INFO +starcal\.serve \[-\] catalog: Hipparcos", proc.stderr), proc.stderr
    bad = _serve_migrate_only(tmp_path, STARCAL_LOG_FORMAT="xml")
    assert bad.returncode == 2
    assert "STARCAL_LOG_FORMAT: 'xml': use one of text, json" in bad.stderr
