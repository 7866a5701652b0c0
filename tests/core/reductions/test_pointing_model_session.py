"""Pointing models of time-angle sessions (atco13 truth), correcting readings, and the CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest
from generators.pointing_truth import make_session
from starcal.cli import main
from starcal.errors import InputError
from starcal.exchange import parse_document
from starcal.reductions import ReductionContext, time_angle
from starcal.reductions import pointing_session as ps

MODEL = {"IA": -300.0, "IE": 40.0, "CA": 15.0, "NPAE": -8.0, "AN": 12.0, "AW": -20.0}


@pytest.fixture(scope="module")
def session():
    doc, az, el = make_session(MODEL, n=40, noise_arcsec=0.5, seed=1)
    return doc


def test_session_terms_recovered_within_formal_errors(session):
    rep = ps.fit_document(parse_document(session), ReductionContext(), list(MODEL))
    assert rep["n"] == 40 and rep["source"]["kind"] == "time_angle"
    for name, value in MODEL.items():
        assert abs(rep["terms"][name] - value) < 3 * rep["errors"][name], name
    assert rep["sigma_arcsec"] == pytest.approx(0.5, rel=0.3)
    assert [r["label"] for r in rep["residuals"][:2]] == ["sightings[0]", "sightings[1]"]


def test_face_right_readings_are_left_out_until_restored(session):
    doc = json.loads(json.dumps(session))
    doc["sightings"][4]["face"] = "R"
    doc["sightings"][4]["azimuth_deg"] = (doc["sightings"][4]["azimuth_deg"] + 180) % 360
    rep = ps.fit_document(parse_document(doc), ReductionContext(), list(MODEL))
    assert [x["index"] for x in rep["excluded"]] == [4]
    assert rep["excluded"][0]["reason"].startswith("face right")
    rep2 = ps.fit_document(parse_document(doc), ReductionContext(), list(MODEL), excluded=[])
    assert rep2["n"] == 40 and rep2["excluded"] == []


def test_only_time_angle_sessions():
    doc = {"method": "arc_length",
           "sightings": [{"target": "Polaris", "azimuth_deg": 1, "elevation_deg": 40}]}
    with pytest.raises(InputError) as err:
        ps.fit_document(parse_document(doc), ReductionContext())
    assert err.value.field == "method"


def test_correcting_by_the_true_model_leaves_only_the_noise(session):
    doc = parse_document(session)
    before = time_angle.reduce(doc, ReductionContext())
    fixed = time_angle.reduce(ps.correct_document(doc, MODEL), ReductionContext())
    assert abs(before["mean_del_arcsec"]) > 10
    assert abs(fixed["mean_daz_cos_el_arcsec"]) < 0.3 and abs(fixed["mean_del_arcsec"]) < 0.3
    assert fixed["sigma_daz_cos_el_arcsec"] == pytest.approx(0.5, rel=0.35)
    assert fixed["sigma_del_arcsec"] == pytest.approx(0.5, rel=0.35)
    # the same through reduce_with_model: the report says how much the model explained
    withm = parse_document({**session, "options": {"pointing_model": MODEL}})
    rep = ps.reduce_with_model(withm, ReductionContext(), time_angle.reduce)
    pmod = rep["pointing_model"]
    assert pmod["before"]["mean_del_arcsec"] == pytest.approx(before["mean_del_arcsec"], abs=1e-9)
    assert pmod["after"]["mean_del_arcsec"] == pytest.approx(fixed["mean_del_arcsec"], abs=1e-9)
    assert pmod["explained_arcsec"]["mean_del_arcsec"] == pytest.approx(
        before["mean_del_arcsec"] - fixed["mean_del_arcsec"], abs=1e-9)
    assert not any("pointing_model" in w for w in rep["warnings"])


def test_face_right_correction_reverses_ca_npae_ie():
    doc = parse_document({"method": "time_angle", "sightings": [
        {"target": "Vega", "azimuth_deg": 100.0, "elevation_deg": 50.0, "face": "L"},
        {"target": "Vega", "azimuth_deg": 280.0, "elevation_deg": 50.0, "face": "R"}]})
    out = ps.correct_document(doc, {"CA": 36.0, "IE": 18.0})
    left, right = out.sightings
    # ideal = raw + Δ: ΔA (north-based) = +CA sec E on face left, E the ideal elevation
    sec_l, sec_r = 1 / np.cos(np.radians(50.0 + 18.0 / 3600)), 1 / np.cos(np.radians(50.0 - 18.0 / 3600))
    assert left.azimuth_deg == pytest.approx(100.0 + 36.0 * sec_l / 3600, abs=1e-9)
    assert right.azimuth_deg == pytest.approx(280.0 - 36.0 * sec_r / 3600, abs=1e-9)
    assert left.elevation_deg == pytest.approx(50.0 + 18.0 / 3600, abs=1e-9)
    assert right.elevation_deg == pytest.approx(50.0 - 18.0 / 3600, abs=1e-9)


@pytest.mark.parametrize(("model", "field"), [
    ({"XX": 1.0}, "pointing_model.XX"),
    ({"IA": "a lot"}, "pointing_model.IA"),
    ({"IA": 20000.0}, "pointing_model.IA"),
    ({}, "pointing_model"),
])
def test_bad_models_name_the_term(model, field):
    with pytest.raises(InputError) as err:
        ps.check_model(model)
    assert err.value.field == field


def test_cli_fit_json_and_text(data_dir, capsys):
    path = str(data_dir / "pytelpoint" / "k_and_e.dat")
    assert main(["pointing", "fit", path, "--terms", "IA,IE,CA,NPAE,AN,AW", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["terms"]["IA"] == pytest.approx(1209.19, rel=0.01)
    assert rep["sky_rms_arcsec"] == pytest.approx(3.833, rel=0.01)
    assert rep["n"] == 80 and rep["excluded"] == []
    assert set(rep["residuals"][0]) >= {"azimuth_deg", "elevation_deg", "daz_cos_el_arcsec", "del_arcsec"}
    assert main(["pointing", "fit", path, "--exclude", "0,5", "--iterate"]) == 0
    text = capsys.readouterr().out
    assert "78 of 80 points fitted" in text and "sky RMS" in text and "excluded 5 (line 26)" in text
    assert main(["pointing", "fit", path, "--fix", "CA=0", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["fixed"] == ["CA"] and rep["terms"]["CA"] == 0 and set(rep["terms"]) == set(rep["errors"])


def test_cli_bad_file_names_the_line(tmp_path, capsys):
    bad = tmp_path / "bad.dat"
    bad.write_text("caption\n: ALTAZ\n+31 41 19.6 2021 8 21 13 741 2608 0.75\n10 40 10.1 40.1\n1 2 3\n")
    assert main(["pointing", "fit", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "starcal: error: line 5: expected 4 numbers" in err


def test_cli_correct(tmp_path, capsys, session):
    doc_path, model_path = tmp_path / "s.json", tmp_path / "m.json"
    doc_path.write_text(json.dumps(session))
    model_path.write_text(json.dumps({"terms": MODEL, "sky_rms_arcsec": 1.0}))
    assert main(["pointing", "correct", str(doc_path), "--model", str(model_path)]) == 0
    out = json.loads(capsys.readouterr().out)
    expected = ps.correct_document(parse_document(session), MODEL)
    assert out["sightings"][3]["azimuth_deg"] == pytest.approx(expected.sightings[3].azimuth_deg, abs=1e-12)
    assert out["sightings"][3]["elevation_deg"] == pytest.approx(expected.sightings[3].elevation_deg,
                                                                 abs=1e-12)


def test_arc_length_after_model_correction_shows_what_the_model_explains():
    from generators.arc_truth import make_night
    from starcal.reductions import arc_length

    night = make_night(31, n_pairs=12, ie_arcsec=45.0, collimation_arcsec=25.0, noise_arcsec=0.3)
    # the generator reads az + ia + c sec E, el + ie: TPOINT's IA, IE, CA are their negatives
    model = {"IA": -night.ia_arcsec, "IE": -night.ie_arcsec, "CA": -25.0}
    plain = arc_length.reduce(parse_document(night.doc), ReductionContext())
    assert plain["pointing_error_arcsec"] == pytest.approx(night.truth_delta_arcsec, abs=0.05)
    doc = parse_document({**night.doc, "options": {"pointing_model": model}})
    rep = arc_length.reduce(doc, ReductionContext())
    pmod = rep["pointing_model"]
    assert pmod["terms"] == model and rep["options"]["pointing_model"] == model
    assert pmod["before"]["pointing_error_arcsec"] == pytest.approx(plain["pointing_error_arcsec"], abs=1e-9)
    assert abs(plain["pointing_error_arcsec"]) > 5  # index and collimation errors in the arcs
    assert abs(rep["pointing_error_arcsec"]) < 0.5  # the model removes them: noise is left
    assert rep["sigma_arcsec"] < plain["sigma_arcsec"]
    assert pmod["explained_arcsec"]["pointing_error_arcsec"] == pytest.approx(
        plain["pointing_error_arcsec"] - rep["pointing_error_arcsec"], abs=1e-9)
    assert not any("pointing_model" in w for w in rep["warnings"])
    bad = parse_document({**night.doc, "options": {"pointing_model": {"IA": 1, "ZZ": 2}}})
    with pytest.raises(InputError) as err:
        arc_length.reduce(bad, ReductionContext())
    assert err.value.field == "options.pointing_model.ZZ"
