"""The per-pair time tolerance: exact (checked with erfa.seps), the paper's rule where it holds."""

from __future__ import annotations

import erfa
import numpy as np
import pytest
from generators.arc_truth import make_night
from starcal.astro.spherical import ARCSEC_PER_RAD
from starcal.exchange import parse_document
from starcal.reductions import arc_length
from starcal.reductions.common import ReductionContext
from starcal.reductions.tolerance import OMEGA_RAD_S, PAPER_RULE_S, paper_rule_s, time_tolerance_s

RAD = np.radians
SOLAR_RATE_RAD_S = RAD(15.0) / 3600.0  # the paper's 15°/h


def arc_change_arcsec(dec0, dec1, h, x):
    """Independent: erfa.seps of Polaris (RA 0) and the star at ΔRA h, the sky turned by x."""
    return (erfa.seps(0.0, dec0, h - x, dec1) - erfa.seps(0.0, dec0, h, dec1)) * ARCSEC_PER_RAD


@pytest.mark.parametrize("h_deg", [0.0, 180.0])
def test_paper_rule_reproduced_on_polaris_hour_circle(h_deg):
    # the paper: δ0 = 89° (its Polaris), a star on the equator, ΔRA = 0° or 180°
    t1 = time_tolerance_s(RAD(89.0), 0.0, RAD(h_deg), 1.0, 1)
    t05 = time_tolerance_s(RAD(89.0), 0.0, RAD(h_deg), 0.5, 1)
    # the paper turns the angle into time at 15°/h; with the same rate the two agree closely
    assert t1 * OMEGA_RAD_S / SOLAR_RATE_RAD_S == pytest.approx(paper_rule_s(1.0), abs=0.5)
    assert t05 * OMEGA_RAD_S / SOLAR_RATE_RAD_S == pytest.approx(paper_rule_s(0.5), abs=0.5)
    assert round(paper_rule_s(1.0)) == PAPER_RULE_S["tolerance_1as_s"] == 5 * 60 + 24
    assert round(paper_rule_s(0.5)) == PAPER_RULE_S["tolerance_05as_s"] == 3 * 60 + 49
    assert t1 == pytest.approx(324.0, abs=1.5) and t05 == pytest.approx(229.0, abs=1.5)


def test_where_the_paper_rule_fails():
    # Polaris' apparent declination in 1999 from ERFA (atci13: ICRS → CIRS, then to TETE)
    hip_ra, hip_dec = RAD(37.94614689), RAD(89.26413805)  # Hipparcos-2 ICRS, J1991.25
    ri, di, eo = erfa.atci13(hip_ra, hip_dec, 0, 0, 0.00754, 0, 2451179.5, 0.0)
    dec1999 = float(di)
    assert np.degrees(dec1999) == pytest.approx(89.26, abs=0.01)
    # on the hour circle the paper's rule is safe (the true tolerance is longer) ...
    assert time_tolerance_s(dec1999, 0.0, 0.0, 1.0, 1) > 360.0
    # ... at ΔRA = 90° Polaris crosses the arc at ω cos δ0: 1" in about 5 s, not 5 min 24 s
    t90 = time_tolerance_s(dec1999, 0.0, RAD(90.0), 1.0, 1)
    assert t90 == pytest.approx(1.0 / (OMEGA_RAD_S * np.cos(dec1999) * ARCSEC_PER_RAD), rel=0.01)
    assert t90 < 6.0 < PAPER_RULE_S["tolerance_1as_s"] / 50


def test_tolerance_is_exact_and_the_first_crossing():
    rng = np.random.default_rng(7)
    n = 400
    dec0 = RAD(rng.uniform(88.5, 89.6, n))
    dec1 = RAD(rng.uniform(-40.0, 85.0, n))
    h = rng.uniform(0, 2 * np.pi, n)
    h[:20] = rng.normal(0, 1e-4, 20)  # the second-order regime
    h[20:40] = np.pi + rng.normal(0, 1e-4, 20)
    s = rng.choice([-1.0, 1.0], n)
    for eps in (1.0, 0.5):
        u = time_tolerance_s(dec0, dec1, h, eps, s) * OMEGA_RAD_S
        assert np.all(np.isfinite(u))
        assert np.allclose(np.abs(arc_change_arcsec(dec0, dec1, h, s * u)), eps, atol=1e-6)
        for frac in (0.2, 0.6, 0.95, 0.999):
            assert np.all(np.abs(arc_change_arcsec(dec0, dec1, h, s * u * frac)) < eps)
    # either way (compensated mode: a clock error of either sign) = the smaller of the two
    both = time_tolerance_s(dec0, dec1, h, 1.0, 0)
    assert np.allclose(both, np.minimum(time_tolerance_s(dec0, dec1, h, 1.0, 1),
                                        time_tolerance_s(dec0, dec1, h, 1.0, -1)))


def test_compensated_pairs_flag_a_clock_too_coarse_for_them():
    night = make_night(70, n_pairs=8)
    ctx = ReductionContext()
    fine = arc_length.reduce(parse_document(night.doc), ctx)
    assert all(p["within_tolerance"] for p in fine["pairs"])  # 1 s against tolerances of ≥ 5 s
    coarse = arc_length.reduce(parse_document({**night.doc, "options": {"time_uncertainty_s": 20.0}}), ctx)
    flags = [p["within_tolerance"] for p in coarse["pairs"]]
    tol = [p["tolerance_1as_s"] for p in coarse["pairs"]]
    assert flags == [t >= 20.0 for t in tol] and False in flags
    assert coarse["provenance"]["time_uncertainty_s"] == 20.0
