# StarCal on PostgreSQL:  docker compose up --build   →  http://localhost:8000 (API docs at /docs)
# The first start prints the generated `admin` password in the `migrate` service's log unless
# STARCAL_ADMIN_PASSWORD is set (e.g. in a .env file beside this one).
#
# `migrate` applies the migrations (and loads the default catalog, creates `admin`, makes the
# JWT signing key) once and exits; `app` starts after it, without migrating. The app keeps no
# state of its own: run more replicas (`docker compose up --scale app=2`, with the port
# mapping moved to a proxy) and they agree, because they share the database and the signing
# key — set STARCAL_SECRET_KEY (here or in .env); without it the key is generated once into
# the shared `appdata` volume.

x-starcal: &starcal
  build: .
  image: starcal:local
  environment:
    STARCAL_DATABASE_URL: postgresql+psycopg://starcal:${STARCAL_DB_PASSWORD:-starcal}@db:5432/starcal
    STARCAL_DATA_DIR: /data
    STARCAL_ADMIN_PASSWORD: ${STARCAL_ADMIN_PASSWORD:-}
    STARCAL_SECRET_KEY: ${STARCAL_SECRET_KEY:-}
    STARCAL_LOG_FORMAT: ${STARCAL_LOG_FORMAT:-text}
  volumes:
    - appdata:/data

services:
  db:
    image: postgres:16
    environment:
      POSTGRES_USER: starcal
      POSTGRES_PASSWORD: ${STARCAL_DB_PASSWORD:-starcal}
      POSTGRES_DB: starcal
    volumes:
      - pgdata:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U starcal -d starcal"]
      interval: 5s
      timeout: 5s
      retries: 12
      start_period: 10s
    restart: unless-stopped

  migrate:
    <<: *starcal
    depends_on:
      db:
        condition: service_healthy
    command: ["starcal", "serve", "--migrate-only"]
    restart: "no"

  app:
    <<: *starcal
    depends_on:
      db:
        condition: service_healthy
      migrate:
        condition: service_completed_successfully
    command: ["starcal", "serve", "--no-migrate", "--host", "0.0.0.0", "--port", "8000"]
    ports:
      - "8000:8000"
    healthcheck:
      test: ["CMD", "python", "-c", "import sys, urllib.request; sys.exit(urllib.request.urlopen('http://127.0.0.1:8000/api/v1/health', timeout=4).status != 200)"]
      interval: 10s
      timeout: 5s
      retries: 5
      start_period: 60s
    restart: unless-stopped

volumes:
  pgdata:
  appdata:
