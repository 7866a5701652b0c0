"""The core's range checks read `starcal.ranges` (one declaration, as the API's schemas do):
the planner's site check, the TPOINT file's run parameters and `starcal observe` accept a
range's ends and refuse just beyond them, naming the range as declared."""

from __future__ import annotations

import argparse

import pytest
from starcal.astro.places import Site
from starcal.cli import observe
from starcal.errors import InputError, Problem
from starcal.planning.common import check_site
from starcal.ranges import HEIGHT_M_RANGE, LATITUDE_DEG_RANGE, LONGITUDE_DEG_RANGE
from starcal.reductions.tpoint_file import read_tpoint


def _site_problems(lat: float, lon: float, h: float) -> dict[str | None, str]:
    problems: list[Problem] = []
    check_site(Site(lat, lon, h), problems)
    return {p.field: p.message for p in problems}


def test_the_planner_checks_the_site_against_the_declared_ranges():
    ends = [(r.min, r.max) for r in (LATITUDE_DEG_RANGE, LONGITUDE_DEG_RANGE, HEIGHT_M_RANGE)]
    for lat, lon, h in zip(*ends, strict=True):
        assert _site_problems(lat, lon, h) == {}
    too_far = {"site.height_m": "must be within [-500, 9000] m"}
    assert _site_problems(0.0, 0.0, HEIGHT_M_RANGE.max + 0.5) == too_far
    assert _site_problems(0.0, 0.0, HEIGHT_M_RANGE.min - 0.5) == too_far
    assert _site_problems(LATITUDE_DEG_RANGE.max + 0.5, LONGITUDE_DEG_RANGE.min - 0.5, 0.0) == {
        "site.latitude_deg": "must be a number within [-90, 90] degrees",
        "site.longitude_deg": "must be a number within [-180, 360] degrees"}
    assert set(_site_problems(float("nan"), 0.0, float("nan"))) == {"site.latitude_deg", "site.height_m"}


def _tpoint(height_m: float) -> str:
    return f"caption\n: ALTAZ\n+31 41 19.6 2021 8 21 13 741 {height_m:g} 0.75\n10 40 10.1 40.1\n"


def test_a_tpoint_file_height_is_checked_against_the_declared_range():
    assert read_tpoint(_tpoint(HEIGHT_M_RANGE.max)) is not None
    with pytest.raises(InputError) as err:
        read_tpoint(_tpoint(HEIGHT_M_RANGE.max + 0.5))
    assert "height 9000.5 m is out of range (-500..9000)" in str(err.value)


def test_starcal_observe_refuses_a_height_beyond_the_declared_range(capsys):
    parser = argparse.ArgumentParser(prog="starcal")
    observe.register(parser.add_subparsers())
    base = ["observe", "--target", "Polaris", "--utc", "2024-03-01T21:00:00Z", "--lat", "40", "--lon", "116"]
    assert parser.parse_args([*base, "--height", f"{HEIGHT_M_RANGE.max:g}"]).height == HEIGHT_M_RANGE.max
    with pytest.raises(SystemExit) as exit_:
        parser.parse_args([*base, "--height", f"{HEIGHT_M_RANGE.max + 0.5:g}"])
    assert exit_.value.code == 2
    assert "9000.5 m is outside -500..9000 m" in capsys.readouterr().err
