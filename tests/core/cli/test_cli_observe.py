"""`starcal observe`: agreement with ERFA, JSON keys, and bad arguments named in the message."""

from __future__ import annotations

import json
import subprocess
import sys

import erfa
import numpy as np
import pytest
from astropy.time import Time
from starcal.astro.catalog import propagate
from starcal.astro.spherical import ARCSEC_PER_RAD
from starcal.astro.stars import star_by_hip


def starcal(*args: str, data_dir) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "starcal.cli", *args], capture_output=True, text=True, timeout=120,
        env={"STARCAL_DATA_DIR": str(data_dir), "PATH": "/usr/bin:/bin"},
    )


def test_observe_agrees_with_atco13(tmp_path):
    args = ["observe", "--target", "Vega", "--utc", "2024-08-10T13:30:15.250Z", "--lat", "39.9042",
            "--lon", "116.4074", "--height", "50", "--pressure", "1005", "--temperature", "22",
            "--humidity", "0.6", "--dut1", "0.01", "--xp", "0.2", "--yp", "0.35", "--json"]
    r = starcal(*args, data_dir=tmp_path)
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert {"azimuth_deg", "elevation_deg", "refraction_arcsec", "eop"} <= out.keys()
    assert {"dut1_s", "xp_arcsec", "yp_arcsec", "source", "predicted"} <= out["eop"].keys()
    assert out["eop"]["source"] == "override" and out["eop"]["predicted"] is False

    utc = Time("2024-08-10T13:30:15.250", scale="utc")
    star = star_by_hip(91262)
    ra, dec, px = propagate(star, np.array([utc.tt.jd1]), np.array([utc.tt.jd2]))
    def atco13(pressure_hpa):
        return erfa.atco13(ra[0], dec[0], 0, 0, px[0], 0, utc.jd1, utc.jd2, 0.01,
                           np.radians(116.4074), np.radians(39.9042), 50.0,
                           0.2 / ARCSEC_PER_RAD, 0.35 / ARCSEC_PER_RAD, pressure_hpa, 22.0, 0.6, 0.55)

    aob, zob, *_ = atco13(1005.0)
    _, zob_vacuum, *_ = atco13(0.0)
    el = 90.0 - np.degrees(zob)
    assert abs(out["elevation_deg"] - el) * 3.6e6 < 1.0  # mas
    daz = (out["azimuth_deg"] - np.degrees(aob) + 180) % 360 - 180
    assert abs(daz * np.cos(np.radians(el))) * 3.6e6 < 1.0
    assert out["refraction_arcsec"] == pytest.approx((zob_vacuum - zob) * ARCSEC_PER_RAD, abs=1e-3)
    assert out["elevation_deg"] > 75  # Vega near the zenith of Beijing at 21:30 local time


@pytest.mark.parametrize("bad,named", [
    (["--lat", "95"], "--lat"),
    (["--utc", "21:30"], "--utc"),
    (["--utc", "2024-08-10T21:30:15"], "--utc"),  # no time zone
    (["--humidity", "60"], "--humidity"),
    (["--pressure", "-3"], "--pressure"),
    (["--target", "Vgea"], "--target"),
    (["--lon", "nan"], "--lon"),
])
def test_bad_arguments_exit_non_zero_naming_the_argument(tmp_path, bad, named):
    base = {"--target": "Vega", "--utc": "2024-08-10T21:30:15Z", "--lat": "39.9", "--lon": "116.4"}
    for k, v in zip(bad[::2], bad[1::2], strict=True):
        base[k] = v
    argv = ["observe", *sum(([k, v] for k, v in base.items()), [])]
    r = starcal(*argv, data_dir=tmp_path)
    assert r.returncode == 2
    assert named in r.stderr
    assert r.stdout == ""
