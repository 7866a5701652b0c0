"""The observing planners against independent computations (pyerfa atco13, closed forms)."""

from __future__ import annotations

import erfa
import numpy as np
import pytest
from astropy.time import Time, TimeDelta
from starcal.astro import Site
from starcal.astro.catalog import MAS_TO_RAD
from starcal.astro.eop import earth_orientation
from starcal.astro.spherical import ARCSEC_PER_RAD, EARTH_ROTATION_RAD_S
from starcal.astro.stars import star_by_hip
from starcal.errors import InputError
from starcal.planning import (
    ArcPlanOptions,
    EqualAltitudePlanOptions,
    plan_arc_length,
    plan_equal_altitude,
    untimed_tolerance_s,
)

SITE = Site(40.0, 116.3, 50.0)
START = Time("2026-12-14T13:00:00", scale="utc")


@pytest.fixture(scope="module")
def arc_plan():
    return plan_arc_length(SITE, START)


@pytest.fixture(scope="module")
def ea_plan():
    return plan_equal_altitude(SITE, START)


def _atco13_elevation_deg(hip: int, iso: str, site: Site, p_hpa: float, t_c: float) -> tuple[float, float]:
    """Observed (refracted) Az/El straight from erfa.atco13, independent of StarCal's astropy route."""
    star = star_by_hip(hip)
    cosd = np.cos(star.dec_rad)
    ra, dec, pmr, pmd, px, rv = erfa.pmsafe(
        star.ra_rad, star.dec_rad, star.pmra_cosdec_masyr * MAS_TO_RAD / cosd,
        star.pmdec_masyr * MAS_TO_RAD, star.parallax_mas / 1000.0, star.rv_kms,
        star.epoch_jd_tt, 0.0, 2451545.0, 0.0)
    t = Time(iso.rstrip("Z"), scale="utc")
    eo = earth_orientation(t)
    aob, zob, *_ = erfa.atco13(
        ra, dec, pmr, pmd, px, rv, t.jd1, t.jd2, float(np.ravel(eo.dut1_s)[0]),
        np.radians(site.longitude_deg), np.radians(site.latitude_deg), site.height_m,
        float(np.ravel(eo.xp_arcsec)[0]) / ARCSEC_PER_RAD, float(np.ravel(eo.yp_arcsec)[0]) / ARCSEC_PER_RAD,
        p_hpa, t_c, 0.5, 0.55)
    return float(np.degrees(aob[0])) % 360.0, 90.0 - float(np.degrees(zob[0]))


def test_equal_altitude_crossings_read_the_chosen_altitude(ea_plan):
    from starcal.astro.refraction import standard_atmosphere

    p, t = standard_atmosphere(SITE.height_m)
    stars = ea_plan["stars"]
    assert 12 <= len(stars) <= 16
    for s in stars:
        az, el = _atco13_elevation_deg(s["hip"], s["crossing_utc"], SITE, float(p), float(t))
        # the instrument set at 45° reads the star at the planned instant (< 1 s of sky motion)
        rate_deg_s = abs(s["elevation_rate_deg_min"]) / 60.0
        assert abs(el - 45.0) < rate_deg_s * 1.0, (s["target"], el)
        assert abs(((az - s["azimuth_deg"] + 180) % 360) - 180) < 0.01
        assert s["quadrant"] == ("NE", "SE", "SW", "NW")[int(az // 90)]


def test_equal_altitude_balance_window_and_spacing(ea_plan):
    stars = ea_plan["stars"]
    counts = ea_plan["quadrant_counts"]
    assert sum(counts.values()) == len(stars)
    assert min(counts.values()) >= 2, counts
    offsets = np.array([s["crossing_offset_s"] for s in stars])
    assert np.all((offsets >= 0) & (offsets <= 3600))
    assert np.all(np.diff(offsets) >= 150.0 - 0.1)
    # a star crossing tangentially near culmination would be useless: rates stay substantial
    max_rate = np.degrees(EARTH_ROTATION_RAD_S * np.cos(np.radians(SITE.latitude_deg))) * 60
    assert all(abs(s["elevation_rate_deg_min"]) >= 0.3 * max_rate for s in stars)


def test_untimed_tolerance_matches_the_linear_closed_form():
    """At ΔRA = 90° the arc changes at ω cos δ0 cos δ / sin d: tolerance = 1" / that rate."""
    dec0 = np.radians(89.37)
    dec = np.radians(np.array([10.0, 30.0, 50.0]))
    ra0, ra = 0.7, 0.7 + np.pi / 2
    tol = untimed_tolerance_s(ra0, dec0, np.full(3, ra), dec, 1.0)
    d = np.arccos(np.sin(dec0) * np.sin(dec))  # cos ΔRA = 0
    rate_arcsec_s = EARTH_ROTATION_RAD_S * np.cos(dec0) * np.cos(dec) / np.sin(d) * ARCSEC_PER_RAD
    assert np.all(np.abs(tol - 1.0 / rate_arcsec_s) <= 1.0)  # 1 s grid
    assert np.all(tol < 15)  # the paper's 5 min 24 s is far too long here


def test_untimed_tolerance_is_the_first_instant_over_the_limit():
    """Brute-force check with the papers' arccos formula on a grid of geometries."""
    rng = np.random.default_rng(3)
    dec0 = np.radians(89.25)  # Polaris in 1999, the paper's epoch
    ra = rng.uniform(0, 2 * np.pi, 20)
    dec = np.radians(rng.uniform(-20, 70, 20))
    tol = untimed_tolerance_s(0.0, dec0, ra, dec, 1.0)

    def arc(dt):
        c = np.sin(dec0) * np.sin(dec) + np.cos(dec0) * np.cos(dec) * np.cos(ra - EARTH_ROTATION_RAD_S * dt)
        return np.arccos(np.clip(c, -1, 1)) * ARCSEC_PER_RAD

    d0 = arc(0.0)
    for sign in (1, -1):
        assert np.all(np.abs(arc(sign * tol) - d0) <= 1.0 + 1e-3)
    over = np.maximum(np.abs(arc(tol + 1) - d0), np.abs(arc(-(tol + 1)) - d0))
    assert np.all((over > 1.0 - 1e-3) | (tol >= 1800))


def test_arc_plan_band_spread_and_tolerances(arc_plan):
    stars = arc_plan["stars"]
    assert len(stars) >= 10
    for s in stars:
        assert 15.0 <= s["elevation_start_deg"] <= 70.0 and 15.0 <= s["elevation_end_deg"] <= 70.0
        assert s["long_tolerance"] == (s["tolerance_1as_s"] >= 120.0)
        assert s["tolerance_05as_s"] <= s["tolerance_1as_s"]
    sectors = [int(s["azimuth_deg"] // 30) for s in stars]
    assert len(set(sectors)) == len(sectors)  # one star per 30° sector
    # the star's elevation at mid-window agrees with atco13 (unrefracted: zero pressure)
    s = stars[0]
    mid = (START + TimeDelta(1800.0, format="sec")).isot + "Z"
    az, el = _atco13_elevation_deg(s["hip"], mid, SITE, 0.0, 0.0)
    assert abs(el - s["elevation_deg"]) < 2e-3 and abs(((az - s["azimuth_deg"] + 180) % 360) - 180) < 2e-3
    seq = arc_plan["sequence"]
    assert [x["role"] for x in seq[:4]] == ["polaris", "star", "polaris", "star"]
    assert seq[-1]["role"] == "polaris"


def test_arc_plan_far_from_polaris_option():
    plan = plan_arc_length(SITE, START, ArcPlanOptions(far_from_polaris=True, n_stars=8, max_mag=4.5))
    assert plan["stars"]
    assert all(s["arc_from_polaris_deg"] > 90.0 for s in plan["stars"])


def test_bad_plan_input_names_the_field():
    with pytest.raises(InputError) as exc:
        plan_arc_length(Site(95.0, 0.0), START, ArcPlanOptions(min_elevation_deg=50, max_elevation_deg=20))
    fields = {p.field for p in exc.value.problems}
    assert {"site.latitude_deg", "min_elevation_deg"} <= fields
    with pytest.raises(InputError) as exc:
        plan_equal_altitude(SITE, START, EqualAltitudePlanOptions(altitude_deg=85.0))
    assert exc.value.field == "altitude_deg"
