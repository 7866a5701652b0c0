"""Arc length by burst: each burst of frames is one reading (the mean of its kept frames at
their mean instant, the theory averaged over the same instants), so Polaris–star pairs, faces
and the wrong-star rules work by burst. Truth: tests/generators/burst_truth.py (pyerfa
atco13 per frame, independent of StarCal's astropy route)."""

from __future__ import annotations

import copy

import numpy as np
import pytest
from generators.burst_truth import make_burst_night
from starcal.errors import InputError
from starcal.exchange import parse_document
from starcal.reductions import ReductionContext, reduce_document


def _reduce(doc: dict) -> dict:
    return reduce_document(parse_document(doc), ReductionContext())


def _screened(rep: dict) -> dict[str, dict]:
    return {b["burst"]: b for b in rep["provenance"]["bursts"]["bursts"]}


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_wrong_star_burst_is_rejected_as_one_and_named(seed):
    """12 star bursts of 15 frames (0.5″ per frame), IA 240″, IE −25″; one burst reads a
    star 1°..4° from the planned one, one frame of another burst is 30″ off."""
    night = make_burst_night(seed)
    rep = _reduce(night.doc)
    bursts = _screened(rep)
    frames_in = [i for i in night.wrong_frames
                 if i not in {r["sighting"] for r in bursts[night.wrong_burst]["rejected"]}]
    assert len(frames_in) >= night.n_frames - 2
    # the whole burst is rejected as one unit, every frame of it named, the star it read found
    assert sorted({e["index"] for e in rep["rejected"]}) == frames_in
    assert {e["identified_as"]["hip"] for e in rep["rejected"]} == {night.wrong_hip}
    assert all(e["reason"].startswith(f"burst {night.wrong_burst!r} ({len(frames_in)} frames")
               for e in rep["rejected"])
    assert rep["n_rejected_pairs"] == 1 and rep["rejected_pairs"][0]["star_sightings"] == frames_in
    assert f"burst {night.wrong_burst!r}" in " ".join(rep["warnings"])
    # one pair per good star burst, and the pointing error of the truth within the noise
    assert rep["n_pairs"] == night.truth_diff_arcsec.size == 11
    err = rep["pointing_error_arcsec"] - night.truth_delta_arcsec
    assert abs(err) < 3.5 * night.noise_of_mean_arcsec
    assert abs(err) < rep["sigma_of_mean_arcsec"]
    # per pair: d − K against the truth's, pair by pair (both in time order)
    got = np.array([p["d_minus_k_arcsec"] for p in rep["pairs"]])
    per_pair_noise = night.noise_of_mean_arcsec * np.sqrt(got.size)
    assert np.abs(got - night.truth_diff_arcsec).max() < 4.5 * per_pair_noise


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_wild_frame_is_rejected_inside_its_burst_and_the_burst_kept(seed):
    night = make_burst_night(seed)
    rep = _reduce(night.doc)
    wild = _screened(rep)[night.wild_burst]
    out = {r["sighting"] for r in wild["rejected"]}
    assert night.wild_frame in out and wild["n_used"] == night.n_frames - len(out) >= night.n_frames - 2
    assert night.wild_frame not in {e["index"] for e in rep["rejected"]}
    pair = [p for p in rep["pairs"] if night.wild_frame - 1 in p["star_sightings"]
            or night.wild_frame + 1 in p["star_sightings"]]
    assert len(pair) == 1  # the burst's pair is kept, with its kept frames only
    assert night.wild_frame not in pair[0]["star_sightings"]
    assert len(pair[0]["star_sightings"]) == wild["n_used"]
    # screening of the good bursts by noise alone stays rare (the 3.5 σ rule)
    assert rep["provenance"]["bursts"]["frames_rejected"] <= 1 + 0.02 * len(night.doc["sightings"])


@pytest.mark.parametrize("seed", range(6))
def test_burst_pairs_have_honest_formal_errors(seed):
    """Without the vertical index error d − K scatters by the frame noise alone: the formal
    σ of the mean is then that of 11 burst pairs (noise/√15 per end), not of 165 frames."""
    night = make_burst_night(seed, ie_arcsec=0.0)
    rep = _reduce(night.doc)
    ratio = rep["sigma_of_mean_arcsec"] / night.noise_of_mean_arcsec
    assert 0.5 < ratio < 1.6
    assert abs(rep["pointing_error_arcsec"] - night.truth_delta_arcsec) < 3 * rep["sigma_of_mean_arcsec"]


def test_a_burst_is_one_face():
    night = make_burst_night(0)
    doc = copy.deepcopy(night.doc)
    doc["sightings"][20]["face"] = "R"
    doc["sightings"][20]["azimuth_deg"] = (doc["sightings"][20]["azimuth_deg"] + 180.0) % 360.0
    with pytest.raises(InputError) as exc:
        _reduce(doc)
    assert exc.value.problems[0].field == "sightings[20].face"
    assert "one face" in exc.value.problems[0].message


def test_a_burst_is_one_pointing():
    """A label given again to a later pointing of the same star is refused, not averaged."""
    night = make_burst_night(0)
    doc = copy.deepcopy(night.doc)
    later = [i for i, x in enumerate(doc["sightings"]) if x["burst"] == "P2"]  # Polaris, ≥ 160 s on
    for i in later:
        doc["sightings"][i]["burst"] = "P0"
    with pytest.raises(InputError) as exc:
        _reduce(doc)
    assert exc.value.problems[0].field == f"sightings[{later[-1]}].burst"
    assert "give each pointing its own label" in exc.value.problems[0].message
