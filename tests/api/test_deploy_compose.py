"""docker-compose.yml and the Dockerfile: PostgreSQL with a healthcheck and a named volume,
the app built here, migrating, then serving on 0.0.0.0 with STARCAL_DATABASE_URL at `db`."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import yaml
from sqlalchemy.engine import make_url

REPO = Path(__file__).resolve().parents[2]


def compose() -> dict:
    return yaml.safe_load((REPO / "docker-compose.yml").read_text())


def test_services_ports_healthcheck_and_url():
    doc = compose()
    assert set(doc["services"]) == {"db", "app"}
    db, app = doc["services"]["db"], doc["services"]["app"]
    assert db["image"].startswith("postgres:")
    assert "pg_isready" in " ".join(db["healthcheck"]["test"])
    volume = db["volumes"][0].split(":")
    assert volume[1] == "/var/lib/postgresql/data" and volume[0] in doc["volumes"]  # named volume

    assert app["build"] == "."
    assert app["depends_on"]["db"]["condition"] == "service_healthy"
    assert app["ports"] == ["8000:8000"]
    command = " ".join(app["command"])
    assert command.index("--migrate-only") < command.index("serve --host 0.0.0.0")
    url = make_url(app["environment"]["STARCAL_DATABASE_URL"].replace("${STARCAL_DB_PASSWORD:-starcal}",
                                                                      "pw"))
    assert url.get_backend_name() == "postgresql" and url.get_driver_name() == "psycopg"
    assert url.host == "db" and url.port == 5432
    assert url.username == db["environment"]["POSTGRES_USER"]
    assert url.database == db["environment"]["POSTGRES_DB"]
    assert "/api/v1/health" in " ".join(app["healthcheck"]["test"])
    assert app["volumes"][0].split(":")[0] in doc["volumes"]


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


def test_docker_compose_config_when_the_client_exists(tmp_path):
    docker = shutil.which("docker")
    has_compose = docker is not None and subprocess.run(
        [docker, "compose", "version"], capture_output=True, timeout=30).returncode == 0
    if not has_compose:  # the YAML is still checked above; `config` needs the compose plugin
        assert yaml.safe_load((REPO / "docker-compose.yml").read_text())["services"]
        return
    out = subprocess.run([docker, "compose", "-f", str(REPO / "docker-compose.yml"), "config"],
                         capture_output=True, text=True, timeout=60, cwd=REPO)
    assert out.returncode == 0, out.stderr
    resolved = yaml.safe_load(out.stdout)
    env = resolved["services"]["app"]["environment"]
    assert env["STARCAL_DATABASE_URL"].startswith("postgresql+psycopg://starcal:")
    assert "@db:5432/starcal" in env["STARCAL_DATABASE_URL"]
