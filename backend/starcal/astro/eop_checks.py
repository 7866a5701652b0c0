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
            raise _refuse(line_no, f"the {self.what} flag is {flag.strip() or 'blank'!r}: it must be "
                                   "'I' (measured) or 'P' (predicted)")
        if flag == "P" and self.predicted_since is None:
            self.predicted_since = line_no
        if flag == "I" and self.predicted_since is not None:
            raise _refuse(line_no, f"a measured {self.what} value follows predicted ones (from line "
                                   f"{self.predicted_since}): predictions come last")
        return flag == "I"


def _refuse(line_no: int, message: str, field: str = "content") -> InputError:
    return InputError(f"line {line_no}: {message}; the file is not used", field)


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
            raise InputError(f"line {line_no}: not a finals2000A row (MJD in columns 8-15, x 19-27, "
                             f"y 38-46, UT1-UTC 59-68); the file is not used", field) from None
        if mjd is None or math.isnan(mjd):
            raise _refuse(line_no, "no MJD in columns 8-15", field)
        if prev is not None and mjd <= prev:
            raise _refuse(line_no, f"MJD {mjd:.2f} does not follow {prev:.2f}: the dates must increase",
                          field)
        if prev is not None and mjd - prev > MAX_GAP_DAYS:
            raise _refuse(line_no, f"{mjd - prev:.0f} days between MJD {prev:.2f} and {mjd:.2f} "
                                   f"(at most {MAX_GAP_DAYS:.0f})", field)
        prev = mjd
        first = mjd if first is None else first
        n += 1
        has_values = any(v is not None for v in (xp, yp, dut1))
        if not has_values:
            values_ended_at = values_ended_at or line_no
            continue
        if values_ended_at is not None:
            raise _refuse(line_no, f"values again after rows without any (from line {values_ended_at})",
                          field)
        if xp is not None or yp is not None:
            pm_flags.check(line[16:17], line_no)
            for name, v in (("x", xp), ("y", yp)):
                if v is None or not abs(v) < MAX_POLE_ARCSEC:
                    raise _refuse(line_no, f"polar motion {name} = {v} arcsec: |{name}| must be under "
                                           f"{MAX_POLE_ARCSEC:g} arcsec", field)
        if dut1 is not None:
            if ut_flags.check(line[57:58], line_no):
                last_measured = mjd
            if not abs(dut1) < MAX_DUT1_S:
                raise _refuse(line_no, f"UT1-UTC = {dut1} s: |UT1-UTC| is always under "
                                       f"{MAX_DUT1_S:g} s", field)
        for name, v, limit, unit in (("Bulletin B x", xp_b, MAX_POLE_ARCSEC, "arcsec"),
                                     ("Bulletin B y", yp_b, MAX_POLE_ARCSEC, "arcsec"),
                                     ("Bulletin B UT1-UTC", dut1_b, MAX_DUT1_S, "s")):
            if v is not None and not abs(v) < limit:
                raise _refuse(line_no, f"{name} = {v} {unit}: it must be under {limit:g} {unit} in "
                                       "magnitude", field)
    if first is None or prev is None:
        raise InputError("the file holds no finals2000A rows; the file is not used", field)
    return EopFileSummary(n, first, prev, last_measured)
