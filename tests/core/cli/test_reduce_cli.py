"""`starcal reduce FILE --json` for arc_length / time_angle: the report, and bad input refused by field."""

from __future__ import annotations

import copy
import json
import subprocess
import sys

import pytest
from generators.arc_truth import make_night
from starcal.cli import main


@pytest.fixture(scope="module")
def night():
    return make_night(80, n_pairs=4, options={"pairing": "preceding"})


def write(tmp_path, doc, raw: str | None = None):
    path = tmp_path / "obs.json"
    path.write_text(raw if raw is not None else json.dumps(doc), encoding="utf-8")
    return str(path)


def reduce_cli(capsys, path, *extra):
    rc = main(["reduce", path, "--json", *extra])
    out, err = capsys.readouterr()
    return rc, out, err


def test_reduce_prints_the_report(tmp_path, capsys, night):
    rc, out, err = reduce_cli(capsys, write(tmp_path, night.doc))
    assert rc == 0, err
    rep = json.loads(out)
    assert rep["mode"] == "compensated" and rep["n_pairs"] == 4
    assert rep["pointing_error_arcsec"] == pytest.approx(night.truth_delta_arcsec, abs=0.1)
    assert rep["sigma_arcsec"] == pytest.approx(night.truth_sigma_arcsec, abs=0.1)
    for key in ("target", "polaris_utc", "star_utc", "dt_s", "measured_arc_deg", "theoretical_arc_deg",
                "residual_arcsec", "tolerance_1as_s", "tolerance_05as_s", "within_tolerance", "pairing"):
        assert key in rep["pairs"][0]
    assert "skipped" not in rep
    assert rep["provenance"]["catalog"]["name"] and rep["provenance"]["eop"]["source"]


def test_reduce_as_a_real_process(tmp_path, night):
    bad = copy.deepcopy(night.doc)
    bad["sightings"][1]["target"] = "Vegga"
    proc = subprocess.run([sys.executable, "-m", "starcal.cli", "reduce", write(tmp_path, bad), "--json"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert "sightings[1].target" in proc.stderr and "Vega" in proc.stderr


def _polaris_only(doc):
    doc["sightings"] = [s for s in doc["sightings"] if s["target"] == "HIP 11767"]


def _set(i, field, value):
    def edit(doc):
        doc["sightings"][i][field] = value
    return edit


def _mode_compensated_missing_utc(doc):
    doc["options"] = {"mode": "compensated"}
    doc["sightings"][3].pop("utc")


CASES = [
    ("no pair", _polaris_only, "sightings", "no Polaris–star pair"),
    ("unknown star", _set(1, "target", "Zorgon"), "sightings[1].target", "unknown star"),
    ("elevation low", _set(3, "elevation_deg", 3.0), "sightings[3].elevation_deg", "below 5"),
    ("elevation high", _set(2, "elevation_deg", 91.0), "sightings[2].elevation_deg", "90"),
    ("azimuth text", _set(1, "azimuth_deg", "north-east"), "sightings[1].azimuth_deg", "number"),
    ("missing utc", _mode_compensated_missing_utc, "sightings[3].utc", "UTC"),
    ("negative pressure", _set(5, "pressure_hpa", -5.0), "sightings[5].pressure_hpa", "0"),
]


@pytest.mark.parametrize("name,edit,field,words", CASES, ids=[c[0] for c in CASES])
def test_bad_input_names_the_sighting_and_field(tmp_path, capsys, night, name, edit, field, words):
    doc = copy.deepcopy(night.doc)
    edit(doc)
    rc, out, err = reduce_cli(capsys, write(tmp_path, doc))
    assert rc == 2
    assert out == ""
    assert f"starcal: error: {field}: " in err
    assert words in err
    detail = json.loads(err.splitlines()[0])["error"]
    assert detail[0]["field"] == field


def test_nan_literal_is_refused_by_field(tmp_path, capsys, night):
    raw = json.dumps(night.doc).replace(json.dumps(night.doc["sightings"][2]["elevation_deg"]), "NaN", 1)
    rc, out, err = reduce_cli(capsys, write(tmp_path, None, raw))
    assert rc == 2 and out == ""
    assert "sightings[2].elevation_deg: must be a finite number" in err


def test_skip_bad_reduces_the_rest_and_lists_what_was_skipped(tmp_path, capsys, night):
    doc = copy.deepcopy(night.doc)
    doc["sightings"][3]["elevation_deg"] = 2.0  # refused by the reduction (below 5°)
    doc["sightings"][5]["target"] = "Zorgon"  # unknown
    raw = json.dumps(doc).replace(json.dumps(doc["sightings"][7]["azimuth_deg"]), "NaN", 1)
    rc, out, err = reduce_cli(capsys, write(tmp_path, None, raw))
    assert rc == 2 and out == ""
    rc, out, err = reduce_cli(capsys, write(tmp_path, None, raw), "--skip-bad")
    assert rc == 0, err
    rep = json.loads(out)
    assert [s["sighting"] for s in rep["skipped"]] == [3, 5, 7]
    assert rep["skipped"][0]["field"] == "sightings[3].elevation_deg"
    assert rep["skipped"][2]["field"] == "sightings[7].azimuth_deg"
    # stars 3, 5, 7 are gone: one star is left, paired with Polaris 0; sighting numbers are the file's
    assert rep["n_pairs"] == 1
    assert rep["pairs"][0]["star_sightings"] == [1] and rep["pairs"][0]["polaris_sightings"] == [0]


def test_time_angle_refused_without_surveyed_site(tmp_path, capsys, night):
    doc = {**copy.deepcopy(night.doc), "method": "time_angle", "options": {}}
    rc, out, err = reduce_cli(capsys, write(tmp_path, doc))
    assert rc == 2 and out == ""
    assert "site.approximate" in err


def test_option_flags_equal_the_same_options_in_the_file(tmp_path, capsys, night):
    in_file = copy.deepcopy(night.doc)
    in_file["options"] = {**in_file.get("options", {}), "mode": "classic", "pairing": "preceding"}
    rc, out, err = reduce_cli(capsys, write(tmp_path, in_file))
    assert rc == 0, err
    want = json.loads(out)
    rc, out, err = reduce_cli(capsys, write(tmp_path, night.doc), "--option", "mode=classic",
                              "--option", 'pairing="preceding"')
    assert rc == 0, err
    got = json.loads(out)
    assert got["mode"] == want["mode"] == "classic"
    assert got["pointing_error_arcsec"] == want["pointing_error_arcsec"]
    assert [p["residual_arcsec"] for p in got["pairs"]] == [p["residual_arcsec"] for p in want["pairs"]]


@pytest.mark.parametrize("flag", ["mode", "=classic", "Mode=classic"])
def test_a_malformed_option_flag_names_it(tmp_path, capsys, night, flag):
    rc, out, err = reduce_cli(capsys, write(tmp_path, night.doc), "--option", flag)
    assert rc == 2 and out == ""
    assert "--option" in err and "KEY=VALUE" in err


def test_an_option_flag_is_validated_like_the_files_own(tmp_path, capsys, night):
    rc, out, err = reduce_cli(capsys, write(tmp_path, night.doc), "--option", "mode=sideways")
    assert rc == 2 and out == ""
    assert "mode" in err
