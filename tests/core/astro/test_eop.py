"""Earth orientation offline: sources, predicted / out-of-range flags, overrides, user files."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from astropy.time import Time
from astropy.utils import iers
from starcal.astro import eop
from starcal.errors import InputError


def test_astropy_never_downloads():
    assert iers.conf.auto_download is False
    assert iers.conf.auto_max_age is None


def test_measured_predicted_and_out_of_range_flags():
    table = eop.bundled_table()
    lo, hi = table.mjd_range
    measured = Time(table.last_measured_mjd - 400, format="mjd", scale="utc")
    predicted = Time(table.last_measured_mjd + 30, format="mjd", scale="utc")
    beyond = Time(hi + 400, format="mjd", scale="utc")
    eo = eop.earth_orientation(Time([measured, predicted, beyond]))
    assert eo.predicted.tolist() == [False, True, True]
    assert eo.out_of_range.tolist() == [False, False, True]
    assert eo.source == "bundled"
    assert "bundled IERS finals2000A" in eo.sources[0]
    assert any("outside every Earth-orientation table" in w for w in eo.warnings)
    # past the end: the table's edge value, never a silent zero
    edge = eop.earth_orientation(Time(hi, format="mjd", scale="utc"))
    assert eo.dut1_s[2] == pytest.approx(float(edge.dut1_s), abs=1e-9)
    assert eo.dut1_s[2] != 0.0
    # the measured value is astropy's own interpolation of the table
    ref = table.table.ut1_utc(measured).to_value("s")
    assert float(eo.dut1_s[0]) == pytest.approx(float(ref), abs=1e-9)


def test_override_replaces_tables_and_clears_flags():
    utc = Time(["2031-01-01T00:00:00", "2031-01-01T01:00:00"], scale="utc")
    eo = eop.earth_orientation(utc, eop.EopOverride(0.2, 0.1, 0.3))
    assert eo.source == "override"
    assert np.all(eo.dut1_s == 0.2) and np.all(eo.xp_arcsec == 0.1) and np.all(eo.yp_arcsec == 0.3)
    assert not eo.predicted.any() and not eo.warnings
    partial = eop.earth_orientation(utc, eop.EopOverride(dut1_s=0.2))
    assert partial.source.startswith("override (dut1)")
    assert partial.out_of_range.all()  # polar motion still comes from past the table's end


def _shifted_finals(path: Path, dut1_shift_s: float) -> Path:
    """A copy of the bundled finals2000A with UT1−UTC (A and B columns) shifted."""
    out = []
    for line in Path(iers.IERS_A_FILE).read_text().splitlines():
        a = line[58:68]
        if a.strip():
            line = line[:58] + f"{float(a) + dut1_shift_s:10.7f}" + line[68:]
        b = line[154:165]
        if b.strip():
            line = line[:154] + f"{float(b) + dut1_shift_s:11.7f}" + line[165:]
        out.append(line)
    path.write_text("\n".join(out) + "\n")
    return path


def test_user_file_is_used_and_changes_the_answer(tmp_path):
    eop_dir = tmp_path / "eop"
    utc = Time("2023-06-01T20:00:00", scale="utc")
    before = eop.earth_orientation(utc, None, eop_dir)
    table = eop.install_user_file(_shifted_finals(tmp_path / "finals2000A.all", 0.1), eop_dir)
    assert "user IERS file finals2000A.all" in table.description
    after = eop.earth_orientation(utc, None, eop_dir)
    assert after.source == "user"
    assert float(after.dut1_s - before.dut1_s) == pytest.approx(0.1, abs=1e-6)


def test_bad_user_file_is_refused_and_keeps_the_installed_one(tmp_path):
    bad = tmp_path / "notes.txt"
    bad.write_text("this is not an IERS table\n")
    with pytest.raises(InputError, match="not an IERS finals2000A"):
        eop.install_user_file(bad, tmp_path / "eop")
    assert not (tmp_path / "eop" / eop.USER_FILE_NAME).exists()


def _cli(*args, env_dir: Path):
    env = {"STARCAL_DATA_DIR": str(env_dir), "PATH": "/usr/bin:/bin"}
    return subprocess.run([sys.executable, "-m", "starcal.cli", *args], capture_output=True, text=True,
                          env=env, timeout=120)


def test_cli_eop_show_and_load(tmp_path):
    r = _cli("eop", "show", "--utc", "2023-06-01T20:00:00Z", "--json", env_dir=tmp_path)
    assert r.returncode == 0, r.stderr
    shown = json.loads(r.stdout)
    assert shown["source"] == "bundled" and shown["predicted"] is False
    r = _cli("eop", "load", str(_shifted_finals(tmp_path / "f.all", -0.05)), env_dir=tmp_path)
    assert r.returncode == 0, r.stderr
    r = _cli("eop", "show", "--utc", "2023-06-01T20:00:00Z", "--json", env_dir=tmp_path)
    again = json.loads(r.stdout)
    assert again["source"] == "user"
    assert again["dut1_s"] - shown["dut1_s"] == pytest.approx(-0.05, abs=1e-6)
    r = _cli("eop", "show", "--utc", "2023-06-01T20:00:00Z", "--dut1", "0.25", "--json", env_dir=tmp_path)
    partial = json.loads(r.stdout)
    assert partial["dut1_s"] == 0.25 and partial["source"] == "override (dut1) + user"
    assert partial["xp_arcsec"] == again["xp_arcsec"]
    r = _cli("eop", "show", "--utc", "yesterday", env_dir=tmp_path)
    assert r.returncode == 2 and "--utc" in r.stderr
