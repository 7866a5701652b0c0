"""Robust control limits (standards/control.py) against a brute-force leave-one-out truth."""

from __future__ import annotations

import random
import statistics

import pytest
from starcal import reporting
from starcal.standards import control


def _truth(xs):
    """Median and 1.4826·MAD by the statistics module (independent of numpy)."""
    med = statistics.median(xs)
    return med, 1.482602218505602 * statistics.median([abs(x - med) for x in xs])


def test_robust_limits_match_statistics_module():
    rng = random.Random(3)
    xs = [rng.gauss(2.0, 0.7) for _ in range(31)]
    lim = control.robust_limits(xs)
    med, sig = _truth(xs)
    assert lim.median == pytest.approx(med, abs=1e-12) and lim.sigma == pytest.approx(sig, rel=1e-12)
    d = lim.to_dict()
    assert d["upper_3sigma"] == pytest.approx(med + 3 * sig)
    assert d["lower_2sigma"] == pytest.approx(med - 2 * sig)
    assert lim.n == 31 and lim.enough


@pytest.mark.parametrize("n", [2, 3, 9, 10, 257, 600])
def test_leave_one_out_never_uses_the_judged_value(n):
    rng = random.Random(n)
    xs = [rng.gauss(0, 1) for _ in range(n)]
    ref = [rng.random() < 0.8 for _ in range(n)]
    got = control.leave_one_out(xs, ref, min_reference=3)
    ref_values = [x for x, r in zip(xs, ref, strict=True) if r]
    for i, (x, r) in enumerate(zip(xs, ref, strict=True)):
        others = ([v for j, (v, rr) in enumerate(zip(xs, ref, strict=True)) if rr and j != i]
                  if r else ref_values)
        if not others:
            assert got[i].median is None
            continue
        med, sig = _truth(others)
        assert got[i].n == len(others)
        assert got[i].median == pytest.approx(med, abs=1e-12)
        assert got[i].sigma == pytest.approx(sig, rel=1e-12, abs=1e-15)
        assert got[i].enough == (len(others) >= 3)
        assert x is not None


def test_a_blunder_is_out_and_does_not_inflate_the_others_limits():
    rng = random.Random(11)
    clean = [rng.gauss(5.0, 0.5) for _ in range(20)]
    xs = clean[:10] + [-865.0] + clean[10:]  # a wrong-star night (Δ −865″)
    limits = control.leave_one_out(xs, [True] * len(xs))
    verdicts = [control.classify(x, lim) for x, lim in zip(xs, limits, strict=True)]
    assert verdicts[10] == "out"
    assert control.z_score(xs[10], limits[10]) < -1000
    # the clean nights' limits barely notice the blunder: σ̂ with it vs the clean σ̂ of the others
    for i in (0, 15):
        without = [x for j, x in enumerate(xs) if j not in (i, 10)]
        assert limits[i].sigma == pytest.approx(_truth(without)[1], rel=0.25)
    assert verdicts.count("out") == 1
    # a real 6σ shift of the pointing (8″ against 5 ± 0.5″) is out against the robust limits,
    # but "in" against mean ± 3σ of all nights (the old rule: the blunder inflates σ to ~190″)
    shifted = xs + [8.0]
    robust = control.leave_one_out(shifted, [True] * len(shifted))[-1]
    assert control.classify(8.0, robust) == "out"
    mean_sigma = reporting.control_limits(shifted)
    assert abs(8.0 - mean_sigma.mean) < 2 * mean_sigma.sigma


def test_not_enough_history_below_the_minimum():
    xs = [1.0, 1.1, 0.9, 1.05, 30.0]
    limits = control.leave_one_out(xs, [True] * 5, min_reference=8)
    assert {control.classify(x, lim) for x, lim in zip(xs, limits, strict=True)} == {control.NOT_ENOUGH}
    limits = control.leave_one_out(xs, [True] * 5, min_reference=4)
    assert control.classify(30.0, limits[4]) == "out" and control.classify(1.0, limits[0]) == "in"


def test_values_outside_the_reference_see_the_whole_reference():
    xs = [1.0, 2.0, 3.0, 4.0, 100.0]
    limits = control.leave_one_out(xs, [True, True, True, True, False], min_reference=3)
    assert limits[4].n == 4 and limits[4].median == 2.5
    assert control.classify(None, limits[0]) == "unknown"
    with pytest.raises(ValueError):
        control.leave_one_out([1.0], [True, False])
