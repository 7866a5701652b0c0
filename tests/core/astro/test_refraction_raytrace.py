"""The ray-traced refraction against SLALIB's own sla_REFRO and its published test value."""

from __future__ import annotations

import math

import numpy as np
import pytest
from generators import slalib_refraction as sla
from starcal.astro import refraction as two_term
from starcal.astro import refraction_raytrace as rt
from starcal.astro.refraction import Meteo
from starcal.astro.refraction_model import RefractionModel
from starcal.astro.spherical import ARCSEC_PER_RAD


def random_conditions(n: int, seed: int, el_range_deg=(5.0, 90.0)):
    rng = np.random.default_rng(seed)
    return dict(
        el=np.radians(rng.uniform(*el_range_deg, n)),
        p=rng.uniform(550.0, 1050.0, n), t=rng.uniform(-30.0, 40.0, n), rh=rng.uniform(0.0, 1.0, n),
        wl=rng.uniform(0.3, 2.0, n), h=rng.uniform(-100.0, 5000.0, n),
        lat=rng.uniform(-1.5, 1.5, n), tlr=rng.uniform(0.004, 0.009, n))


def test_matches_sla_refro_on_random_conditions_down_to_5_degrees():
    c = random_conditions(1500, seed=3)
    mine = rt.refraction_of_observed_rad(c["el"], Meteo(c["p"], c["t"], c["rh"], c["wl"]), c["h"], c["lat"],
                                         c["tlr"])
    truth = sla.refraction_rad(c["el"], c["p"], c["t"], c["rh"], c["wl"], c["h"], c["lat"], c["tlr"])
    err_arcsec = np.abs(mine - truth) * ARCSEC_PER_RAD
    print(f"ray trace vs sla_REFRO, 1500 random cases 5-90°: worst {err_arcsec.max():.1e}\"")
    assert err_arcsec.max() < 1e-4  # the brief asks 0.05"
    assert truth.max() * ARCSEC_PER_RAD > 500  # the sample reaches the low stars


def test_matches_sla_refro_below_the_default_minimum():
    c = random_conditions(300, seed=4, el_range_deg=(0.0, 5.0))
    mine = rt.refraction_of_observed_rad(c["el"], Meteo(c["p"], c["t"], c["rh"], c["wl"]), c["h"], c["lat"],
                                         c["tlr"])
    truth = sla.refraction_rad(c["el"], c["p"], c["t"], c["rh"], c["wl"], c["h"], c["lat"], c["tlr"])
    assert np.max(np.abs(mine - truth)) * ARCSEC_PER_RAD < 1e-3


def test_published_sla_refro_test_value():
    """SLALIB's test program (sla_TEST, as Starlink PAL's t_refro): ZD 1.4 rad, 3456.7 m, 280 K,
    678.9 hPa, RH 0.9, 0.55 µm, latitude −0.3 rad, 0.006 K/m → 0.00106715763018568 rad."""
    ref = rt.refraction_of_observed_rad(math.pi / 2 - 1.4, Meteo(678.9, 280.0 - 273.15, 0.9, 0.55), 3456.7,
                                        -0.3, 0.006)
    assert ref == pytest.approx(0.00106715763018568, abs=1e-11)


def test_standard_atmosphere_values_at_low_elevations():
    """The table of docs/refraction.md: sla_REFRO at 1013.25 hPa, 15 °C, RH 0.5, 0.55 µm, 45°."""
    el = np.radians([5.0, 7.0, 10.0, 15.0, 20.0, 45.0])
    mine = rt.refraction_of_observed_rad(el, Meteo(1013.25, 15.0, 0.5, 0.55)) * ARCSEC_PER_RAD
    truth = sla.refraction_rad(el, 1013.25, 15.0, 0.5) * ARCSEC_PER_RAD
    np.testing.assert_allclose(mine, truth, atol=1e-5)
    standard = Meteo(1013.25, 15.0, 0.5, 0.55)
    deficit = truth - two_term.refraction_of_observed_rad(el, standard) * ARCSEC_PER_RAD
    assert deficit[0] == pytest.approx(23.3, abs=0.05) and deficit[2] == pytest.approx(0.67, abs=0.01)


@pytest.mark.parametrize("el_range_deg,round_trip_arcsec", [((5.0, 90.0), 1e-5), ((0.0, 5.0), 1e-4)])
def test_inverse_is_sla_refro_inverted_to_1_mas(el_range_deg, round_trip_arcsec):
    c = random_conditions(300, seed=5, el_range_deg=el_range_deg)
    meteo = Meteo(c["p"], c["t"], c["rh"], c["wl"])
    el_true = c["el"] - sla.refraction_rad(c["el"], c["p"], c["t"], c["rh"], c["wl"], c["h"], c["lat"],
                                           c["tlr"])
    el_obs = rt.refract_rad(el_true, meteo, c["h"], c["lat"], c["tlr"])
    truth = sla.refract_rad(el_true, c["p"], c["t"], c["rh"], c["wl"], c["h"], c["lat"], c["tlr"])
    err_mas = np.abs(el_obs - truth) * ARCSEC_PER_RAD * 1e3
    print(f"ray-trace inverse vs sla_REFRO inverted, {el_range_deg}: worst {err_mas.max():.1e} mas")
    assert err_mas.max() < 1.0
    back = rt.unrefract_rad(el_obs, meteo, c["h"], c["lat"], c["tlr"])
    # the round trip: what the fixed point leaves, q/(1 - q) of its last step below 0.2 mas
    assert np.max(np.abs(back - el_true)) * ARCSEC_PER_RAD < round_trip_arcsec


def test_scalars_and_arrays_broadcast():
    el = np.radians([10.0, 30.0])
    both = rt.refraction_of_observed_rad(el, Meteo(np.array([900.0, 1000.0]), 10.0))
    one = rt.refraction_of_observed_rad(el[1], Meteo(1000.0, 10.0))
    assert both.shape == (2,) and np.ndim(one) == 0 and both[1] == pytest.approx(float(one), rel=1e-14)


@pytest.mark.parametrize("name", ["two_term", "raytrace"])
def test_model_uncertainty_against_sla_refro(name):
    el = np.radians([5.0, 8.0, 12.0])
    meteo = Meteo(850.0, -5.0, 0.3, 0.55)
    model = RefractionModel(name, height_m=1500.0, latitude_deg=40.0)
    u = model.uncertainty_rad(el, meteo) * ARCSEC_PER_RAD
    site = dict(height_m=1500.0, latitude_rad=math.radians(40.0))
    traced = sla.refraction_rad(el, 850.0, -5.0, 0.3, **site)
    if name == "two_term":
        truth = np.abs(traced - two_term.refraction_of_observed_rad(el, meteo))
    else:
        truth = np.abs(sla.refraction_rad(el, 850.0, -5.0, 0.3, lapse_rate_k_m=0.0055, **site) - traced)
    np.testing.assert_allclose(u, truth * ARCSEC_PER_RAD, atol=1e-4)
    assert u[0] > u[1] > u[2] > 0
