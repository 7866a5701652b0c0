"""The registers: sites, base points, instruments and campaigns, and a row by id of any table."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, TypeVar

from sqlalchemy import select
from sqlalchemy.orm import Session

from . import models as m

T = TypeVar("T")


def get_row(db: Session, model: type[T], ident: Any) -> T | None:
    """The row of ``model`` with primary key ``ident``, None when there is none."""
    return db.get(model, ident)


def list_rows(db: Session, model: type[T]) -> Sequence[T]:
    """Every row of a register table, by id."""
    return db.scalars(select(model).order_by(model.id)).all()


def names_with_ids(db: Session, model: type) -> list[tuple[int, str]]:
    """``(id, name)`` of every row of a named register (sites, base points, catalogs, campaigns)."""
    return [tuple(r) for r in db.execute(select(model.id, model.name))]


def campaign_by_name(db: Session, name: str) -> m.Campaign | None:
    return db.scalar(select(m.Campaign).where(m.Campaign.name == name))


def instrument_by_serial(db: Session, serial: str) -> m.Instrument | None:
    return db.scalar(select(m.Instrument).where(m.Instrument.serial == serial))
