"""docker-compose.yml and the Dockerfile: PostgreSQL with a healthcheck and a named volume, a
one-shot `migrate` service, then the app (the wheel built here) serving on 0.0.0.0 without
migrating again, both with STARCAL_DATABASE_URL at `db` and the shared signing key; the file
resolved by `docker compose config` (or Debian's docker-compose), required in CI."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import yaml
from sqlalchemy.engine import make_url

REPO = Path(__file__).resolve().parents[2]
IN_CI = os.environ.get("CI", "").lower() in ("1", "true", "yes")


def compose() -> dict:
    return yaml.safe_load((REPO / "docker-compose.yml").read_text())


def test_services_ports_healthcheck_and_url():
    doc = compose()
    assert set(doc["services"]) == {"db", "migrate", "app"}
    db, migrate, app = (doc["services"][k] for k in ("db", "migrate", "app"))
    assert db["image"].startswith("postgres:")
    assert "pg_isready" in " ".join(db["healthcheck"]["test"])
    volume = db["volumes"][0].split(":")
    assert volume[1] == "/var/lib/postgresql/data" and volume[0] in doc["volumes"]  # named volume

    # migrations once: the one-shot service migrates, the app starts after it without migrating
    assert migrate["command"] == ["starcal", "serve", "--migrate-only"] and migrate["restart"] == "no"
    assert migrate["depends_on"]["db"]["condition"] == "service_healthy"
    assert app["depends_on"]["migrate"]["condition"] == "service_completed_successfully"
    assert app["depends_on"]["db"]["condition"] == "service_healthy"
    assert "--no-migrate" in app["command"] and "--migrate-only" not in app["command"]
    assert " ".join(app["command"]).startswith("starcal serve --no-migrate --host 0.0.0.0")
    assert app["ports"] == ["8000:8000"]
    for service in (migrate, app):  # one image, one database, one signing key, one data volume
        assert service["build"] == "." and service["image"] == app["image"]
        env = service["environment"]
        assert env["STARCAL_SECRET_KEY"] == "${STARCAL_SECRET_KEY:-}"
        url = make_url(env["STARCAL_DATABASE_URL"].replace("${STARCAL_DB_PASSWORD:-starcal}", "pw"))
        assert url.get_backend_name() == "postgresql" and url.get_driver_name() == "psycopg"
        assert url.host == "db" and url.port == 5432
        assert url.username == db["environment"]["POSTGRES_USER"]
        assert url.database == db["environment"]["POSTGRES_DB"]
        assert service["volumes"] == ["appdata:/data"] and "appdata" in doc["volumes"]
    assert "/api/v1/health" in " ".join(app["healthcheck"]["test"])


def test_dockerfile_builds_the_wheel_and_installs_it():
    text = (REPO / "Dockerfile").read_text()
    _, build, final = text.split("\nFROM ")  # two stages: build the wheel, install it
    for path in ("backend", "migrations", "alembic.ini", "frontend", "pyproject.toml", "setup.py",
                 "MANIFEST.in", "LICENSE"):
        assert path in build and (REPO / path).exists(), path
    assert "pip wheel" in build
    assert "pip install /dist/starcal-" in final and "-e" not in final.split()
    assert "COPY backend" not in final and "COPY --from=build /dist" in final
    assert '"starcal", "serve", "--host", "0.0.0.0"' in final
    ignored = (REPO / ".dockerignore").read_text().split()
    assert ".venv" in ignored and ".git" in ignored
    assert not {"migrations", "frontend", "backend", "setup.py", "LICENSE", "MANIFEST.in"} & set(ignored)


def compose_client() -> list[str] | None:
    """`docker compose` (the v2 plugin) or Debian's `docker-compose`, whichever is installed."""
    docker = shutil.which("docker")
    if docker and subprocess.run([docker, "compose", "version"], capture_output=True,
                                 timeout=30).returncode == 0:
        return [docker, "compose"]
    legacy = shutil.which("docker-compose")
    return [legacy] if legacy else None


def test_docker_compose_config_resolves_the_file(tmp_path):
    client = compose_client()
    if client is None:
        # .ci/run installs Debian's docker-compose: in CI the client must be there
        assert not IN_CI, "no docker compose client: .ci/run should have installed docker-compose"
        assert yaml.safe_load((REPO / "docker-compose.yml").read_text())["services"]
        return
    env = {"PATH": os.environ.get("PATH", ""), "HOME": str(tmp_path), "STARCAL_SECRET_KEY": "shared-key-1"}
    out = subprocess.run([*client, "-f", str(REPO / "docker-compose.yml"), "config"], capture_output=True,
                         text=True, timeout=120, cwd=REPO, env=env)
    assert out.returncode == 0, out.stderr
    resolved = yaml.safe_load(out.stdout)["services"]
    for name in ("migrate", "app"):
        env = resolved[name]["environment"]
        assert env["STARCAL_DATABASE_URL"] == "postgresql+psycopg://starcal:starcal@db:5432/starcal"
        assert env["STARCAL_SECRET_KEY"] == "shared-key-1"
    assert resolved["app"]["depends_on"]["migrate"]["condition"] == "service_completed_successfully"
