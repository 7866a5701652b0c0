"""The registers: sites, base points, instruments and campaigns, and a row by id of any table;
what refers to a register row (:data:`REFERRERS`) and deleting an unreferenced one."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, TypeVar

from sqlalchemy import delete, func, select
from sqlalchemy.orm import Session

from . import models as m

T = TypeVar("T")
#: a register table
Register = TypeVar("Register", m.Site, m.BasePoint, m.Instrument, m.Campaign)
#: a table whose rows have unique names
NamedTable = type[m.Site] | type[m.BasePoint] | type[m.StarCatalog] | type[m.Campaign]


def get_row(db: Session, model: type[T], ident: Any) -> T | None:
    """The row of ``model`` with primary key ``ident``, None when there is none."""
    return db.get(model, ident)


def existing_row(db: Session, model: type[T], ident: Any) -> T:
    """The row a foreign key points at (it exists: NoResultFound would be a broken database)."""
    return db.get_one(model, ident)


def list_rows(db: Session, model: type[Register]) -> Sequence[Register]:
    """Every row of a register table, by id."""
    return db.scalars(select(model).order_by(model.id)).all()


def names_with_ids(db: Session, model: NamedTable) -> list[tuple[int, str]]:
    """``(id, name)`` of every row of a named register (sites, base points, catalogs, campaigns)."""
    return [(row_id, name) for row_id, name in db.execute(select(model.id, model.name))]


def campaign_by_name(db: Session, name: str) -> m.Campaign | None:
    return db.scalar(select(m.Campaign).where(m.Campaign.name == name))


def instrument_by_serial(db: Session, serial: str) -> m.Instrument | None:
    return db.scalar(select(m.Instrument).where(m.Instrument.serial == serial))


#: a table whose rows a supervisor may delete while nothing refers to them
Deletable = m.Site | m.BasePoint | m.Instrument | m.Campaign | m.StarCatalog

#: every foreign key into a deletable table: table → ((referring table, its column, count name), ...)
#: (``tests/db/test_db_repo.py`` checks this against the models' foreign keys; a catalog's stars
#: are its own and go with it)
REFERRERS: dict[type, tuple[tuple[Any, Any, str], ...]] = {
    m.Site: ((m.ObservationSession, m.ObservationSession.site_id, "sessions"),
             (m.BasePoint, m.BasePoint.site_id, "base_points")),
    m.BasePoint: ((m.ObservationSession, m.ObservationSession.base_point_id, "sessions"),
                  (m.Campaign, m.Campaign.base_point_id, "campaigns")),
    m.Instrument: ((m.ObservationSession, m.ObservationSession.instrument_id, "sessions"),
                   (m.Campaign, m.Campaign.instrument_id, "campaigns"),
                   (m.PointingModel, m.PointingModel.instrument_id, "pointing_models")),
    m.Campaign: ((m.ObservationSession, m.ObservationSession.campaign_id, "sessions"),),
    m.StarCatalog: ((m.ObservationSession, m.ObservationSession.catalog_id, "sessions"),),
}


def references(db: Session, row: Deletable) -> dict[str, int]:
    """How many rows of each referring table point at ``row`` (:data:`REFERRERS`); a catalog
    also counts the reductions of the sessions that use it."""
    out = {name: int(db.scalar(select(func.count()).select_from(table).where(column == row.id)) or 0)
           for table, column, name in REFERRERS[type(row)]}
    if isinstance(row, m.StarCatalog):
        sessions = select(m.ObservationSession.id).where(m.ObservationSession.catalog_id == row.id)
        out["reductions"] = int(db.scalar(select(func.count()).select_from(m.Reduction)
                                          .where(m.Reduction.session_id.in_(sessions))) or 0)
    return out


def delete_row(db: Session, row: Deletable) -> None:
    """Delete ``row`` (a catalog with its stars); the caller has checked :func:`references`.

    Nothing is committed: the caller's one transaction holds the check, the audit entry and
    the delete (a row referred to meanwhile fails its foreign key and nothing is deleted).
    """
    if isinstance(row, m.StarCatalog):
        db.execute(delete(m.Star).where(m.Star.catalog_id == row.id))
    db.delete(row)
    db.flush()
