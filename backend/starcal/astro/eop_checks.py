"""Plausibility of an IERS finals2000A / Bulletin A text, line by line, before it is used.

The file's fixed columns (IERS readme.finals2000A): MJD in 8–15, the polar-motion flag in
17 (``I`` measured, ``P`` predicted), x in 19–27 and y in 38–46 (arcsec), the UT1−UTC flag
in 58 and UT1−UTC in 59–68 (s); Bulletin B's x, y and UT1−UTC in 135–144, 145–154 and
155–165 (astropy prefers these where given). A file is refused, naming the line, when

- a line holds no MJD, or the MJD does not increase, or it jumps more than
  :data:`MAX_GAP_DAYS` (the daily series has no gaps);
- a value lacks its flag or has a flag other than ``I`` / ``P``, or a measured value
  follows a predicted one (predictions come last);
- ``|UT1−UTC| >=`` :data:`MAX_DUT1_S` (leap seconds keep it under 0.9 s) or
  ``|x|, |y| >=`` :data:`MAX_POLE_ARCSEC`, in the Bulletin A or the Bulletin B columns.

Rows without values (the empty tail of finals2000A.all) are allowed after the last value.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import InputError

MAX_DUT1_S = 0.9
MAX_POLE_ARCSEC = 1.0
MAX_GAP_DAYS = 7.0


@dataclass(frozen=True)
class EopFileSummary:
    """What a plausible file holds."""

    n_rows: int
    mjd_first: float
    mjd_last: float
    last_measured_mjd: float | None  # of UT1−UTC


def _number(text: str) -> float | None:
    text = text.strip()
    if not text:
        return None
    value = float(text)  # ValueError: the caller names the line
    return value if math.isfinite(value) else math.nan


class _Flags:
    """Per quantity: the flag must be I or P, and no I may follow a P."""

    def __init__(self, what: str) -> None:
        self.what = what
        self.predicted_since: int | None = None

    def check(self, flag: str, line_no: int) -> bool:
        if flag not in ("I", "P"):
            raise _refuse(line_no,
                          "eop_checks.flag",
                          "content",
                          what=self.what,
                          value=flag.strip() or 'blank')
        if flag == "P" and self.predicted_since is None:
            self.predicted_since = line_no
        if flag == "I" and self.predicted_since is not None:
            raise _refuse(line_no,
                          "eop_checks.measured_after_predicted",
                          "content",
                          what=self.what,
                          predicted_since=self.predicted_since)
        return flag == "I"


def _refuse(line_no: int, code: str, field: str = "content", /, **params: object) -> InputError:
    return InputError.of(code, field, line_no=line_no, **params)


def check_finals(text: str, field: str = "content") -> EopFileSummary:
    """Check a finals2000A text; :class:`InputError` names the first implausible line."""
    pm_flags, ut_flags = _Flags("polar-motion"), _Flags("UT1-UTC")
    prev: float | None = None
    first: float | None = None
    last_measured: float | None = None
    n = 0
    values_ended_at: int | None = None
    for line_no, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        try:
            mjd = _number(line[7:15])
            xp, yp, dut1 = _number(line[18:27]), _number(line[37:46]), _number(line[58:68])
            xp_b, yp_b, dut1_b = _number(line[134:144]), _number(line[144:154]), _number(line[154:165])
        except ValueError:
            raise InputError.of("eop_checks.not_a_row", field, line_no=line_no) from None
        if mjd is None or math.isnan(mjd):
            raise _refuse(line_no, "eop_checks.no_mjd", field)
        if prev is not None and mjd <= prev:
            raise _refuse(line_no, "eop_checks.mjd_order", field, mjd=mjd, prev=prev)
        if prev is not None and mjd - prev > MAX_GAP_DAYS:
            raise _refuse(line_no,
                          "eop_checks.gap",
                          field,
                          value=mjd - prev,
                          prev=prev,
                          mjd=mjd,
                          max_gap_days=MAX_GAP_DAYS)
        prev = mjd
        first = mjd if first is None else first
        n += 1
        has_values = any(v is not None for v in (xp, yp, dut1))
        if not has_values:
            values_ended_at = values_ended_at or line_no
            continue
        if values_ended_at is not None:
            raise _refuse(line_no, "eop_checks.values_after_gap", field, values_ended_at=values_ended_at)
        if xp is not None or yp is not None:
            pm_flags.check(line[16:17], line_no)
            for name, v in (("x", xp), ("y", yp)):
                if v is None or not abs(v) < MAX_POLE_ARCSEC:
                    raise _refuse(line_no,
                                  "eop_checks.polar_motion_range",
                                  field,
                                  name=name,
                                  v=v,
                                  max_pole_arcsec=MAX_POLE_ARCSEC)
        if dut1 is not None:
            if ut_flags.check(line[57:58], line_no):
                last_measured = mjd
            if not abs(dut1) < MAX_DUT1_S:
                raise _refuse(line_no, "eop_checks.dut1_range", field, dut1=dut1, max_dut1_s=MAX_DUT1_S)
        for name, v, limit, unit in (("Bulletin B x", xp_b, MAX_POLE_ARCSEC, "arcsec"),
                                     ("Bulletin B y", yp_b, MAX_POLE_ARCSEC, "arcsec"),
                                     ("Bulletin B UT1-UTC", dut1_b, MAX_DUT1_S, "s")):
            if v is not None and not abs(v) < limit:
                raise _refuse(line_no,
                              "eop_checks.bulletin_b_range",
                              field,
                              name=name,
                              v=v,
                              unit=unit,
                              limit=limit)
    if first is None or prev is None:
        raise InputError.of("eop_checks.no_rows", field)
    return EopFileSummary(n, first, prev, last_measured)
