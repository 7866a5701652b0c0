"""``starcal serve``: migrate, load the default catalog once, create ``admin``, serve API + frontend.

Logging is configured first (:mod:`starcal.logs`: STARCAL_LOG_FORMAT, STARCAL_LOG_LEVEL) and
the start-up facts — version, database, catalog, Earth-orientation source — are logged at
info. A port already in use is refused with exit status 2 before anything else happens.

The database is SQLite in STARCAL_DATA_DIR by default, or STARCAL_DATABASE_URL. On first
start the ``admin`` account gets STARCAL_ADMIN_PASSWORD, or a generated password that is
printed once.
"""

from __future__ import annotations

import argparse
import errno
import logging
import socket

from ..errors import InputError

log = logging.getLogger("starcal.serve")


def _port(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a port number") from None
    if not 1 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"{value} is outside 1..65535")
    return value


def _workers(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{value}: at least 1 worker")
    return value


def check_port_free(host: str, port: int) -> None:
    """Refuse (exit 2, naming --port) a port another program already listens on."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    with socket.socket(family, socket.SOCK_STREAM) as s:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # as uvicorn: TIME_WAIT is fine
        try:
            s.bind((host, port))
        except OSError as exc:
            if exc.errno == errno.EADDRINUSE:
                raise InputError.of("serve.port_in_use", "--port", port=port, host=host) from None
            raise InputError.of("serve.listen",
                                "--host",
                                host=host,
                                port=port,
                                detail=exc.strerror) from None


def register(sub) -> None:
    p = sub.add_parser("serve", help="run the StarCal server (API, docs and the tablet app)")
    p.add_argument("--host", default=None, help="interface to listen on (default STARCAL_HOST, 127.0.0.1)")
    p.add_argument("--port", type=_port, default=None, help="port (default STARCAL_PORT, 8000)")
    p.add_argument("--workers", type=_workers, default=1,
                   help="worker processes (default 1; more suit PostgreSQL, SQLite has one writer)")
    p.add_argument("--migrate-only", action="store_true",
                   help="apply migrations, load the catalog, create admin, then exit")
    p.add_argument("--no-migrate", action="store_true",
                   help="do not apply migrations (another process did: e.g. docker compose's "
                        "one-shot `migrate` service, before several app replicas start)")
    p.set_defaults(func=run)


def proxy_options(settings) -> dict:
    """uvicorn's proxy options: X-Forwarded-* are read only from the proxies named in
    STARCAL_FORWARDED_ALLOW_IPS (default none: the client address is the peer's)."""
    trusted = settings.forwarded_allow_ips.strip()
    if not trusted:
        return {"proxy_headers": False}
    return {"proxy_headers": True, "forwarded_allow_ips": trusted}


def log_startup_facts(settings, database) -> None:
    """Version, database, catalog and Earth-orientation source, at info, once per start."""
    from astropy.time import Time

    from .. import __version__
    from ..astro import eop
    from ..astro.stars import default_catalog

    log.info("starcal %s starting", __version__)
    log.info("database: %s", database.engine.url.render_as_string(hide_password=True))
    catalog = default_catalog(settings.catalog_max_mag)
    log.info("catalog: %s (%d stars)", catalog.description, len(catalog))
    now = eop.earth_orientation(Time.now(), None, settings.eop_dir)
    state = "predicted" if bool(now.predicted) else "measured"
    log.info("Earth orientation: %s (now %s)", "; ".join(now.sources), state)


def app_factory():
    """The app of each worker process (``--workers N``): logging configured there too."""
    from ..api.app import create_app
    from ..config import get_settings
    from ..logs import configure_logging

    settings = get_settings()
    configure_logging(settings.log_format, settings.log_level)
    return frozen(create_app(settings))


def frozen(app):
    """``app``, after ``gc.freeze()``: what start-up built (modules, the app) lives as long as
    the process, and left in the collector's oldest generation it is walked by every full
    collection, ~150 ms each, several per 10,000-frame batch (docs/station_software.md)."""
    import gc

    gc.freeze()
    return app


def run(args: argparse.Namespace) -> int:
    from ..config import get_settings
    from ..db.bootstrap import bootstrap
    from ..db.session import Database
    from ..logs import configure_logging

    settings = get_settings()
    configure_logging(settings.log_format, settings.log_level)
    host = args.host or settings.host
    port = args.port or settings.port
    if not args.migrate_only:
        check_port_free(host, port)
    settings.data_dir.mkdir(parents=True, exist_ok=True)
    database = Database(settings.effective_database_url)
    if args.no_migrate and args.migrate_only:
        raise InputError.of("serve.migrate_flags", "--no-migrate")
    result = bootstrap(database, admin_password=settings.admin_password,
                       catalog_max_mag=settings.catalog_max_mag, migrate=not args.no_migrate)
    if result.catalog_loaded:
        print(f"starcal: loaded the default catalog (Hipparcos-2, Hp <= {settings.catalog_max_mag:g})",
              flush=True)
    if result.generated_password:
        print("starcal: created user 'admin' with the generated password (shown only now):")
        print(f"    {result.generated_password}", flush=True)
    elif result.admin_created:
        print("starcal: created user 'admin' with STARCAL_ADMIN_PASSWORD", flush=True)
    log_startup_facts(settings, database)
    database.dispose()
    if args.migrate_only:
        from ..api.security import secret_key

        secret_key(settings)  # made now, once, when not in STARCAL_SECRET_KEY: replicas then share it
        return 0

    import uvicorn

    from ..api.app import create_app

    url_db = database.engine.url.render_as_string(hide_password=True)
    print(f"starcal: serving http://{host}:{port}/ (API docs at /docs) on {url_db}", flush=True)
    # log_config=None: uvicorn's records go through StarCal's handler (text or JSON, request id)
    common = {"host": host, "port": port, "log_level": settings.log_level.strip().lower(),
              "log_config": None, **proxy_options(settings)}
    if args.workers > 1:  # each worker builds the app from the same environment
        uvicorn.run("starcal.cli.serve:app_factory", factory=True, workers=args.workers, **common)
    else:
        uvicorn.run(frozen(create_app(settings)), **common)
    return 0
