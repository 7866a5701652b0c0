"""Arc-length method: truth recovery against the independent atco13 generator.

Each night is random (site, date, EOP, index errors, 1" noise, refracted readings with
their own meteo, Polaris–star gaps of 30 s to 3 min, stars at every hour-angle difference
from Polaris) and was not tuned: the seeds are 0..N-1.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from generators.arc_truth import make_night
from starcal.errors import InputError
from starcal.exchange import parse_document
from starcal.reductions import arc_length
from starcal.reductions.common import ReductionContext

CTX = ReductionContext()
SEEDS = range(5)


def run(doc: dict) -> dict:
    return arc_length.reduce(parse_document(doc), CTX)


def diffs(report: dict) -> np.ndarray:
    return np.array([p["d_minus_k_arcsec"] for p in report["pairs"]])


@pytest.mark.parametrize("seed", SEEDS)
def test_compensated_recovers_truth_with_approximate_site(seed):
    night = make_night(seed, options={"pairing": "preceding"}, site_error_deg=0.5)
    rep = run(night.doc)
    assert rep["mode"] == "compensated"
    assert rep["n_pairs"] == len(night.truth_diff_arcsec) >= 10
    assert abs(rep["pointing_error_arcsec"] - night.truth_delta_arcsec) < 0.1
    assert abs(rep["sigma_arcsec"] - night.truth_sigma_arcsec) < 0.1
    # and pair by pair, far inside that (diurnal aberration with a 0.5° site error: < 0.003")
    assert np.max(np.abs(diffs(rep) - night.truth_diff_arcsec)) < 0.01
    residuals = np.array([p["residual_arcsec"] for p in rep["pairs"]])
    assert np.sqrt(np.sum(residuals ** 2) / (rep["n_pairs"] - 1)) == pytest.approx(rep["sigma_arcsec"])
    assert rep["provenance"]["site_approximate"] is True
    assert rep["provenance"]["refraction"]["wavelength_um"] == [0.55]
    assert {p["pairing"] for p in rep["pairs"]} == {"preceding"}


@pytest.mark.parametrize("seed", [10, 11])
def test_compensated_without_site_estimates_one(seed):
    night = make_night(seed, give_site=False, options={"pairing": "preceding"})
    rep = run(night.doc)
    assert abs(rep["pointing_error_arcsec"] - night.truth_delta_arcsec) < 0.1
    assert abs(rep["sigma_arcsec"] - night.truth_sigma_arcsec) < 0.1
    site = rep["site"]
    assert site["source"] == "estimated from the readings" and site["approximate"] is True
    assert abs(site["latitude_deg"] - night.latitude_deg) < 0.05
    assert abs((site["longitude_deg"] - night.longitude_deg + 180) % 360 - 180) < 0.05
    assert any("no site given" in w for w in rep["warnings"])


def test_latitude_from_polaris_alone_when_stars_cannot_fix_the_longitude():
    night = make_night(3, give_site=False, n_pairs=1, options={"pairing": "preceding"})
    rep = run(night.doc)
    json.dumps(rep, allow_nan=False)  # what `starcal reduce` prints
    assert rep["site"]["longitude_estimated"] is False
    assert "Polaris" in rep["site"]["method"]
    # E = φ + p cos t with t from an arbitrary longitude: within Polaris' polar distance
    assert abs(rep["site"]["latitude_deg"] - night.latitude_deg) < 0.75
    assert abs(rep["pointing_error_arcsec"] - night.truth_delta_arcsec) < 0.5


@pytest.mark.parametrize("seed", [20, 21])
def test_azimuth_index_error_does_not_change_delta(seed):
    base = run(make_night(seed, ia_arcsec=0.0).doc)
    for ia in (3600.0, -7200.0):
        other = run(make_night(seed, ia_arcsec=ia).doc)
        assert other["pointing_error_arcsec"] == pytest.approx(base["pointing_error_arcsec"], abs=1e-6)
        assert other["sigma_arcsec"] == pytest.approx(base["sigma_arcsec"], abs=1e-6)


@pytest.mark.parametrize("seed", [30, 31])
def test_classic_tolerance_flags_catch_the_sky_rotation(seed):
    night = make_night(seed, n_pairs=16)
    comp = run({**night.doc, "options": {"pairing": "preceding"}})
    classic = run({**night.doc, "options": {"mode": "classic", "pairing": "preceding"}})
    assert classic["mode"] == "classic"
    # classic minus compensated theory = the sky's rotation over Δt + diurnal aberration (≤ 0.32")
    err = (np.array([p["theoretical_arc_deg"] for p in classic["pairs"]])
           - np.array([p["theoretical_arc_deg"] for p in comp["pairs"]])) * 3600
    within = np.array([p["within_tolerance"] for p in classic["pairs"]])
    assert np.all(np.abs(err[within]) < 1.0 + 0.35)
    assert np.all(~within[np.abs(err) > 1.0 + 0.35])
    assert classic["n_over_tolerance"] == int(np.sum(~within)) > 0
    # large errors near ΔRA = 90° / 270°, all flagged
    quad = np.abs((night.star_dra_deg % 180) - 90) < 20
    assert np.all(~within[quad & (np.abs(np.array([p["dt_s"] for p in classic["pairs"]])) > 30)])
    assert np.max(np.abs(err)) > 5.0
    assert classic["paper_rule"]["tolerance_1as_s"] == 324.0
    # bracketing (Polaris interpolated to the star's instant) removes the rotation even in classic mode
    comp_b = run(night.doc)
    classic_b = run({**night.doc, "options": {"mode": "classic"}})
    err_b = (np.array([p["theoretical_arc_deg"] for p in classic_b["pairs"]])
             - np.array([p["theoretical_arc_deg"] for p in comp_b["pairs"]])) * 3600
    bracketed = np.array([p["pairing"] == "bracketed" for p in classic_b["pairs"]])
    assert bracketed.sum() == len(bracketed) - 1
    assert np.all(np.abs(err_b[bracketed]) < 0.35)
    assert all(p["within_tolerance"] for p, b in zip(classic_b["pairs"], bracketed, strict=True) if b)


def test_faces_combined_cancel_index_error_and_collimation():
    night = make_night(40, faces=True, noise_arcsec=0.0, ie_arcsec=45.0, collimation_arcsec=30.0)
    rep = run(night.doc)
    faces = rep["faces"]
    assert {p["face"] for p in rep["pairs"]} == {"L+R"}
    assert abs(faces["combined"]["pointing_error_arcsec"]) < 0.02
    assert faces["combined"]["sigma_arcsec"] < 0.02
    assert faces["combined"]["pointing_error_arcsec"] == rep["pointing_error_arcsec"]
    # each face alone carries the index error, with opposite signs
    assert abs(faces["L"]["pointing_error_arcsec"]) > 1.0
    assert faces["L"]["pointing_error_arcsec"] == pytest.approx(-faces["R"]["pointing_error_arcsec"], abs=0.1)
    assert faces["L"]["n_pairs"] == faces["R"]["n_pairs"] == rep["n_pairs"]


def test_face_right_azimuth_not_following_the_convention_is_refused():
    night = make_night(41, faces=True, n_pairs=3)
    for s in night.doc["sightings"]:
        if s["face"] == "R":
            s["azimuth_deg"] = (s["azimuth_deg"] - 180.0) % 360.0  # entered "reduced"
    with pytest.raises(InputError) as exc:
        run(night.doc)
    assert exc.value.problems[0].field.endswith(".azimuth_deg")
    assert "about face-left + 180°" in exc.value.problems[0].message


def test_bracketed_pairing_interpolates_polaris():
    night = make_night(50, noise_arcsec=0.0, ie_arcsec=0.0)
    rep = run(night.doc)
    kinds = [p["pairing"] for p in rep["pairs"]]
    assert kinds[:-1] == ["bracketed"] * (len(kinds) - 1) and kinds[-1] == "preceding"
    # a perfect instrument: every pair's arc agrees to the milliarcsecond level
    assert np.max(np.abs(diffs(rep))) < 0.005
    bracketed = rep["pairs"][0]
    assert bracketed["dt_s"] == pytest.approx(0.0, abs=1e-6)
    assert len(bracketed["polaris_sightings"]) == 2
    # the paper's pairing on the same night gives the same (perfect) arcs
    paper = run({**night.doc, "options": {"pairing": "preceding"}})
    assert np.max(np.abs(diffs(paper))) < 0.005


def test_explicit_pair_labels():
    night = make_night(51, n_pairs=4, noise_arcsec=0.0, ie_arcsec=0.0)
    rows = night.doc["sightings"]  # P S P S P S P S
    # pairs that position would never choose: stars 1, 3 with the Polaris after them, 5 with the first
    for star, polaris, label in ((1, 2, "a"), (3, 4, "b"), (5, 0, "c"), (7, 6, "d")):
        rows[star]["pair"] = rows[polaris]["pair"] = label
    rep = run({**night.doc, "options": {"pairing": "explicit"}})
    assert [p["pairing"] for p in rep["pairs"]] == ["explicit"] * 4
    assert [p["polaris_sightings"] for p in rep["pairs"]] == [[2], [4], [0], [6]]
    assert np.max(np.abs(diffs(rep))) < 0.005
    rows[7].pop("pair")
    with pytest.raises(InputError) as exc:
        run({**night.doc, "options": {"pairing": "explicit"}})
    assert exc.value.problems[0].field == "sightings[7].pair"


def test_missing_meteo_falls_back_to_standard_atmosphere_and_says_so():
    night = make_night(60, n_pairs=4)
    for s in night.doc["sightings"]:
        s.pop("pressure_hpa")
        s.pop("temperature_c")
    rep = run(night.doc)
    notes = rep["provenance"]["refraction"]["notes"]
    assert any("pressure_hpa" in n and "ISA" in n for n in notes)
    assert any("temperature_c" in n for n in notes)
    assert set(notes) <= set(rep["warnings"])


def test_classic_without_utc_needs_a_date_and_reports_unknown_tolerance_check():
    night = make_night(61, n_pairs=4)
    for s in night.doc["sightings"]:
        s.pop("utc")
    with pytest.raises(InputError) as exc:
        run(night.doc)
    assert exc.value.field == "options.epoch_utc"
    rep = run({**night.doc, "options": {"epoch_utc": "2021-05-01T00:00:00Z"}})
    assert rep["mode"] == "classic"
    assert all(p["within_tolerance"] is None and p["dt_s"] is None for p in rep["pairs"])
    assert all(p["tolerance_1as_s"] > 0 for p in rep["pairs"])


def test_no_polaris_star_pair_is_refused():
    night = make_night(62, n_pairs=3)
    only_stars = [s for s in night.doc["sightings"] if s["target"] != "HIP 11767"]
    with pytest.raises(InputError) as exc:
        run({**night.doc, "sightings": only_stars})
    assert exc.value.field == "sightings" and "Polaris" in str(exc.value)


def test_bad_option_is_named():
    night = make_night(63, n_pairs=2)
    with pytest.raises(InputError) as exc:
        run({**night.doc, "options": {"mode": "fast"}})
    assert exc.value.field == "options.mode"
    with pytest.raises(InputError) as exc:
        run({**night.doc, "options": {"bracket_max_s": -3}})
    assert exc.value.field == "options.bracket_max_s"


def test_sightings_are_taken_in_time_order_not_file_order():
    night = make_night(64, n_pairs=5)
    base = run(night.doc)
    shuffled = list(night.doc["sightings"])
    np.random.default_rng(1).shuffle(shuffled)
    rep = run({**night.doc, "sightings": shuffled})
    assert rep["pointing_error_arcsec"] == pytest.approx(base["pointing_error_arcsec"], abs=1e-9)
    assert [p["pairing"] for p in rep["pairs"]] == [p["pairing"] for p in base["pairs"]]
    assert [p["star_utc"] for p in rep["pairs"]] == [p["star_utc"] for p in base["pairs"]]


def test_reduce_document_dispatches_to_arc_length():
    from starcal.reductions import reduce_document

    night = make_night(65, n_pairs=3)
    rep = reduce_document(night.doc, CTX)
    assert rep["method"] == "arc_length" and rep["n_pairs"] == 3
