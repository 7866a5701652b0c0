"""The history filters (query parameters) the history and export routers share."""

from __future__ import annotations

from datetime import date, datetime
from typing import Annotated

from fastapi import Depends, Query
from pydantic import Field

from ..db.history import Filters
from ..ranges import MAX_ID
from ..schemas import Method, Status
from ..standards import control as robust

Ids = list[Annotated[int, Field(ge=1, le=MAX_ID)]] | None


def filters_dep(
    date_from: date | None = Query(None, alias="from", description="first day (UTC), inclusive"),
    date_to: date | None = Query(None, alias="to", description="last day (UTC), inclusive"),
    instrument_id: Ids = Query(None, description="one or more instruments"),
    observer_id: Ids = Query(None, description="one or more observers"),
    site_id: Ids = Query(None, description="one or more sites"),
    grade: int | None = Query(None, ge=1, le=2, description="rule-set grade of the personal-equation "
                              "results (arc-length and time-angle results have none and stay in)"),
    method: list[Method] | None = Query(None),
    status: list[Status] | None = Query(None, description="session statuses; default submitted, approved"),
    min_reference: int = Query(robust.DEFAULT_MIN_REFERENCE, ge=3, le=1000,
                               description="fewest other approved sessions that give a control verdict"),
) -> Filters:
    return Filters(date_from, date_to, instrument_id, observer_id, site_id, grade, method, status,
                   min_reference)


HistoryFilters = Annotated[Filters, Depends(filters_dep)]
Now = Annotated[datetime | None, Query(description="judge validity as of this instant (default: now)")]
WarnDays = Annotated[int, Query(ge=0, le=366)]
