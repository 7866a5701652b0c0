"""The arc-length plan's ephemeris: a regular grid of topocentric unrefracted Az/El from which
4-point Lagrange interpolation reproduces the compensated mode's theory (astropy/ERFA observed
places with zero pressure) at any instant of the window to < 0.001"."""

from __future__ import annotations

import numpy as np
import pytest
from astropy.time import Time, TimeDelta
from starcal.astro import Site
from starcal.astro.places import observed_places
from starcal.astro.refraction import DEFAULT_WAVELENGTH_UM, standard_atmosphere
from starcal.astro.spherical import ARCSEC_PER_RAD, arc_rad
from starcal.astro.stars import resolve_targets
from starcal.planning import (
    EPHEMERIS_MARGIN_S,
    EPHEMERIS_STEP_S,
    POLARIS_HIP,
    ArcPlanOptions,
    arc_ephemeris,
    plan_arc_length,
)

SITE = Site(40.0, 116.3, 50.0)
START = Time("2026-12-14T13:00:00", scale="utc")


@pytest.fixture(scope="module")
def plan():
    return plan_arc_length(SITE, START, ArcPlanOptions(n_stars=10, max_mag=4.5))


def lagrange4(track: dict, eph: dict, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The tablet's interpolation (frontend/js/arcmath.js directionAt), in numpy."""
    az, el = np.radians(track["azimuth_deg"]), np.radians(track["elevation_deg"])
    v = np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], axis=-1)
    x = np.asarray(t_s) / eph["step_s"]
    j = np.clip(np.floor(x).astype(int) - 1, 0, az.size - 4)
    u = x - j
    w = [-(u - 1) * (u - 2) * (u - 3) / 6, u * (u - 2) * (u - 3) / 2,
         -u * (u - 1) * (u - 3) / 2, u * (u - 1) * (u - 2) / 6]
    p = sum(w[k][:, None] * v[j + k] for k in range(4))
    return np.mod(np.arctan2(p[:, 1], p[:, 0]), 2 * np.pi), np.arctan2(p[:, 2], np.hypot(p[:, 0], p[:, 1]))


def test_plan_carries_the_ephemeris_of_polaris_and_every_planned_star(plan):
    eph = plan["ephemeris"]
    assert [t["target"] for t in eph["targets"]] == ["Polaris"] + [s["target"] for s in plan["stars"]]
    assert eph["targets"][0]["hip"] == POLARIS_HIP
    assert eph["step_s"] == EPHEMERIS_STEP_S
    span = (eph["n_times"] - 1) * eph["step_s"]
    assert span >= plan["window_s"] + 2 * EPHEMERIS_MARGIN_S
    assert eph["start_utc"] == "2026-12-14T12:30:00.000Z"
    assert eph["start_unix_ms"] == pytest.approx(Time("2026-12-14T12:30:00").unix * 1000, abs=1e-3)
    for t in eph["targets"]:
        assert len(t["azimuth_deg"]) == len(t["elevation_deg"]) == eph["n_times"]
    ref = eph["refraction"]
    p, tc = standard_atmosphere(SITE.height_m)
    assert ref["wavelength_um"] == DEFAULT_WAVELENGTH_UM
    assert ref["standard_pressure_hpa"] == pytest.approx(float(p), abs=1e-6)
    assert ref["standard_temperature_c"] == pytest.approx(float(tc), abs=1e-6)
    assert ref["standard_relative_humidity"] == 0.5
    prov = eph["provenance"]
    assert prov["catalog"]["name"] == "hipparcos2"
    assert {"source", "predicted", "dut1_s"} <= set(prov["eop"])
    # the grid nodes are the direct observed places (zero pressure) at the node instants
    t0 = Time(eph["start_utc"].rstrip("Z"), scale="utc")
    star = resolve_targets([plan["stars"][0]["target"]])
    nodes = np.array([0, 7, eph["n_times"] - 1])
    op = observed_places(star.take(np.zeros(nodes.size, int)),
                         t0 + TimeDelta(nodes * eph["step_s"], format="sec"), SITE)
    track = eph["targets"][1]
    az = np.radians(np.array(track["azimuth_deg"])[nodes])
    el = np.radians(np.array(track["elevation_deg"])[nodes])
    err = arc_rad(az, el, op.azimuth_rad, op.elevation_unrefracted_rad) * ARCSEC_PER_RAD
    assert err.max() < 1e-5


def test_lagrange_interpolation_reproduces_observed_places_off_grid(plan):
    eph = plan["ephemeris"]
    t0 = Time(eph["start_utc"].rstrip("Z"), scale="utc")
    span = (eph["n_times"] - 1) * eph["step_s"]
    rng = np.random.default_rng(20261214)
    n = 40
    names = [t["target"] for t in eph["targets"]]
    stars = resolve_targets(names)
    # random instants anywhere on the grid (the first and last intervals included), never on a node
    t_s = rng.uniform(0.0, span, (len(names), n))
    t_s[:, 0] = rng.uniform(0.0, eph["step_s"], len(names))
    t_s[:, 1] = span - rng.uniform(0.0, eph["step_s"], len(names))
    # independent truth: one direct observed-places call at exactly those instants
    truth = observed_places(stars.take(np.repeat(np.arange(len(names)), n)),
                            t0 + TimeDelta(t_s.ravel(), format="sec"), SITE)
    az_true = truth.azimuth_rad.reshape(len(names), n)
    el_true = truth.elevation_unrefracted_rad.reshape(len(names), n)
    worst = 0.0
    for i, track in enumerate(eph["targets"]):
        az, el = lagrange4(track, eph, t_s[i])
        err = arc_rad(az, el, az_true[i], el_true[i]) * ARCSEC_PER_RAD
        worst = max(worst, float(err.max()))
    print(f"ephemeris interpolation: worst {worst:.2e}\" over {len(names) * n} off-grid instants")
    assert worst < 0.001
    assert worst < 2e-5  # what 60 s steps give (values kept to 1e-9°)


def test_step_choice_a_five_minute_grid_would_not_do():
    """Why 60 s: at 300 s the same interpolation errs near 0.001", at 60 s a thousand times less."""
    stars = resolve_targets(["Polaris", "Capella", "Vega", "Deneb"])
    t_s = np.random.default_rng(3).uniform(0, 2 * 3600.0, (len(stars), 30))
    errs = {}
    for step in (60.0, 300.0):
        eph = arc_ephemeris(stars, SITE, START, 3600.0, step_s=step)
        t0 = Time(eph["start_utc"].rstrip("Z"), scale="utc")
        truth = observed_places(stars.take(np.repeat(np.arange(len(stars)), t_s.shape[1])),
                                t0 + TimeDelta(t_s.ravel(), format="sec"), SITE)
        az_t = truth.azimuth_rad.reshape(t_s.shape)
        el_t = truth.elevation_unrefracted_rad.reshape(t_s.shape)
        errs[step] = max(
            float((arc_rad(*lagrange4(tr, eph, t_s[i]), az_t[i], el_t[i]) * ARCSEC_PER_RAD).max())
            for i, tr in enumerate(eph["targets"]))
    assert errs[60.0] < 2e-5 < 1e-4 < errs[300.0]
