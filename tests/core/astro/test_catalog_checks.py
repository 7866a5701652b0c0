"""Catalog imports refuse implausible astrometry, naming the row and the column."""

from __future__ import annotations

import pytest
from starcal.astro.catalog import read_csv
from starcal.errors import InputError

HEADER = "hip,name,ra_deg,dec_deg,pmra_cosdec_masyr,pmdec_masyr,parallax_mas,rv_kms,mag,epoch_jd_tt\n"
GOOD = "91262,Vega,279.23,38.78,200.9,287.5,130.2,-13.5,0.03,2448349.0625\n"


def problems(row: str) -> list[tuple[str, str]]:
    with pytest.raises(InputError) as exc:
        read_csv(HEADER + GOOD + row)
    return [(p.field, p.message) for p in exc.value.problems]


def test_plausible_extremes_are_kept():
    cat = read_csv(HEADER + GOOD + "0,Edge,10,10,7000,7000,799,-999,5,2451545.0\n"
                   "0,Old,10,10,0,0,-1,0,5,2396758.0\n"  # 1850.0
                   # Barnard's star (Hipparcos-2): the fastest known proper motion, 10.4"/yr
                   "87937,Barnard,269.4520,4.6934,-801.55,10362.54,548.31,-110.6,9.5,2448349.0625\n")
    assert len(cat) == 4


@pytest.mark.parametrize(("row", "field", "words"), [
    ("0,Fast,10,10,9000,7000,10,0,5,2451545\n", "row 3.pmra_cosdec_masyr", "11\"/yr"),
    ("0,Near,10,10,0,0,801,0,5,2451545\n", "row 3.parallax_mas", "parallax 801 mas"),
    ("0,Neg,10,10,0,0,-1.5,0,5,2451545\n", "row 3.parallax_mas", "-1 ... 800"),
    ("0,Quick,10,10,0,0,1,1500,5,2451545\n", "row 3.rv_kms", "1,000 km/s"),
    ("0,Year,10,10,0,0,1,0,5,1991.25\n", "row 3.epoch_jd_tt", "TT Julian date"),
    ("0,Late,10,10,0,0,1,0,5,2507000\n", "row 3.epoch_jd_tt", "1850-2150"),
])
def test_implausible_values_name_the_row(row, field, words):
    got = problems(row)
    assert len(got) == 1 and got[0][0] == field and words in got[0][1], got


def test_every_implausible_column_of_a_row_is_named():
    fields = [f for f, _ in problems("0,Bad,10,10,20000,0,900,5000,5,100\n")]
    assert fields == ["row 3.pmra_cosdec_masyr", "row 3.parallax_mas", "row 3.rv_kms", "row 3.epoch_jd_tt"]
