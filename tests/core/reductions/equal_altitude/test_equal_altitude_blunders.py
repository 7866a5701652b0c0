"""Wrong-star blunders in equal altitude: rejected as a star, named, the group kept (issue 11 §2).

Truth: tests/generators/equal_altitude_truth.wrong_star_night — random sites, dates, altitudes
and stars; one planned star's sightings are atco13 readings of a catalog neighbour 1–4° away,
entered under the planned name. The reference is the same night reduced without that star.
"""

from __future__ import annotations

import numpy as np
import pytest
from generators import equal_altitude_truth as gen
from starcal.exchange import parse_document
from starcal.reductions.common import ReductionContext
from starcal.reductions.equal_altitude import reduce

N_NIGHTS = 50
CTX = ReductionContext()
REJECTED_KEYS = {"index", "target", "residual_arcsec", "reason", "identified_as"}


def run(doc: dict) -> dict:
    return reduce(parse_document(doc), CTX)


@pytest.fixture(scope="module")
def nights() -> list[tuple]:
    out = []
    for seed in range(N_NIGHTS):
        doc, wrong, _truth = gen.wrong_star_night(seed)
        out.append((doc, wrong, run(doc), run(gen.without(doc, wrong.indices))))
    return out


def test_wrong_star_rejected_as_a_star_over_random_nights(nights):
    far, all_rejected, few_others, named = [], 0, 0, 0
    for _doc, wrong, rep, ref in nights:
        rejected = {r["index"]: r for r in rep["rejected"]}
        others = set(rejected) - set(wrong.indices)
        all_rejected += set(wrong.indices) <= set(rejected)
        few_others += len(others) <= 3
        # personal equation within 0.5 sigma of the solution without that star
        far.append(abs(rep["personal_equation_s"] - ref["personal_equation_s"])
                   / ref["sigma_personal_equation_s"])
        ident = [rejected[i]["identified_as"] for i in wrong.indices if i in rejected]
        named += bool(ident) and all(x is not None and x["hip"] == wrong.sighted_hip for x in ident)
        assert rep["groups"][0]["used_in_point"] and not rep["groups"][0]["rejected_group"]
    assert max(far) < 0.5
    assert all_rejected == N_NIGHTS and few_others == N_NIGHTS
    assert named == N_NIGHTS  # the neighbour sighted is named in every night
    seps = [w.separation_deg for _d, w, _r, _f in nights]
    assert min(seps) >= 1.0 and max(seps) <= 4.0 and max(seps) - min(seps) > 2.0  # the range is covered


def test_rejection_entries_shape_and_star_report(nights):
    _doc, wrong, rep, _ref = nights[0]
    assert all(set(r) == REJECTED_KEYS for r in rep["rejected"])
    star_rows = [r for r in rep["rejected"] if r["index"] in wrong.indices]
    assert len(star_rows) == len(wrong.indices) and rep["n_rejected"] == len(rep["rejected"])
    ident = star_rows[0]["identified_as"]
    assert set(ident) == {"hip", "name", "residual_arcsec"} and ident["hip"] == wrong.sighted_hip
    # the neighbour explains the readings to the noise level (1-2" here)
    assert ident["residual_arcsec"] < 3 * rep["groups"][0]["unit_weight_rms_arcsec"]
    assert "wrong star" in star_rows[0]["reason"]
    g = rep["groups"][0]
    assert g["n_stars_rejected"] == 1
    star = next(s for s in g["stars"] if s["hip"] == wrong.planned_hip)
    assert star["rejected_as_star"] and star["n_used"] == 0
    assert star["identified_as"]["hip"] == wrong.sighted_hip
    per_group = {r["index"] for r in g["rejected"]}
    assert per_group == {r["index"] for r in rep["rejected"]}
    assert any(f"HIP {wrong.sighted_hip}" in w for w in rep["warnings"])
    assert "leave one star out" in rep["outlier_rule"]


def test_without_the_robust_start_one_wrong_star_can_drag_the_group():
    """The failure of issue 11 (seed 17 of the generator): the 3σ rule alone rejects nothing."""
    doc, wrong, _truth = gen.wrong_star_night(17)
    ref = run(gen.without(doc, wrong.indices))
    naive = run({**doc, "options": {"reject_stars": False}})
    robust = run(doc)
    assert abs(naive["personal_equation_s"] - ref["personal_equation_s"]) > 1.0  # seconds off
    assert not set(wrong.indices) <= {r["index"] for r in naive["rejected"]}
    assert robust["personal_equation_s"] == pytest.approx(ref["personal_equation_s"], abs=1e-6)


def test_clean_nights_reject_no_star(nights):
    """The reference nights (no wrong star) keep every star: the star test is no false alarm."""
    assert sum(ref["groups"][0]["n_stars_rejected"] for *_x, ref in nights) == 0
    rates = np.array([ref["n_rejected"] / ref["n_sightings"] for *_x, ref in nights])
    assert rates.mean() < 0.01


def test_unexplained_rejected_star_is_not_identified():
    """A star read with a 300" blunder on every sighting is rejected; no neighbour explains it."""
    doc, wrong, _truth = gen.wrong_star_night(3)
    planned = f"HIP {wrong.planned_hip}"
    clean = gen.without(doc, wrong.indices)
    victim = clean["sightings"][0]["target"]
    assert victim != planned
    rows = [i for i, s in enumerate(clean["sightings"]) if s["target"] == victim]
    for i in rows:
        clean["sightings"][i] = {**clean["sightings"][i],
                                 "elevation_deg": clean["sightings"][i]["elevation_deg"] + 300 / 3600}
    rep = run(clean)
    got = {r["index"]: r for r in rep["rejected"]}
    assert set(rows) <= set(got)
    assert all(got[i]["identified_as"] is None for i in rows)
    assert any("no catalog star near it explains them" in w for w in rep["warnings"])
