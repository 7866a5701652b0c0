"""Time-angle by burst: each burst of frames is one reading (the mean of its kept frames at
their mean instant against the computed place averaged over the same instants), so the
residuals, n, σ and a pointing model's formal errors count pointings, not frames. Truth:
tests/generators/burst_truth.py ``make_time_angle_bursts`` (pyerfa atco13 per frame, a known
TPOINT model applied by hand, a per-burst pointing error shared by its frames)."""

from __future__ import annotations

import copy
import json
import math

import numpy as np
import pytest
from generators.burst_truth import make_time_angle_bursts
from starcal.errors import InputError
from starcal.exchange import parse_document
from starcal.reductions import ReductionContext, time_angle
from starcal.reductions import pointing_session as ps

MODEL = {"IA": -300.0, "IE": 40.0, "CA": 15.0, "NPAE": -8.0, "AN": 12.0, "AW": -20.0}
CTX = ReductionContext()


def _fit(doc: dict) -> dict:
    return ps.fit_document(parse_document(doc), CTX, list(MODEL))


def _frame_wise(doc: dict) -> dict:
    """The same frames with their burst labels removed: every frame an independent point."""
    out = copy.deepcopy(doc)
    for s in out["sightings"]:
        s.pop("burst")
    return out


def _pulls(rep: dict) -> np.ndarray:
    return np.array([(rep["terms"][k] - v) / rep["errors"][k] for k, v in MODEL.items()])


def test_terms_recovered_within_their_formal_errors_per_burst():
    """20 bursts × 15 frames, 0.5″ frame noise, 2″ pointing error per burst."""
    night = make_time_angle_bursts(0, MODEL)
    rep = _fit(night.doc)
    assert rep["n"] == 20 and rep["n_total"] == 20
    assert rep["residuals"][0]["label"].startswith("burst 'B0' (sightings[0], ")
    for name, value in MODEL.items():
        assert abs(rep["terms"][name] - value) < 3 * rep["errors"][name], name
    # σ per coordinate is the pointing error (√(2² + 0.5²/15) ≈ 2.0″), not the frame noise
    assert rep["sigma_arcsec"] == pytest.approx(2.0, rel=0.4)


@pytest.fixture(scope="module")
def nights():
    return [make_time_angle_bursts(seed, MODEL) for seed in range(10, 15)]


def test_burst_wise_formal_errors_are_honest_where_frame_wise_ones_are_not(nights):
    """Pulls (fitted − true) / formal error of 6 terms over 5 nights: per burst their RMS is
    about 1 (bench/time_angle_bursts_montecarlo.py: 0.9..1.1 per term over 200 nights);
    frames counted one by one make the errors √15-ish too small (RMS ≈ 4)."""
    burst = np.concatenate([_pulls(_fit(n.doc)) for n in nights])
    frame = np.concatenate([_pulls(_fit(_frame_wise(n.doc))) for n in nights])
    rms_burst, rms_frame = float(np.sqrt(np.mean(burst ** 2))), float(np.sqrt(np.mean(frame ** 2)))
    assert 0.55 < rms_burst < 1.6, rms_burst
    assert rms_frame > 2.5, rms_frame
    assert np.max(np.abs(burst)) < 4.0


def test_one_reading_per_burst_matches_the_truth_and_a_wild_frame_is_rejected_in_its_burst():
    night = make_time_angle_bursts(3, MODEL, wild_arcsec=30.0)
    rep = time_angle.reduce(parse_document(night.doc), CTX)
    assert rep["n"] == 20 and len(rep["sightings"]) == 20
    block = rep["provenance"]["bursts"]
    assert "one reading" in block["reading"] and "max(3.5 σ" in block["rule"]
    screened = {b["burst"]: b for b in block["bursts"]}
    wild = screened[night.wild_burst]
    assert night.wild_frame in [x["sighting"] for x in wild["rejected"]]
    assert [x["offset_arcsec"] for x in wild["rejected"] if x["sighting"] == night.wild_frame][0] > 25
    for row in rep["sightings"]:
        b = screened[row["burst"]]
        assert row["n_frames"] == b["n_used"] == len(row["frames"]) and b["n_frames"] == 15
        assert row["sighting"] == row["frames"][0]
        assert b["scatter_arcsec"] == pytest.approx(0.5, rel=0.6)
        daz, de = night.truth_residuals_arcsec(row["frames"])
        assert row["daz_cos_el_arcsec"] == pytest.approx(daz, abs=0.002)
        assert row["del_arcsec"] == pytest.approx(de, abs=0.002)
        assert row["azimuth_deg"] == pytest.approx(b["mean_azimuth_deg"], abs=1e-7)  # screen: plain mean
    assert night.wild_frame not in rep["sightings"][int(night.wild_burst[1:])]["frames"]
    # the residual of the wild frame's burst is its pointing error (plus the model), not 30″/15
    daz, de = np.array([r["daz_cos_el_arcsec"] for r in rep["sightings"]]), np.array(
        [r["del_arcsec"] for r in rep["sightings"]])
    assert rep["mean_del_arcsec"] == pytest.approx(float(np.mean(de)), abs=1e-12)
    assert rep["sigma_daz_cos_el_arcsec"] == pytest.approx(float(np.std(daz, ddof=1)), abs=1e-12)


def test_a_burst_mixing_faces_or_spanning_minutes_is_refused_naming_the_field():
    night = make_time_angle_bursts(4, MODEL, n_bursts=8, n_frames=6)
    doc = copy.deepcopy(night.doc)
    doc["sightings"][8]["face"] = "R"
    doc["sightings"][8]["azimuth_deg"] = (doc["sightings"][8]["azimuth_deg"] + 180.0) % 360.0
    with pytest.raises(InputError) as err:
        time_angle.reduce(parse_document(doc), CTX)
    assert err.value.field == "sightings[8].face"
    doc = copy.deepcopy(night.doc)
    for s in doc["sightings"][30:36]:
        s["burst"] = "B1"  # B1 and B2 are the same star only in name: the span says so first
        s["target"] = doc["sightings"][6]["target"]
    with pytest.raises(InputError) as err:
        time_angle.reduce(parse_document(doc), CTX)
    assert err.value.field == "sightings[35].burst" and "spans 240 s" in str(err.value)


def _strip_software(x):
    if isinstance(x, dict):
        return {k: _strip_software(v) for k, v in x.items() if k != "software"}
    if isinstance(x, list):
        return [_strip_software(v) for v in x]
    return x


def _same_to_rounding(got, want, path: str = "") -> None:
    """``got`` equals ``want`` in structure and text, and in every number to 1e-12 relative or
    1e-9 absolute (in arcsec, a millionth of a mas). Another numpy build may sum in another
    order or round ERFA's angles differently in the last bit: one ulp of a 1 rad angle is
    4.6e-11″, so a residual taken between two such angles moves by a few 1e-11″."""
    if isinstance(want, dict):
        assert isinstance(got, dict) and got.keys() == want.keys(), path
        for k in want:
            _same_to_rounding(got[k], want[k], f"{path}.{k}")
    elif isinstance(want, list):
        assert isinstance(got, list) and len(got) == len(want), path
        for i, (g, w) in enumerate(zip(got, want, strict=True)):
            _same_to_rounding(g, w, f"{path}[{i}]")
    elif isinstance(want, float) and not isinstance(want, bool):
        assert isinstance(got, int | float) and math.isclose(got, want, rel_tol=1e-12, abs_tol=1e-9), \
            f"{path}: {got!r} != {want!r}"
    else:
        assert got == want, f"{path}: {got!r} != {want!r}"


def test_a_session_without_bursts_reduces_as_before():
    """examples/time-angle.json against the reports of the code before bursts were per burst
    (tests/core/reductions/reference/, written at commit 9aaa4fc), to the last bits of a float."""
    root = __import__("pathlib").Path(__file__).resolve().parents[3]
    doc = parse_document(json.loads((root / "examples" / "time-angle.json").read_text()))
    ref = json.loads((root / "tests/core/reductions/reference/time_angle_example_reports.json").read_text())
    rep = json.loads(json.dumps(time_angle.reduce(doc, CTX)))
    fit = json.loads(json.dumps(ps.fit_document(doc, CTX)))
    _same_to_rounding(_strip_software(rep), ref["time_angle"])
    _same_to_rounding(_strip_software(fit), ref["pointing_model"])
