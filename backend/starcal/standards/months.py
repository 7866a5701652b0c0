"""Calendar months: the unit of the standards' calibration intervals ("at most 12 months").

The standards count months on the calendar, by UTC date: a personal equation calibrated on
2024-01-10 is within 12 months of one made on 2025-01-10. A date moved by whole months keeps
its day of the month, clamped to the month's end (2024-01-31 + 1 month = 2024-02-29).
"""

from __future__ import annotations

import calendar
from datetime import date, datetime
from typing import TypeVar

_When = TypeVar("_When", date, datetime)


def add_months(when: _When, months: int) -> _When:
    """``when`` moved by whole calendar months (time of day kept; the day clamped to the month's end)."""
    y, m = divmod(when.month - 1 + int(months), 12)
    year, month = when.year + y, m + 1
    return when.replace(year=year, month=month, day=min(when.day, calendar.monthrange(year, month)[1]))


def months_between(start: date | datetime, end: date | datetime) -> float:
    """Calendar months from the UTC date of ``start`` to that of ``end`` (≥ start): whole months,
    then the fraction of the next month by its days (2024-01-10 → 2025-01-10 = 12,
    → 2025-01-11 = 12 + 1/31)."""
    start, end = _date(start), _date(end)
    whole = (end.year - start.year) * 12 + (end.month - start.month)
    while whole > 0 and add_months(start, whole) > end:
        whole -= 1
    lo, hi = add_months(start, whole), add_months(start, whole + 1)
    return whole + (end - lo).days / (hi - lo).days


def _date(when: date | datetime) -> date:
    return when.date() if isinstance(when, datetime) else when
