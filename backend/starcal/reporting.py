"""Pure helpers behind the supervisor review: control-chart limits, calibration validity, changes.

No I/O and no database: the history router feeds plain numbers in and serialises what comes out.

- Mean ± 2σ / ± 3σ of a series (σ the sample standard deviation, n − 1): shown beside the
  history as a description; the verdicts use the robust limits of :mod:`starcal.standards.control`.
- Personal-equation change band (GJB 149A / GB/T 17943 via the seed's §3): two adjacent
  calibrations of one observer with one instrument may differ by at most 0.06 s (grade 1) or
  0.08 s (grade 2), and may be at most 12 months apart. The limits come from the rule set
  (:mod:`starcal.standards`), never from this module. Months are calendar months by UTC date
  (:mod:`starcal.standards.months`): a calibration of 2025-06-01 lapses on 2026-06-01.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from datetime import datetime, timedelta

from .standards.months import add_months, months_between

#: Days before expiry at which a calibration is flagged "expiring".
DEFAULT_WARN_DAYS = 30


@dataclass(frozen=True)
class ControlLimits:
    """Centre line and ±2σ / ±3σ limits of a series of individual values."""

    n: int
    mean: float | None
    sigma: float | None
    lower_2sigma: float | None
    upper_2sigma: float | None
    lower_3sigma: float | None
    upper_3sigma: float | None

    def to_dict(self) -> dict:
        return dict(self.__dict__)


def control_limits(values: Iterable[float]) -> ControlLimits:
    """mean ± 2σ and ± 3σ with σ the sample SD (n − 1); σ is None below two finite values."""
    xs = [float(v) for v in values if v is not None and math.isfinite(float(v))]
    n = len(xs)
    if n == 0:
        return ControlLimits(0, None, None, None, None, None, None)
    mean = math.fsum(xs) / n
    if n < 2:
        return ControlLimits(1, mean, None, None, None, None, None)
    sigma = math.sqrt(math.fsum((x - mean) ** 2 for x in xs) / (n - 1))
    return ControlLimits(n, mean, sigma, mean - 2 * sigma, mean + 2 * sigma,
                         mean - 3 * sigma, mean + 3 * sigma)


@dataclass(frozen=True)
class Validity:
    """How long a personal-equation calibration stays valid, as seen at ``now``."""

    calibrated_at: datetime
    expires_at: datetime
    days_left: float
    status: str  # "valid" | "expiring" | "expired"
    warning: str | None

    def to_dict(self) -> dict:
        d = dict(self.__dict__)
        d["calibrated_at"] = self.calibrated_at.isoformat()
        d["expires_at"] = self.expires_at.isoformat()
        return d


def validity(calibrated_at: datetime, now: datetime, validity_months: float,
             warn_days: int = DEFAULT_WARN_DAYS) -> Validity:
    """A calibration lapses ``validity_months`` after it was made; warn ``warn_days`` before."""
    expires = add_months(calibrated_at, validity_months)
    days_left = (expires - now) / timedelta(days=1)
    if days_left < 0:
        status = "expired"
        warning = f"expired {-days_left:.0f} days ago ({expires.date().isoformat()}): recalibrate"
    elif days_left <= warn_days:
        status = "expiring"
        warning = f"expires in {days_left:.0f} days ({expires.date().isoformat()})"
    else:
        status, warning = "valid", None
    return Validity(calibrated_at, expires, days_left, status, warning)


@dataclass(frozen=True)
class Change:
    """The change between two adjacent calibrations against the grade's band."""

    before_s: float
    after_s: float
    change_s: float
    limit_s: float
    mean_s: float
    months_apart: float
    max_months: int
    passed_change: bool
    passed_interval: bool

    @property
    def passed(self) -> bool:
        return self.passed_change and self.passed_interval

    def to_dict(self) -> dict:
        d = dict(self.__dict__)
        d["passed"] = self.passed
        return d


def change(before_s: float, after_s: float, before_at: datetime, after_at: datetime,
           limit_s: float, max_months: int) -> Change:
    """|dλ2 − dλ1| ≤ limit and ≤ max_months apart; the campaign uses (dλ1 + dλ2)/2 (seed eq. 3)."""
    months = months_between(before_at, after_at)
    delta = after_s - before_s
    return Change(before_s, after_s, delta, limit_s, (before_s + after_s) / 2, months, max_months,
                  abs(delta) <= limit_s, months <= max_months)


def adjacent_changes(series: Sequence[tuple[datetime, float]], limit_s: float,
                     max_months: int) -> list[Change]:
    """Changes between each pair of adjacent calibrations of a (time, dλ) series sorted by time."""
    pts = sorted(series, key=lambda p: p[0])
    return [change(a[1], b[1], a[0], b[0], limit_s, max_months) for a, b in zip(pts, pts[1:], strict=False)]
