"""The command line's conventions: one exit status for usage and input errors (2, also for a
port in use), a quiet 141 when the reader of the output goes away (``| head``), rounded
numbers in text mode, a summary from ``reduce`` without --json, position and magnitude from
``catalog find``."""

from __future__ import annotations

import fcntl
import json
import os
import re
import socket
import subprocess
import sys
from pathlib import Path

import pytest
from astropy.coordinates import Angle
from starcal.cli import EXIT_BROKEN_PIPE, main
from starcal.cli.text import dms, hms, num

REPO = Path(__file__).resolve().parents[3]
EXAMPLES = REPO / "examples"
#: a float printed with its binary noise, e.g. 0.025389999999999996
NOISY = re.compile(r"\d\.\d{9,}")
F_SETPIPE_SZ = 1031  # Linux fcntl: set a pipe's capacity


def run(capsys, *argv) -> tuple[int, str, str]:
    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def cli(*argv, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "starcal.cli", *argv], capture_output=True, text=True,
                          timeout=120, **kw)


def test_reduce_without_json_prints_a_rounded_summary(capsys):
    path = str(EXAMPLES / "arc-night.json")
    rc, out, err = run(capsys, "reduce", path, "--json")
    assert rc == 0, err
    rep = json.loads(out)
    rc, text, err = run(capsys, "reduce", path)
    assert rc == 0, err
    assert not NOISY.search(text), text
    assert f"{rep['n_pairs']} pairs" in text
    assert f"Δ {rep['pointing_error_arcsec']:+.2f}″ ± {rep['sigma_of_mean_arcsec']:.2f}″" in text
    assert f"σ of one pair   {rep['sigma_arcsec']:.2f}″" in text
    assert "--json" in text and "{" not in text


def test_equal_altitude_summary_lists_every_check_rounded(capsys):
    path = str(EXAMPLES / "pe-pre.json")
    rep = json.loads(run(capsys, "reduce", path, "--json")[1])
    rc, text, _ = run(capsys, "reduce", path)
    assert rc == 0 and not NOISY.search(text), text
    assert f"personal equation {rep['personal_equation_s']:+.4f} s" in text
    lines = [line for line in text.splitlines() if line.strip().startswith(("PASS", "FAIL"))]
    assert len(lines) == len(rep["checks"])
    failed = sum(line.strip().startswith("FAIL") for line in lines)
    assert failed == sum(not c["passed"] for c in rep["checks"])


def test_personal_equation_checks_in_text_are_rounded(capsys):
    rc, text, err = run(capsys, "personal-equation", "combine", str(EXAMPLES / "pe-pre.json"),
                        str(EXAMPLES / "pe-post.json"), "--grade", "1")
    assert rc == 0, err
    assert not NOISY.search(text), text
    assert re.search(r"personal_equation_change_max: 0\.\d{4} s <= 0\.0600 s", text), text


def test_catalog_find_shows_position_and_magnitude(capsys):
    rc, out, err = run(capsys, "catalog", "find", "勾陈一", "--json")
    assert rc == 0, err
    star = json.loads(out)
    rc, text, _ = run(capsys, "catalog", "find", "勾陈一")
    assert rc == 0 and "Polaris" in text
    # formatted independently by astropy
    ra = Angle(star["ra_deg"], "deg").to_string(unit="hourangle", sep="hms", precision=2, pad=True)
    dec = Angle(star["dec_deg"], "deg").to_string(unit="deg", sep=("°", "′", "″"), precision=1,
                                                   alwayssign=True, pad=True)
    assert f"RA {ra}" in text and f"Dec {dec}" in text, (ra, dec, text)
    assert f"magnitude {star['mag']:.2f}" in text and "J1991.25" in text


@pytest.mark.parametrize("deg", [0.0, 37.946142995267444, 101.28715533, 359.99999999, 15.0 * 23.9999999])
def test_hms_and_dms_agree_with_astropy(deg):
    assert hms(deg) == Angle(deg, "deg").wrap_at("360d").to_string(unit="hourangle", sep="hms", precision=2,
                                                                    pad=True).replace("24h", "00h")
    dec = deg / 4.0 - 45.0
    assert dms(dec) == Angle(dec, "deg").to_string(unit="deg", sep=("°", "′", "″"), precision=1,
                                                   alwayssign=True, pad=True)


def test_num_rounds_by_unit():
    assert num(0.025389999999999996, "s") == "0.0254 s"
    assert num(6.766145707576701, "months") == "6.8 months"
    assert num(-5.746087274561407, "″", signed=True) == "-5.75″"
    assert num(3, "stars") == "3 stars" and num("Li Wei") == "Li Wei" and num(None) == ""
    assert num(0.06016600000000001) == "0.060166"


def test_usage_and_input_errors_exit_2_naming_the_argument():
    bad_flag = cli("reduce", str(EXAMPLES / "arc-night.json"), "--no-such-flag")
    assert bad_flag.returncode == 2 and "--no-such-flag" in bad_flag.stderr
    missing = cli("reduce", "no-such-file.json")
    assert missing.returncode == 2 and "FILE: no such file" in missing.stderr and missing.stdout == ""
    port = cli("serve", "--port", "70000")
    assert port.returncode == 2 and "--port" in port.stderr and "65535" in port.stderr


def test_a_port_in_use_exits_2_with_a_message(tmp_path):
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        proc = cli("serve", "--port", str(port), env={**os.environ, "STARCAL_DATA_DIR": str(tmp_path)})
    assert proc.returncode == 2, proc.stderr
    assert f"--port: port {port} on 127.0.0.1 is already in use" in proc.stderr
    assert "Traceback" not in proc.stderr and proc.stdout == ""
    assert not (tmp_path / "starcal.sqlite3").exists()  # refused before touching the database


def test_a_closed_pipe_ends_quietly_with_141():
    """As `starcal reduce FILE --json | head -c 100`: the reader leaves before the output ends."""
    read_end, write_end = os.pipe()
    fcntl.fcntl(write_end, F_SETPIPE_SZ, 4096)  # far less than the ~13 kB report
    proc = subprocess.Popen([sys.executable, "-m", "starcal.cli", "reduce", str(EXAMPLES / "arc-night.json"),
                             "--json"], stdout=write_end, stderr=subprocess.PIPE, text=True)
    os.close(write_end)
    head = os.read(read_end, 100)
    os.close(read_end)
    err = proc.stderr.read()
    assert proc.wait(timeout=120) == EXIT_BROKEN_PIPE
    assert head.startswith(b"{") and err == "", err
