"""The FastAPI application: ``create_app(settings)``.

Routers live in :mod:`starcal.api.routes`, one module per resource, each exposing
``router``; :data:`ROUTERS` lists them in order (add your module's name there). The
static frontend (:func:`starcal.resources.frontend_dir` or ``settings.frontend_dir``) is mounted
at ``/`` after the API, plotly.js from the plotly package at ``/vendor/plotly.min.js``
(gzip-compressed once, :mod:`.vendor_js`) and Swagger UI from the swagger-ui-bundle-v2 package
under ``/vendor/swagger-ui`` (sites are offline: no CDN). Every other answer of 1 kB or more,
but a sign-in's token and a new station key, is gzip-compressed on the way out (:mod:`.compress`).
"""

from __future__ import annotations

import html
import importlib
import json
import logging
import threading
import time
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from pathlib import Path

from fastapi import FastAPI, Request
from fastapi.responses import HTMLResponse, JSONResponse, Response
from fastapi.staticfiles import StaticFiles

from .. import __version__, resources
from ..config import Settings, get_settings
from ..db.session import Database
from . import errors, vendor_js
from .body import BodyLimit
from .compress import Compress
from .headers import SecurityHeaders
from .login import SignIn
from .request_id import RequestId
from .security import secret_key
from .strict_json import harden_router

#: router modules under starcal.api.routes, included in this order under their own prefixes
ROUTERS = (
    "health", "auth", "sessions", "reductions", "catalogs", "instruments", "sites", "eop",
    "campaigns", "audit", "pointing", "pointing_models", "methods",
    "rule_sets",
    "planner",
    "history", "review", "exports", "tpoint_export",
)

def frontend_dir(settings: Settings) -> Path:
    return Path(settings.frontend_dir) if settings.frontend_dir else resources.frontend_dir()


def plotly_js() -> Path | None:
    try:
        import plotly
    except ImportError:
        return None
    path = Path(plotly.__file__).parent / "package_data" / "plotly.min.js"
    return path if path.is_file() else None


def _one_error_shape(schema: dict) -> None:
    """Every documented error answer is ErrorBody (the app's handlers answer nothing else)."""
    components = schema.setdefault("components", {}).setdefault("schemas", {})
    if "ErrorBody" not in components:
        components.update(errors.ErrorBody.model_json_schema(
            ref_template="#/components/schemas/{model}").pop("$defs", {}))
        components["ErrorBody"] = errors.ErrorBody.model_json_schema(
            ref_template="#/components/schemas/{model}")
    error_ref = {"$ref": "#/components/schemas/ErrorBody"}
    for item in schema.get("paths", {}).values():
        for operation in item.values():
            if not isinstance(operation, dict):
                continue
            responses = operation.setdefault("responses", {})
            for code, answer in responses.items():
                if code.startswith(("4", "5")):
                    answer["content"] = {"application/json": {"schema": dict(error_ref)}}
            for code, text in ((401, "No or invalid credentials"), (413, "Body too large"),
                               (422, "Invalid input; each problem names its field")):
                content = {"application/json": {"schema": dict(error_ref)}}
                responses.setdefault(str(code), {"description": text, "content": content})
    components.pop("HTTPValidationError", None)
    components.pop("ValidationError", None)


def _document_schemas(app: FastAPI) -> None:
    """Put the exchange-format models (raw-body routes) into the OpenAPI components."""
    from fastapi.openapi.utils import get_openapi

    from ..exchange import Document

    def openapi() -> dict:
        if app.openapi_schema is None:
            schema = get_openapi(title=app.title, version=app.version, description=app.description,
                                 routes=app.routes)
            doc = Document.model_json_schema(ref_template="#/components/schemas/{model}")
            components = schema.setdefault("components", {}).setdefault("schemas", {})
            for name, definition in doc.pop("$defs", {}).items():
                components.setdefault(name, definition)
            components["Document"] = doc
            _one_error_shape(schema)
            app.openapi_schema = schema
        return app.openapi_schema

    # FastAPI's documented way to extend the schema (typeshed-style stubs call it a method)
    app.openapi = openapi  # type: ignore[method-assign]


def _offline_docs(app: FastAPI) -> None:
    """Swagger UI at /docs with its assets from the ``swagger-ui-bundle-v2`` package (FastAPI's
    default page loads them from a CDN, which an observing site cannot reach)."""
    import swagger_ui_bundle

    app.mount("/vendor/swagger-ui", StaticFiles(directory=swagger_ui_bundle.swagger_ui_path),
              name="swagger-ui")

    @app.get("/docs", include_in_schema=False)
    def docs() -> HTMLResponse:
        return HTMLResponse(_DOCS_HTML.replace("{title}", html.escape(f"{app.title} API")))

    @app.get("/docs/init.js", include_in_schema=False)
    def docs_init() -> Response:  # a file, not an inline script: the page's CSP allows no inline
        return Response(_DOCS_INIT.replace("{openapi_url}", json.dumps(app.openapi_url)),
                        media_type="text/javascript")


_DOCS_HTML = """<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{title}</title>
<link rel="stylesheet" href="/vendor/swagger-ui/swagger-ui.css">
<link rel="icon" href="/vendor/swagger-ui/favicon-32x32.png">
</head>
<body>
<div id="swagger-ui"></div>
<script src="/vendor/swagger-ui/swagger-ui-bundle.js"></script>
<script src="/docs/init.js"></script>
</body>
</html>
"""
_DOCS_INIT = """window.ui = SwaggerUIBundle({
  url: {openapi_url},
  dom_id: "#swagger-ui",
  layout: "BaseLayout",
  deepLinking: true,
  showExtensions: true,
  showCommonExtensions: true,
  validatorUrl: null,
  presets: [SwaggerUIBundle.presets.apis, SwaggerUIBundle.SwaggerUIStandalonePreset],
});
"""


log = logging.getLogger("starcal")


def _warm_history(database: Database) -> None:
    from ..db.history import warm_cache

    t0 = time.perf_counter()
    try:
        n = warm_cache(database)
    except Exception as exc:  # a cold cache is only slower: never stop the server for it
        log.warning("history cache not warmed: %s", exc)
        return
    log.info("history cache warmed: %d sessions in %.2f s", n, time.perf_counter() - t0)


@asynccontextmanager
async def _lifespan(app: FastAPI) -> AsyncIterator[None]:
    if app.state.settings.warm_history_on_start:
        threading.Thread(target=_warm_history, args=(app.state.database,), name="starcal-warm",
                         daemon=True).start()
    yield


def create_app(settings: Settings | None = None, database: Database | None = None) -> FastAPI:
    """The app for ``settings`` (default: the environment). The database must be migrated
    (``starcal serve`` does it; :func:`starcal.db.bootstrap.bootstrap` in tests)."""
    settings = settings or get_settings()
    app = FastAPI(
        title="StarCal",
        version=__version__,
        description="Calibrate survey and tracking instruments against the stars. "
        "Sign in with POST /api/v1/auth/token (bearer JWT) or send a station key as X-API-Key. "
        "Errors answer {\"detail\": [{\"field\", \"message\", \"code\", \"params\"}]} (codes: docs/api.md).",
        openapi_url="/openapi.json",
        docs_url=None,  # served below from local files: no CDN at an offline site
        redoc_url=None,
        lifespan=_lifespan,
    )
    app.state.settings = settings
    app.state.database = database or Database(settings.effective_database_url)
    app.state.secret_key = secret_key(settings)
    app.state.sign_in = SignIn(settings)
    errors.install(app)
    app.add_middleware(Compress)  # gzip for every answer of 1 kB or more but the credentials' (BREACH)
    app.add_middleware(BodyLimit, max_bytes=settings.max_body_bytes)
    app.add_middleware(SecurityHeaders)
    app.add_middleware(RequestId)  # outermost: every answer, and every log line, has an id
    for name in ROUTERS:
        module = importlib.import_module(f"{__package__}.routes.{name}")
        harden_router(module.router)
        app.include_router(module.router)

    @app.get("/healthz", include_in_schema=False)
    def healthz() -> JSONResponse:
        return JSONResponse({"status": "ok"})

    _offline_docs(app)
    js = plotly_js()
    if js is not None:
        vendor_js.precompress(js)

        @app.get("/vendor/plotly.min.js", include_in_schema=False)
        def plotly_bundle(request: Request) -> Response:
            return vendor_js.js_response(js, request)

    _document_schemas(app)
    front = frontend_dir(settings)
    if front.is_dir():
        vendor_js.add_routes(app, front)  # frontend/vendor/*.js gzip-compressed (plotly-basic.min.js)
        app.mount("/", StaticFiles(directory=front, html=True), name="frontend")
    return app
