"""Monte Carlo over 200 independent nights: the formal errors match the scatter.

One group a night: the group's formal σλ against the scatter of λ. Two groups (two nights
in one document): eq. 9 then has one degree of freedom, so the point's headline σ is the
formal error of the mean, and its pulls are N(0, 1) where eq. 9's are heavy-tailed.
"""

from __future__ import annotations

from datetime import UTC, datetime, timedelta

import numpy as np
import pytest
from generators import equal_altitude_truth as gen
from starcal.exchange import parse_document
from starcal.reductions.common import ReductionContext
from starcal.reductions.equal_altitude import reduce

SIDEREAL = 1.00273781191135448
N_NIGHTS = 200
TRUTH = gen.Truth()
CTX = ReductionContext()


@pytest.fixture(scope="module")
def nights() -> list[dict]:
    docs = []
    for k in range(N_NIGHTS):
        # small nights (8 stars × 6 sightings) on different dates and sidereal times
        start = datetime(2023, 1, 3, 11, 0, tzinfo=UTC) + timedelta(days=2 * k, minutes=(53 * k) % 420)
        docs.append(gen.make_document(TRUTH, [start], seed=1000 + k, n_stars=8, per_star=6))
    return docs


def test_formal_longitude_error_matches_scatter(nights):
    err_s, sigma_s, err_lat, sigma_lat = [], [], [], []
    for doc in nights:
        rep = reduce(parse_document(doc), CTX)
        g = rep["groups"][0]
        err_s.append(rep["personal_equation_s"] - SIDEREAL * TRUTH.tau_s)
        sigma_s.append(g["sigma_longitude_s"])
        err_lat.append(rep["latitude_difference_arcsec"])
        sigma_lat.append(g["sigma_latitude_arcsec"])
    err_s, sigma_s = np.array(err_s), np.array(sigma_s)
    formal = float(np.sqrt(np.mean(sigma_s**2)))
    empirical = float(np.std(err_s, ddof=1))
    print(f"sigma_longitude_s formal {formal:.5f} empirical {empirical:.5f} ratio {formal / empirical:.3f}")
    assert abs(formal / empirical - 1.0) < 0.15
    # unbiased: the mean error is within 3 standard errors of zero
    assert abs(err_s.mean()) < 3 * empirical / np.sqrt(N_NIGHTS)
    # normalised errors behave like N(0, 1), latitude too
    z = err_s / sigma_s
    assert abs(np.std(z) - 1.0) < 0.15
    zl = np.array(err_lat) / np.array(sigma_lat)
    assert abs(np.std(zl) - 1.0) < 0.15 and abs(zl.mean()) < 3 / np.sqrt(N_NIGHTS)


def test_two_groups_headline_sigma_is_the_formal_error(nights):
    z_head, z_eq9, z_lat = [], [], []
    for a, b in zip(nights[0::2], nights[1::2], strict=True):
        doc = {**a, "options": {"keep_failed_groups": True},  # small groups fail the grade's σ rules
               "sightings": [{**s, "group": "1"} for s in a["sightings"]]
               + [{**s, "group": "2"} for s in b["sightings"]]}
        rep = reduce(parse_document(doc), CTX)
        p = rep["point"]
        assert p["n_groups_used"] == 2 and rep["sigma_kind"] == "formal" == p["sigma_kind"]
        assert rep["sigma_personal_equation_s"] == p["formal_sigma_longitude_s"]
        err = rep["personal_equation_s"] - SIDEREAL * TRUTH.tau_s
        z_head.append(err / rep["sigma_personal_equation_s"])
        z_eq9.append(err / p["eq9_sigma_longitude_s"])
        z_lat.append(rep["latitude_difference_arcsec"] / rep["sigma_latitude_arcsec"])
    z_head, z_eq9, n = np.array(z_head), np.array(z_eq9), len(z_head)
    print(f"2 groups, {n} points: pull std formal {np.std(z_head):.2f}, eq. 9 {np.std(z_eq9):.2f}; "
          f"|pull| > 3: formal {np.mean(np.abs(z_head) > 3):.1%}, eq. 9 {np.mean(np.abs(z_eq9) > 3):.1%}")
    # the formal error of the mean is honest (std error of a std over 100 points: 0.07)
    assert abs(np.std(z_head) - 1.0) < 0.2 and abs(np.std(z_lat) - 1.0) < 0.2
    assert np.mean(np.abs(z_head) > 3) < 0.03
    # eq. 9 with one degree of freedom (Student t1: P(|t| > 3) = 20 %) would not be
    assert np.mean(np.abs(z_eq9) > 3) > 0.08


def test_three_groups_use_eq9():
    start = datetime(2023, 5, 3, 12, 0, tzinfo=UTC)
    doc = gen.make_document(TRUTH, [start + timedelta(days=d) for d in (0, 1, 2)], seed=77, n_stars=8,
                            per_star=6, options={"keep_failed_groups": True})
    rep = reduce(parse_document(doc), CTX)
    p = rep["point"]
    assert p["n_groups_used"] == 3 and p["sigma_kind"] == "eq9"
    dev = np.array([d["longitude_s"] for d in p["deviations"]])
    assert rep["sigma_longitude_s"] == pytest.approx(np.sqrt((dev**2).sum() / 6), abs=1e-5)  # dev rounded
    assert not any("formal errors of the mean" in w for w in rep["warnings"])
