"""Star catalogs: the default one, storing an imported one (one bulk insert), reading one back
for reductions, and searching stars."""

from __future__ import annotations

import contextlib
import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from sqlalchemy import func, or_, select
from sqlalchemy.orm import Session

from . import models as m
from .audit import Actor, audit
from .base import table_of, utcnow

if TYPE_CHECKING:
    from ..astro.catalog import Catalog

DEFAULT_CATALOG_NAME = "hipparcos2"
#: the ``source_format`` of the built-in Hipparcos-2 catalog (loaded at first start; imports are
#: ``csv`` or ``os-bsc``): reductions use the bundled copy for it, it is never deleted
BUILTIN_FORMAT = "hipparcos2"


def default_catalog_row(db: Session) -> m.StarCatalog | None:
    """The catalog new sessions get when they name none (``is_default``: at most one row)."""
    return db.scalar(select(m.StarCatalog).where(m.StarCatalog.is_default.is_(True))
                     .order_by(m.StarCatalog.id).limit(1))


def is_builtin(row: m.StarCatalog) -> bool:
    return row.source_format == BUILTIN_FORMAT


def builtin_catalog_row(db: Session) -> m.StarCatalog | None:
    return db.scalar(select(m.StarCatalog).where(m.StarCatalog.source_format == BUILTIN_FORMAT)
                     .order_by(m.StarCatalog.id).limit(1))


def make_default(db: Session, actor: Actor | None, row: m.StarCatalog) -> None:
    """Make ``row`` the one default catalog: every catalog row is locked first (in id order,
    ``SELECT … FOR UPDATE`` on PostgreSQL; SQLite's ``BEGIN IMMEDIATE`` already serialises
    writers), so two concurrent switches leave exactly one default; each change is audited."""
    from .audit import update

    locked = (select(m.StarCatalog).order_by(m.StarCatalog.id).with_for_update()
              .execution_options(populate_existing=True))  # the values as they are once locked
    for other in db.scalars(locked).all():
        want = other.id == row.id
        if other.is_default != want:
            update(db, actor, other, {"is_default": want})


def store_catalog(db: Session, actor: Actor | None, cat: Catalog, name: str, source_format: str,
                  is_default: bool = False, description: str | None = None) -> m.StarCatalog:
    """Insert a :class:`starcal.astro.catalog.Catalog` and its stars (one bulk insert)."""
    row = m.StarCatalog(name=name, description=description or cat.description,
                        source_format=source_format, is_default=is_default, n_stars=len(cat),
                        created_at=utcnow())
    db.add(row)
    db.flush()
    ra = np.degrees(cat.ra_rad)
    dec = np.degrees(cat.dec_rad)

    def f(x) -> float | None:
        x = float(x)
        return x if math.isfinite(x) else None

    stars = [
        {"catalog_id": row.id, "hip": int(cat.hip[i]), "name": str(cat.label[i] or "")[:100],
         "ra_deg": float(ra[i]), "dec_deg": float(dec[i]),
         "pmra_cosdec_masyr": float(cat.pmra_cosdec_masyr[i]), "pmdec_masyr": float(cat.pmdec_masyr[i]),
         "parallax_mas": float(cat.parallax_mas[i]), "rv_kms": float(cat.rv_kms[i]),
         "mag": f(cat.mag[i]), "epoch_jd_tt": float(cat.epoch_jd_tt[i])}
        for i in range(len(cat))
    ]
    for start in range(0, len(stars), 5000):
        db.execute(table_of(m.Star).insert(), stars[start:start + 5000])
    audit(db, actor, "create", row)
    return row


def ensure_default_catalog(db: Session, max_mag: float) -> m.StarCatalog:
    """Load the built-in Hipparcos-2 catalog into the database once (first start); it is the
    default unless another catalog is."""
    row = builtin_catalog_row(db)
    if row is not None:
        return row
    from ..astro.stars import default_catalog

    return store_catalog(db, None, default_catalog(max_mag), DEFAULT_CATALOG_NAME, BUILTIN_FORMAT,
                         is_default=default_catalog_row(db) is None)


def catalog_from_db(db: Session, catalog_id: int) -> Catalog:
    """The stored catalog (id of a stored one) as a :class:`starcal.astro.catalog.Catalog`
    (for reductions)."""
    from ..astro.catalog import Catalog

    cat = db.get_one(m.StarCatalog, catalog_id)
    rows = db.execute(select(
        m.Star.hip, m.Star.ra_deg, m.Star.dec_deg, m.Star.pmra_cosdec_masyr, m.Star.pmdec_masyr,
        m.Star.parallax_mas, m.Star.rv_kms, m.Star.mag, m.Star.epoch_jd_tt, m.Star.name,
    ).where(m.Star.catalog_id == catalog_id).order_by(m.Star.id)).all()
    cols = list(zip(*rows, strict=True)) if rows else [()] * 10

    def arr(i: int, dtype=float) -> np.ndarray:
        return np.array([np.nan if v is None else v for v in cols[i]], dtype=dtype)

    return Catalog(
        name=cat.name, hip=arr(0, np.int64), ra_rad=np.radians(arr(1)), dec_rad=np.radians(arr(2)),
        pmra_cosdec_masyr=arr(3), pmdec_masyr=arr(4), parallax_mas=arr(5), rv_kms=arr(6),
        mag=arr(7), epoch_jd_tt=arr(8), label=np.array(cols[9], dtype=object),
        description=cat.description,
    )


def search_stars(db: Session, catalog_id: int, *, q: str | None = None, hip: int | None = None,
                 ra_min_deg: float | None = None, ra_max_deg: float | None = None,
                 dec_min_deg: float | None = None, dec_max_deg: float | None = None,
                 mag_max: float | None = None, limit: int = 50, offset: int = 0) -> Sequence[m.Star]:
    """Stars by name (substring, or any name the names table resolves), HIP or sky box.

    ``ra_min_deg > ra_max_deg`` is a box across 0h.
    """
    st = m.Star
    query = select(st).where(st.catalog_id == catalog_id)
    if hip is not None:
        query = query.where(st.hip == hip)
    if q:
        conds = [func.lower(st.name).contains(q.lower(), autoescape=True)]
        from ..astro.names import resolve_hip
        from ..errors import InputError

        with contextlib.suppress(InputError):
            conds.append(st.hip == resolve_hip(q, "q"))
        query = query.where(or_(*conds))
    if ra_min_deg is not None and ra_max_deg is not None and ra_min_deg > ra_max_deg:
        query = query.where(or_(st.ra_deg >= ra_min_deg, st.ra_deg <= ra_max_deg))
    else:
        if ra_min_deg is not None:
            query = query.where(st.ra_deg >= ra_min_deg)
        if ra_max_deg is not None:
            query = query.where(st.ra_deg <= ra_max_deg)
    if dec_min_deg is not None:
        query = query.where(st.dec_deg >= dec_min_deg)
    if dec_max_deg is not None:
        query = query.where(st.dec_deg <= dec_max_deg)
    if mag_max is not None:
        query = query.where(st.mag <= mag_max)
    query = query.order_by(st.mag.is_(None), st.mag, st.id).limit(limit).offset(offset)
    return db.scalars(query).all()



def get_catalog(db: Session, catalog_id: int) -> m.StarCatalog | None:
    return db.get(m.StarCatalog, catalog_id)


def list_catalogs(db: Session) -> Sequence[m.StarCatalog]:
    return db.scalars(select(m.StarCatalog).order_by(m.StarCatalog.id)).all()


def catalog_names(db: Session) -> list[str]:
    return list(db.scalars(select(m.StarCatalog.name)))
