"""TPOINT ALTAZ file reader: the MMT run, azimuth conventions, bad files named by line."""

from __future__ import annotations

import numpy as np
import pytest
from starcal.errors import InputError
from starcal.reductions.tpoint_file import read_tpoint

HEADER = """! a test run
Test caption
: ALTAZ
+31 41 19.6 2021 8 21 13.0 741 2608.0 0.75
"""


@pytest.fixture(scope="module")
def mmt_text(data_dir) -> str:
    return (data_dir / "pytelpoint" / "k_and_e.dat").read_text()


def test_reads_the_mmt_run(mmt_text):
    run = read_tpoint(mmt_text)
    assert run.n == 80
    assert run.caption == "MMT Pointing Data from 08/21/2021"
    assert run.options == ["ALTAZ"]
    assert run.latitude_deg == pytest.approx(31 + 41 / 60 + 19.6 / 3600, abs=1e-12)
    assert run.date.isoformat() == "2021-08-21"
    assert (run.temperature_c, run.pressure_hpa, run.height_m, run.relative_humidity) == (13.0, 741.0,
                                                                                          2608.0, 0.75)
    # the file says "(South = 0, East=90)" on line 13: north-based = 180° − file azimuth
    assert run.azimuth_convention == "south0_east90"
    assert "line 13" in run.convention_source
    assert run.line_numbers[0] == 21 and run.line_numbers[-1] == 100
    # first record "192.3860283 77.3468410111111 -167.2778909 77.3475476"; the raw MMT log
    # (point_20210821.dat) has TAA -12.3860283 and RAA 347.2778909 for that star (north-based)
    assert np.degrees(run.observed_azimuth_rad[0]) == pytest.approx(360 - 12.3860283, abs=1e-9)
    assert np.degrees(run.raw_azimuth_rad[0]) == pytest.approx(347.2778909, abs=1e-9)
    assert np.degrees(run.observed_elevation_rad[0]) == pytest.approx(77.3468410111111, abs=1e-12)
    assert np.degrees(run.raw_elevation_rad[0]) == pytest.approx(77.3475476, abs=1e-12)


def test_mmt_raw_log_agrees_with_the_converted_file(mmt_text, data_dir):
    """Every TAA/RAA azimuth of MMT's raw log is the file's azimuth after 180° − A."""
    raw_log = (data_dir / "pytelpoint" / "point_20210821.dat").read_text().splitlines()
    taa = [float(line.split()[2]) for line in raw_log if line.startswith("TAA:")]
    raa = [float(line.split()[2]) for line in raw_log if line.startswith("RAA:")]
    run = read_tpoint(mmt_text)
    assert len(taa) == len(raa) == run.n
    d_obs = (np.degrees(run.observed_azimuth_rad) - np.mod(taa, 360) + 180) % 360 - 180
    d_raw = (np.degrees(run.raw_azimuth_rad) - np.mod(raa, 360) + 180) % 360 - 180
    assert np.abs(d_obs).max() < 1e-6 and np.abs(d_raw).max() < 1e-6


@pytest.mark.parametrize(("comment", "expected_north_deg", "convention"), [
    ("! azimuths: North = 0, East = 90", 100.0, "north0_east90"),
    ("! azimuth south=0 west=90", 280.0, "south0_west90"),
    ("! azimuths as TPOINT wants them, South = 0, East=90", 80.0, "south0_east90"),
    ("", 80.0, "south0_east90"),  # not stated: TPOINT's own
])
def test_honours_the_stated_convention(comment, expected_north_deg, convention):
    text = comment + "\n" + HEADER + "100.0 45.0 100.01 45.01\n"
    run = read_tpoint(text)
    assert run.azimuth_convention == convention
    assert np.degrees(run.observed_azimuth_rad[0]) == pytest.approx(expected_north_deg, abs=1e-12)
    if not comment:
        assert "not stated" in run.convention_source


def test_caller_override_wins_and_is_noted():
    text = "! North = 0, East = 90\n" + HEADER + "100.0 45.0 100.01 45.01\n"
    run = read_tpoint(text, azimuth_convention="south0_east90")
    assert np.degrees(run.observed_azimuth_rad[0]) == pytest.approx(80.0)
    assert any("asked for" in n for n in run.notes)


def test_end_stops_reading_and_inline_comments_and_sidereal_time():
    text = HEADER + "10 40 10.1 40.1 ! star 1\n20 50 20.1 50.1 18 05\nEND\nthis is not data\n"
    run = read_tpoint(text)
    assert run.n == 2
    assert any("sidereal" in n for n in run.notes)


def _problems(text: str) -> dict[str, str]:
    with pytest.raises(InputError) as err:
        read_tpoint(text)
    return {p.field: p.message for p in err.value.problems}


def test_bad_records_are_named_by_line_all_at_once():
    text = HEADER + "10 40 10.1 40.1\n20 50 20.1\n30 abc 30.1 60.1\n40 95 40 60\n"
    probs = _problems(text)
    assert set(probs) == {"line 6", "line 7", "line 8"}
    assert "found 3 numbers" in probs["line 6"]
    assert "non-number" in probs["line 7"]
    assert "observed elevation 95" in probs["line 8"]


def test_not_altaz_is_refused_with_advice():
    probs = _problems("caption\n+31 41 19.6 2021 8 21 13 741 2608 0.75\n10 40 10.1 40.1\n")
    (msg,) = probs.values()
    assert "ALTAZ" in msg and "equatorial" in msg


def test_bad_run_parameters_are_named():
    probs = _problems("caption\n: ALTAZ\n+31 75 19.6 2021 13 21 13 741 2608 7\n10 40 10.1 40.1\n")
    assert list(probs) == ["line 3"]
    with pytest.raises(InputError) as err:
        read_tpoint("caption\n: ALTAZ\n+31 75 19.6 2021 13 21 13 741 2608 7\n10 40 10.1 40.1\n")
    text = str(err.value)
    assert "latitude" in text and "date" in text and "humidity" in text


def test_empty_and_recordless_files():
    assert "empty file" in _problems("! only a comment\n\n")["line 1"]
    probs = _problems(HEADER)
    assert any("no observation records" in m for m in probs.values())


def test_option_after_run_parameters_is_an_error():
    probs = _problems(HEADER + ": NODA\n10 40 10.1 40.1\n")
    assert "options go between" in probs["line 5"]


def test_a_file_may_open_with_its_options():
    run = read_tpoint(": ALTAZ\n+31 41 19.6 2021 8 21 13.0 741 2608.0 0.75\n10 40 10.1 40.1\n")
    assert run.caption == "" and run.options == ["ALTAZ"] and run.n == 1


def test_sexagesimal_records():
    text = HEADER + "100 30 00  -0 30 36  100 30 36  -0 29 24\n10 0 0 45 0 0 10 0 1 45 0 2 18 5\n"
    run = read_tpoint(text, azimuth_convention="north0_east90")
    assert np.degrees(run.observed_azimuth_rad) == pytest.approx([100.5, 10.0])
    assert np.degrees(run.observed_elevation_rad[0]) == pytest.approx(-(30 + 36 / 60) / 60)
    assert np.degrees(run.raw_elevation_rad[0]) == pytest.approx(-(29 + 24 / 60) / 60)
    assert np.degrees(run.raw_azimuth_rad[1]) == pytest.approx(10 + 1 / 3600)
    probs = _problems(HEADER + "100 30 00  45 61 00  100 30 36  45 0 0\n")
    assert "minutes and seconds" in probs["line 5"]
