"""measured_and_predicted: the last measured and the first predicted day of an IERS table, as
the flag columns of the file say (readme.finals2000A: polar motion flag in column 17, UT1−UTC
flag in column 58), and an IERS B table (no flags) measured throughout."""

from __future__ import annotations

from pathlib import Path

from astropy.utils import iers
from starcal.astro.eop import bundled_table, coverage_text, measured_and_predicted


def test_the_bundled_finals2000a_split_is_the_files_flag_columns():
    lines = Path(iers.IERS_A_FILE).read_text().splitlines()
    rows = [(float(line[7:15]), line[16:17], line[57:58]) for line in lines if line[57:58].strip()]
    measured = max(mjd for mjd, pm, ut1 in rows if pm == "I" and ut1 == "I")
    predicted = min(mjd for mjd, pm, ut1 in rows if "P" in (pm, ut1))
    assert measured_and_predicted(bundled_table().table) == (measured, predicted)
    assert bundled_table().description.endswith(coverage_text(measured, predicted))


def test_an_iers_b_table_is_measured_to_its_end():
    table = iers.IERS_B.open(iers.IERS_B_FILE)
    assert measured_and_predicted(table) == (float(table["MJD"][-1].value), None)
    assert coverage_text(float(table["MJD"][-1].value), None).startswith("measured until ")
