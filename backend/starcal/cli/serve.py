"""``starcal serve``: migrate, load the default catalog once, create ``admin``, serve API + frontend.

The database is SQLite in STARCAL_DATA_DIR by default, or STARCAL_DATABASE_URL. On first
start the ``admin`` account gets STARCAL_ADMIN_PASSWORD, or a generated password that is
printed once.
"""

from __future__ import annotations

import argparse


def register(sub) -> None:
    p = sub.add_parser("serve", help="run the StarCal server (API, docs and the tablet app)")
    p.add_argument("--host", default=None, help="interface to listen on (default STARCAL_HOST, 127.0.0.1)")
    p.add_argument("--port", type=int, default=None, help="port (default STARCAL_PORT, 8000)")
    p.add_argument("--workers", type=int, default=1,
                   help="worker processes (default 1; more suit PostgreSQL, SQLite has one writer)")
    p.add_argument("--migrate-only", action="store_true",
                   help="apply migrations, load the catalog, create admin, then exit")
    p.set_defaults(func=run)


def proxy_options(settings) -> dict:
    """uvicorn's proxy options: X-Forwarded-* are read only from the proxies named in
    STARCAL_FORWARDED_ALLOW_IPS (default none: the client address is the peer's)."""
    trusted = settings.forwarded_allow_ips.strip()
    if not trusted:
        return {"proxy_headers": False}
    return {"proxy_headers": True, "forwarded_allow_ips": trusted}


def run(args: argparse.Namespace) -> int:
    from ..config import get_settings
    from ..db.bootstrap import bootstrap
    from ..db.session import Database

    settings = get_settings()
    settings.data_dir.mkdir(parents=True, exist_ok=True)
    database = Database(settings.effective_database_url)
    result = bootstrap(database, admin_password=settings.admin_password,
                       catalog_max_mag=settings.catalog_max_mag)
    if result.catalog_loaded:
        print(f"starcal: loaded the default catalog (Hipparcos-2, Hp <= {settings.catalog_max_mag:g})",
              flush=True)
    if result.generated_password:
        print("starcal: created user 'admin' with the generated password (shown only now):")
        print(f"    {result.generated_password}", flush=True)
    elif result.admin_created:
        print("starcal: created user 'admin' with STARCAL_ADMIN_PASSWORD", flush=True)
    database.dispose()
    if args.migrate_only:
        return 0

    import uvicorn

    from ..api.app import create_app

    host = args.host or settings.host
    port = args.port or settings.port
    url_db = database.engine.url.render_as_string(hide_password=True)
    print(f"starcal: serving http://{host}:{port}/ (API docs at /docs) on {url_db}", flush=True)
    common = {"host": host, "port": port, "log_level": "info", **proxy_options(settings)}
    if args.workers > 1:  # each worker builds the app from the same environment
        uvicorn.run("starcal.api.app:create_app", factory=True, workers=args.workers, **common)
    else:
        uvicorn.run(create_app(settings), **common)
    return 0
