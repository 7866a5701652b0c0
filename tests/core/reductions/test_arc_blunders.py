"""Arc-length wrong-star blunders: rejected, kept out of Δ/σ/fit, and named; the gap guard.

Truth: the atco13 generator (generators/arc_truth.py) makes each random night twice: done
right, and with one sighting that reads a catalog neighbour 1–4° from the planned star (or
a neighbour of Polaris) entered under the planned name, with the same instrument errors
and noise. The clean night's answer over the pairs that do not use that sighting is what
the protected reduction must give; the generator knows which star was really read.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest
from generators.arc_truth import make_night
from starcal.errors import InputError
from starcal.exchange import parse_document
from starcal.reductions import arc_length
from starcal.reductions.common import ReductionContext
from starcal.reductions.orientation import kabsch
from starcal.reductions.outliers import reject_iteratively

CTX = ReductionContext()
N_NIGHTS = 50
ENTRY_KEYS = {"index", "target", "residual_arcsec", "reason", "identified_as"}


def run(doc: dict, **options) -> dict:
    doc = copy.deepcopy(doc)
    doc["options"] = {**doc.get("options", {}), **options}
    return arc_length.reduce(parse_document(doc), CTX)


def clean_delta_without(clean: dict, index: int) -> float:
    """The clean night's Δ over the pairs that do not use sighting ``index``."""
    keep = [p for p in clean["pairs"] if index not in p["star_sightings"] + p["polaris_sightings"]]
    return float(np.mean([p["d_minus_k_arcsec"] for p in keep]))


def check(clean: dict, bad: dict, blunder) -> list[str]:
    problems = []
    named = {e["index"] for e in bad["rejected"]}
    if named != {blunder.index}:
        problems.append(f"rejected {sorted(named)}, not [{blunder.index}]")
    ids = {(e["identified_as"] or {}).get("hip") for e in bad["rejected"]}
    if ids != {blunder.hip}:
        problems.append(f"identified as {ids}, read HIP {blunder.hip}")
    err = abs(bad["pointing_error_arcsec"] - clean_delta_without(clean, blunder.index))
    if not err < 0.05:
        problems.append(f"Δ off the clean night's by {err:.3f}\"")
    return problems


def test_fifty_random_nights_blunder_rejected_named_and_delta_unchanged():
    failures = []
    for seed in range(N_NIGHTS):
        night = make_night(seed, blunders=("star", "polaris"))
        clean = run(night.doc)
        assert clean["rejected"] == [] and clean["n_rejected_pairs"] == 0, seed  # no false alarm
        for kind, blunder in night.blunders.items():
            assert 1.0 <= blunder.sep_deg <= 4.0
            bad = run(blunder.doc)
            failures += [f"seed {seed} {kind}: {p}" for p in check(clean, bad, blunder)]
            if seed < 5:  # what the protection is for (bench/arc_blunders.py: every night)
                unprotected = run(blunder.doc, reject_outliers=False)
                assert abs(unprotected["pointing_error_arcsec"] - clean["pointing_error_arcsec"]) > 1.0
    assert failures == []


@pytest.mark.parametrize("hip,name", [(85822, "Yildun (δ UMi)"), (84535, "λ UMi")])
def test_wrong_polaris_is_named_and_spoils_only_its_pairs(hip, name):
    night = make_night(7, blunders=("polaris",), blunder_hip={"polaris": hip})
    blunder = night.blunders["polaris"]
    clean, bad = run(night.doc), run(blunder.doc)
    assert check(clean, bad, blunder) == []
    (entry,) = bad["rejected"]
    assert set(entry) == ENTRY_KEYS
    assert entry["target"] == "HIP 11767" and entry["identified_as"]["hip"] == hip
    assert abs(entry["identified_as"]["residual_arcsec"]) < 10.0
    assert "Polaris" in entry["reason"] or "HIP 11767" in entry["reason"]
    spoiled = [p for p in clean["pairs"] if blunder.index in p["polaris_sightings"]]
    assert len(spoiled) == bad["n_rejected_pairs"] == 2  # bracketed: the star before and after
    stars = {p["star_sightings"][0] for p in spoiled}
    assert {p["star_sightings"][0] for p in bad["rejected_pairs"]} == stars
    assert bad["n_pairs"] == clean["n_pairs"] - 2


def test_rejected_pair_stays_out_of_sigma_faces_and_research_fit():
    night = make_night(3, blunders=("star",), options={"fit_pointing_terms": ["IE"]})
    blunder = night.blunders["star"]
    clean, bad = run(night.doc), run(blunder.doc)
    keep = [p for p in clean["pairs"] if blunder.index not in p["star_sightings"]]
    diff = np.array([p["d_minus_k_arcsec"] for p in keep])
    assert bad["sigma_arcsec"] == pytest.approx(np.std(diff, ddof=1), abs=1e-6)
    assert bad["pointing_fit"]["n_pairs"] == bad["n_pairs"] == len(keep)
    assert bad["pointing_fit"]["terms"]["IE"] == pytest.approx(clean["pointing_fit"]["terms"]["IE"], abs=1.0)
    assert abs(bad["pointing_fit"]["terms"]["IE"] + night.ie_arcsec) < 3.0  # ideal = raw + Δ
    (row,) = bad["rejected_pairs"]
    assert row["star_sightings"] == [blunder.index] and abs(row["residual_arcsec"]) > 1000.0
    assert row["rejected"] is True and row["reason"] == bad["rejected"][0]["reason"]
    assert all(blunder.index not in p["star_sightings"] for p in bad["pairs"])
    assert any("rejected as wrong stars" in w for w in bad["warnings"])


def test_faces_night_rejects_both_faces_of_the_wrong_unit():
    night = make_night(12, faces=True, n_pairs=8, blunders=("star",))
    blunder = night.blunders["star"]
    bad = run(blunder.doc)
    # the unit's face-left and face-right sightings (the wrong star read on both faces)
    assert [e["index"] for e in bad["rejected"]] == [blunder.index, blunder.index + 1]
    assert {(e["identified_as"] or {}).get("hip") for e in bad["rejected"]} == {blunder.hip}
    for face in ("L", "R"):
        assert bad["faces"][face]["n_pairs"] == 7


def test_classic_mode_rejects_by_the_arc_rule_without_naming():
    night = make_night(5, blunders=("star",), options={"mode": "classic"})
    blunder = night.blunders["star"]
    bad = run(blunder.doc)
    assert [e["index"] for e in bad["rejected"]] == [blunder.index]
    assert bad["rejected"][0]["identified_as"] is None
    assert "classic mode" in bad["rejected"][0]["reason"]
    assert bad["n_pairs"] == run(night.doc)["n_pairs"] - 1


def test_classic_mode_blames_a_bracketing_polaris_whose_pairs_all_fall():
    night = make_night(5, blunders=("polaris",), options={"mode": "classic"})
    blunder = night.blunders["polaris"]
    bad = run(blunder.doc)
    assert [e["index"] for e in bad["rejected"]] == [blunder.index]
    assert bad["n_rejected_pairs"] == 2 and "wrong Polaris" in bad["rejected"][0]["reason"]


def test_options_switch_off_and_validate():
    night = make_night(9, blunders=("star",))
    off = run(night.blunders["star"].doc, reject_outliers=False)
    assert off["rejected"] == [] and off["outlier_rule"].startswith("none")
    assert run(night.doc)["options"]["reject_sigma"] == 8.0
    for bad in ({"reject_outliers": "yes"}, {"reject_sigma": 1.0}, {"max_gap_s": -1}):
        with pytest.raises(InputError) as info:
            run(night.doc, **bad)
        assert info.value.problems[0].field == f"options.{next(iter(bad))}"


def test_gap_guard_warns_per_unbracketed_pair_beyond_max_gap():
    night = make_night(14, n_pairs=6, gap_s=(1200.0, 1620.0), options={"pairing": "preceding"})
    rep = run(night.doc)
    gaps = [p["dt_s"] for p in rep["pairs"]]
    assert all(1200.0 <= g <= 1620.0 for g in gaps)
    assert [p["over_max_gap"] for p in rep["pairs"]] == [True] * 6
    warned = [w for w in rep["warnings"] if "options.max_gap_s = 324 s" in w]
    assert len(warned) == 6 and all("drift" in w for w in warned)
    assert not [w for w in run(night.doc, max_gap_s=1700.0)["warnings"] if "max_gap_s" in w]
    short = run(make_night(14, n_pairs=6, gap_s=(30.0, 300.0), options={"pairing": "preceding"}).doc)
    assert not any(p["over_max_gap"] for p in short["pairs"])
    bracketed = run(make_night(14, n_pairs=6, gap_s=(1200.0, 1620.0), options={"bracket_max_s": 4000.0}).doc)
    assert [p["pairing"] for p in bracketed["pairs"]] == ["bracketed"] * 5 + ["preceding"]
    assert [p["over_max_gap"] for p in bracketed["pairs"]] == [False] * 5 + [True]


def _rodrigues(axis, angle):
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * kx + (1 - np.cos(angle)) * kx @ kx


def test_kabsch_recovers_an_explicit_rotation():
    rng = np.random.default_rng(4)
    u = rng.normal(size=(30, 3))
    u /= np.linalg.norm(u, axis=1)[:, None]
    rot = _rodrigues([0.3, -1.0, 0.2], np.radians(0.7))
    assert np.max(np.abs(kabsch(u, u @ rot.T) - rot)) < 1e-14


def test_robust_rule_rejects_the_blunder_and_nothing_else():
    rng = np.random.default_rng(2)
    x = np.linspace(-1, 1, 40)
    y = 3.0 + 2.0 * x + rng.normal(0, 1.0, x.size)
    y[[7, 20]] += [40.0, -25.0]
    fit = reject_iteratively(y, np.column_stack([np.ones_like(x), x]), 5.0)
    assert sorted(r.row for r in fit.rejections) == [7, 20]
    assert 0.7 < fit.scale < 1.3
