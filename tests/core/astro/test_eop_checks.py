"""Plausibility of IERS finals2000A texts: each implausible line is refused by number."""

from __future__ import annotations

from pathlib import Path

import pytest
from astropy.utils import iers
from starcal.astro.eop_checks import check_finals
from starcal.errors import InputError

LINES = Path(iers.IERS_A_FILE).read_text().splitlines()
#: from 2024 on: measured rows, the predictions, then the empty tail
START = next(i for i, ln in enumerate(LINES) if ln[:2] == "24")
PIECE = LINES[START:]


def with_line(k: int, line: str, lines=PIECE) -> str:
    return "\n".join(lines[:k] + [line] + lines[k + 1:])


def put(line: str, start: int, end: int, value: str) -> str:
    return line[:start] + value.rjust(end - start) + line[end:]


def refused(text: str) -> str:
    with pytest.raises(InputError) as exc:
        check_finals(text)
    assert exc.value.problems[0].field == "content"
    return exc.value.problems[0].message


def test_the_bundled_table_is_plausible():
    summary = check_finals("\n".join(LINES))
    assert summary.n_rows == len(LINES)
    assert summary.mjd_first < summary.last_measured_mjd < summary.mjd_last
    piece = check_finals("\n".join(PIECE))
    assert piece.n_rows == len(PIECE)


def test_implausible_values_are_refused_with_the_line_number():
    k = 10
    line = PIECE[k]
    assert refused(with_line(k, put(line, 58, 68, "5.0000000"))).startswith(f"line {k + 1}: UT1-UTC = 5.0")
    assert refused(with_line(k, put(line, 58, 68, "-0.9000000"))).startswith(f"line {k + 1}: UT1-UTC")
    assert "|x|" in refused(with_line(k, put(line, 18, 27, "1.500000")))
    assert "|y|" in refused(with_line(k, put(line, 37, 46, "-1.000000")))
    assert "Bulletin B UT1-UTC = 5.0" in refused(with_line(k, put(line, 154, 165, "5.0000000")))
    assert "Bulletin B x" in refused(with_line(k, put(line, 134, 144, "2.000000")))
    assert "flag" in refused(with_line(k, line[:57] + "X" + line[58:]))
    assert refused(with_line(k, "this is no IERS row at all, but long enough to reach column 70 ......."))\
        .startswith(f"line {k + 1}: ")


def test_dates_must_increase_without_gaps():
    swapped = PIECE[:5] + [PIECE[6], PIECE[5]] + PIECE[7:]
    assert refused("\n".join(swapped)).startswith("line 7: MJD")
    gap = PIECE[:5] + PIECE[12:]
    assert refused("\n".join(gap)).startswith("line 6: 8 days between MJD")
    assert check_finals("\n".join(PIECE[:5] + PIECE[11:])).n_rows == len(PIECE) - 6  # 7 days: allowed


def test_predictions_come_last():
    first_p = next(i for i, ln in enumerate(PIECE) if ln[57] == "P")
    back = PIECE[first_p + 1][:57] + "I" + PIECE[first_p + 1][58:]
    back = back[:16] + "I" + back[17:]
    msg = refused(with_line(first_p + 1, back))
    assert msg.startswith(f"line {first_p + 2}:") and "predicted" in msg


def test_values_after_the_empty_tail_are_refused():
    first_blank = next(i for i, ln in enumerate(PIECE) if not ln[18:68].strip())
    tail = PIECE[:first_blank + 2] + [put(PIECE[first_blank + 2], 58, 68, "0.1000000")[:57] + "P"
                                      + put(PIECE[first_blank + 2], 58, 68, "0.1000000")[58:]]
    assert "rows without any" in refused("\n".join(tail))
