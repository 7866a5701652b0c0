"""First start: migrate, load the default catalog once, create the ``admin`` account."""

from __future__ import annotations

from dataclasses import dataclass

from . import catalogs, users
from . import models as m
from .migrate import upgrade
from .security import generate_password
from .session import Database


@dataclass
class BootstrapResult:
    catalog_id: int
    catalog_loaded: bool
    admin_created: bool
    generated_password: str | None  # shown once when no STARCAL_ADMIN_PASSWORD was given


def bootstrap(db: Database, *, admin_password: str | None, catalog_max_mag: float,
              migrate: bool = True) -> BootstrapResult:
    """Idempotent: a second start changes nothing."""
    if migrate:
        upgrade(db.url)
    with db.session() as s:
        cat = catalogs.default_catalog_row(s)
        loaded = cat is None
        if cat is None:
            cat = catalogs.ensure_default_catalog(s, catalog_max_mag)
        generated = None
        created = False
        if users.get_user_by_name(s, "admin") is None:
            password = admin_password or generate_password()
            generated = None if admin_password else password
            users.create_user(s, None, "admin", password, "admin", full_name="Administrator")
            created = True
        s.flush()
        return BootstrapResult(cat.id, loaded, created, generated)


__all__ = ["BootstrapResult", "bootstrap", "m"]
