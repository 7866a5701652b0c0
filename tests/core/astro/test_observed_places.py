"""Observed and apparent places against ERFA: SOFA/ERFA golden vectors and 1,000 random cases.

The reference path is pyerfa called directly (pmsafe → atco13 / atci13), independent of
StarCal's astropy route.
"""

from __future__ import annotations

import astropy.units as u
import erfa
import numpy as np
import pytest
from astropy.time import Time
from starcal.astro import Meteo, Site, apparent_places, observed_places
from starcal.astro.catalog import Catalog, propagate
from starcal.astro.eop import EopOverride, earth_orientation
from starcal.astro.spherical import ARCSEC_PER_RAD
from starcal.astro.stars import default_catalog

MAS_PER_RAD = ARCSEC_PER_RAD * 1000.0
J2000_TT = 2451545.0


def one_star(ra, dec, pr, pd, px_arcsec, rv, epoch=J2000_TT) -> Catalog:
    """A catalog row from ERFA-style inputs (pr = dRA/dt in rad/yr)."""
    a = lambda x: np.atleast_1d(np.asarray(x, dtype=float))  # noqa: E731
    return Catalog(
        name="test", hip=np.array([0]), ra_rad=a(ra), dec_rad=a(dec),
        pmra_cosdec_masyr=a(pr * np.cos(dec) * MAS_PER_RAD), pmdec_masyr=a(pd * MAS_PER_RAD),
        parallax_mas=a(px_arcsec * 1000.0), rv_kms=a(rv), mag=a(0.0), epoch_jd_tt=a(epoch),
    )


def test_atco13_golden_vector():
    """t_erfa_c.c t_atco13: pyerfa reproduces the C test vector, and StarCal reproduces both."""
    args = dict(rc=2.71, dc=0.174, pr=1e-5, pd=5e-6, px=0.1, rv=55.0)
    aob, zob, hob, dob, rob, eo = erfa.atco13(
        *args.values(), 2456384.5, 0.969254051, 0.1550675, -0.527800806, -1.2345856, 2738.0,
        2.47230737e-7, 1.82640464e-6, 731.0, 12.8, 0.59, 0.55,
    )
    assert aob == pytest.approx(0.9251774485485515207e-1, abs=1e-12)
    assert zob == pytest.approx(1.407661405256499357, abs=1e-12)
    assert hob == pytest.approx(-0.9265154431529724692e-1, abs=1e-12)
    assert dob == pytest.approx(0.1716626560072526200, abs=1e-12)
    assert rob == pytest.approx(2.710260453504961012, abs=1e-12)
    assert eo == pytest.approx(-0.003020548354802412839, abs=1e-14)

    star = one_star(ra=2.71, dec=0.174, pr=1e-5, pd=5e-6, px_arcsec=0.1, rv=55.0)
    utc = Time(2456384.5, 0.969254051, format="jd", scale="utc")
    override = EopOverride(0.1550675, 2.47230737e-7 * ARCSEC_PER_RAD, 1.82640464e-6 * ARCSEC_PER_RAD)
    site = Site(np.degrees(-1.2345856), np.degrees(-0.527800806), 2738.0)
    obs = observed_places(star, Time([utc]), site, Meteo(731.0, 12.8, 0.59, 0.55), override=override)
    # atco13 propagates with pmpx (linear), StarCal with pmsafe (rigorous): < 1 mas over 13 yr
    assert abs(erfa.anpm(obs.azimuth_rad[0] - 0.9251774485485515207e-1)) * np.sin(zob) * MAS_PER_RAD < 1.0
    assert abs(obs.elevation_rad[0] - (np.pi / 2 - 1.407661405256499357)) * MAS_PER_RAD < 1.0


def test_atci13_and_pmsafe_golden_vectors():
    ri, di, eo = erfa.atci13(2.71, 0.174, 1e-5, 5e-6, 0.1, 55.0, 2456165.5, 0.401182685)
    assert (ri, di, eo) == pytest.approx(
        (2.710121572968696744, 0.1729371367219539137, -0.002900618712657375647), abs=1e-12)
    out = erfa.pmsafe(1.234, 0.789, 1e-5, -2e-5, 1e-2, 10.0, 2400000.5, 48348.5625, 2400000.5, 51544.5)
    assert out[0] == pytest.approx(1.234087484501017061, abs=1e-12)
    assert out[1] == pytest.approx(0.7888249982450468567, abs=1e-12)
    assert out[4] == pytest.approx(0.9999997295356830666e-2, abs=1e-12)


@pytest.fixture(scope="module")
def random_cases():
    rng = np.random.default_rng(20261213)
    n = 1200
    cat = default_catalog()
    stars = cat.take(rng.integers(0, len(cat), n))
    t0 = Time("2015-01-01T00:00:00", scale="utc")
    utc = t0 + rng.uniform(0, 11 * 365.25, n) * u.day
    lat = rng.uniform(-70, 70)
    lon = rng.uniform(-180, 180)
    height = rng.uniform(0, 4000)
    meteo = Meteo(
        pressure_hpa=rng.uniform(600, 1030, n), temperature_c=rng.uniform(-25, 35, n),
        relative_humidity=rng.uniform(0, 1, n), wavelength_um=rng.uniform(0.4, 1.0, n),
    )
    return stars, utc, Site(lat, lon, height), meteo




def _reference(stars, utc, site, meteo, eo, pressure):
    tt = utc.tt
    ra, dec, _pr, _pd, px, _rv = erfa.pmsafe(
        stars.ra_rad, stars.dec_rad,
        stars.pmra_cosdec_masyr / MAS_PER_RAD / np.cos(stars.dec_rad), stars.pmdec_masyr / MAS_PER_RAD,
        np.maximum(stars.parallax_mas, 0) / 1000.0, stars.rv_kms, stars.epoch_jd_tt, 0.0, tt.jd1, tt.jd2,
    )
    aob, zob, *_ = erfa.atco13(
        ra, dec, 0.0, 0.0, px, 0.0, utc.jd1, utc.jd2, eo.dut1_s,
        np.radians(site.longitude_deg), np.radians(site.latitude_deg), site.height_m,
        eo.xp_arcsec / ARCSEC_PER_RAD, eo.yp_arcsec / ARCSEC_PER_RAD,
        pressure, meteo.temperature_c, meteo.relative_humidity, meteo.wavelength_um,
    )
    return aob, np.pi / 2 - zob, ra, dec, px


@pytest.mark.parametrize("refracted", [False, True])
def test_observed_places_match_atco13_on_1000_random_cases(random_cases, refracted):
    stars, utc, site, meteo = random_cases
    eo = earth_orientation(utc)
    obs = observed_places(stars, utc, site, meteo if refracted else None, eo)
    pressure = meteo.pressure_hpa if refracted else 0.0
    az, el, *_ = _reference(stars, utc, site, meteo, eo, pressure)
    up = el > np.radians(5)
    assert up.sum() > 300
    daz_mas = erfa.anpm(obs.azimuth_rad - az) * np.cos(el) * MAS_PER_RAD
    del_mas = (obs.elevation_rad - el) * MAS_PER_RAD
    assert np.abs(daz_mas[up]).max() < 1.0
    assert np.abs(del_mas[up]).max() < 1.0


def test_apparent_places_match_atci13_minus_equation_of_origins(random_cases):
    stars, utc, site, meteo = random_cases
    eo = earth_orientation(utc)
    ra, dec, _ = apparent_places(stars, utc, eo)
    *_, ra_c, dec_c, px = _reference(stars, utc, site, meteo, eo, 0.0)
    tt = utc.tt
    ri, di, eqo = erfa.atci13(ra_c, dec_c, 0.0, 0.0, px, 0.0, tt.jd1, tt.jd2)
    ra_ref = ri - eqo  # equinox-based RA = CIO-based RA − equation of the origins
    dra = erfa.anpm(ra - ra_ref) * np.cos(di) * MAS_PER_RAD
    assert np.abs(dra).max() < 1.0
    assert np.abs((dec - di) * MAS_PER_RAD).max() < 1.0


def test_propagation_matches_pmsafe_on_raw_hip2_record():
    """Barnard's star (HIP 87937): StarCal's parse + unit conversion vs pmsafe on the raw record."""
    from starcal.astro.catalog import hipparcos_path
    from starcal.astro.stars import star_by_hip

    line = next(x for x in hipparcos_path().open() if x[:6].strip() == "87937")
    f = line.split()
    ra, dec, plx, pmra, pmde = (float(v) for v in (f[4], f[5], f[6], f[7], f[8]))
    star = star_by_hip(87937)
    tt = Time("2026-12-13T00:00:00", scale="tt")
    got = propagate(star, np.array([tt.jd1]), np.array([tt.jd2]))
    mas = np.pi / 180 / 3600 / 1000
    ref = erfa.pmsafe(ra, dec, pmra * mas / np.cos(dec), pmde * mas, plx / 1000, 0.0,
                      2448349.0625, 0.0, tt.jd1, tt.jd2)
    assert got[0][0] == pytest.approx(ref[0], abs=1e-12)
    assert got[1][0] == pytest.approx(ref[1], abs=1e-12)
    # Barnard's star moves 10.3"/yr: 35.7 years of motion is about 6 arcmin
    moved_arcsec = np.hypot((got[0][0] - ra) * np.cos(dec), got[1][0] - dec) * ARCSEC_PER_RAD
    assert 360 < moved_arcsec < 375
