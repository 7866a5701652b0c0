"""The registers: sites, base points, instruments and campaigns, and a row by id of any table."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, TypeVar

from sqlalchemy import select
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
    return [(row_id, name) for row_id, name in db.execute(select(model.id, model.name)).tuples()]


def campaign_by_name(db: Session, name: str) -> m.Campaign | None:
    return db.scalar(select(m.Campaign).where(m.Campaign.name == name))


def instrument_by_serial(db: Session, serial: str) -> m.Instrument | None:
    return db.scalar(select(m.Instrument).where(m.Instrument.serial == serial))
