# StarCal server image: the API, the docs and the tablet app, offline (no CDN, no IERS downloads).
# Stage 1 builds the wheel (frontend, migrations and alembic.ini inside it as package data);
# stage 2 installs that wheel: no source tree, no editable install.
FROM python:3.11-slim AS build
ENV PIP_NO_CACHE_DIR=1 PIP_DISABLE_PIP_VERSION_CHECK=1
WORKDIR /src
COPY pyproject.toml setup.py MANIFEST.in README.md LICENSE CHANGELOG.md alembic.ini ./
COPY backend ./backend
COPY migrations ./migrations
COPY frontend ./frontend
RUN pip wheel --no-deps -w /dist .

FROM python:3.11-slim
ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    STARCAL_DATA_DIR=/data
COPY --from=build /dist /dist
RUN pip install /dist/starcal-*.whl && rm -rf /dist \
    && useradd --create-home --uid 10001 starcal \
    && mkdir -p /data && chown starcal /data
USER starcal
WORKDIR /data
VOLUME ["/data"]
EXPOSE 8000
HEALTHCHECK --interval=10s --timeout=5s --start-period=60s --retries=5 \
    CMD ["python", "-c", "import sys, urllib.request; sys.exit(urllib.request.urlopen('http://127.0.0.1:8000/api/v1/health', timeout=4).status != 200)"]
# `starcal serve` applies the migrations, loads the default catalog once and creates `admin`
CMD ["starcal", "serve", "--host", "0.0.0.0", "--port", "8000"]
