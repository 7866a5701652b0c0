"""Geodetic (GNSS) site coordinates converted to astronomical with the deflection of the vertical.

Independent truth: the astronomical zenith is the geodetic one turned by the deflection
(ξ toward north, η toward east) as a 3-D rotation of the unit vector, then read back as
latitude and longitude; StarCal uses the scalar formula Φ = φ + ξ, Λ = λ + η sec φ.
"""

from __future__ import annotations

import math
from datetime import UTC, datetime

import numpy as np
import pytest
from generators import equal_altitude_truth as gen
from generators.arc_truth import make_night
from starcal.errors import InputError
from starcal.exchange import parse_document
from starcal.reductions import equal_altitude, time_angle
from starcal.reductions.common import ReductionContext
from starcal.reductions.deflection import astronomical_from_geodetic

AS = math.pi / 648000.0
CTX = ReductionContext()


def _enu(lat_deg: float, lon_deg: float):
    p, lam = math.radians(lat_deg), math.radians(lon_deg)
    east = np.array([-math.sin(lam), math.cos(lam), 0.0])
    north = np.array([-math.sin(p) * math.cos(lam), -math.sin(p) * math.sin(lam), math.cos(p)])
    up = np.array([math.cos(p) * math.cos(lam), math.cos(p) * math.sin(lam), math.sin(p)])
    return east, north, up


def tilted(lat_deg: float, lon_deg: float, xi_arcsec: float, eta_arcsec: float) -> tuple[float, float]:
    """The zenith of (lat, lon) rotated by ξ north and η east (Rodrigues), as (lat, lon) [deg]."""
    east, north, up = _enu(lat_deg, lon_deg)
    d = xi_arcsec * AS * north + eta_arcsec * AS * east  # direction and size of the tilt
    theta = float(np.linalg.norm(d))
    z = up * math.cos(theta) + d / theta * math.sin(theta)
    return math.degrees(math.asin(z[2])), math.degrees(math.atan2(z[1], z[0]))


def test_formula_matches_the_rotated_zenith_and_the_hand_number():
    cases = ((40.0, 116.3, 3.0, 5.0), (-33.9, 18.4, -12.0, 7.5), (61.2, -149.9, 25.0, -40.0))
    for lat, lon, xi, eta in cases:
        want = tilted(lat, lon, xi, eta)
        got = astronomical_from_geodetic(lat, lon, xi, eta)
        # ξ, η are defined by the formula; the rotation differs only at second order, ~ θ² tan φ
        tol_arcsec = 3.0 * (xi**2 + eta**2) * AS
        assert abs(got[0] - want[0]) * 3600 < tol_arcsec
        assert abs(got[1] - want[1]) * 3600 * math.cos(math.radians(lat)) < tol_arcsec
    # by hand: η = 5" at 40° is 5" / cos 40° = 6.5270" = 0.43514 s of longitude
    lat, lon = astronomical_from_geodetic(40.0, 100.0, 0.0, 5.0)
    assert lat == 40.0 and (lon - 100.0) * 3600 / 15 == pytest.approx(0.43514, abs=1e-5)


def _geodetic_of(lat_astro: float, lon_astro: float, xi: float, eta: float) -> tuple[float, float]:
    """The geodetic position whose zenith, turned by (ξ, η), is the astronomical one (inverse turn)."""
    return tilted(lat_astro, lon_astro, -xi, -eta)


def test_time_angle_with_a_gnss_site_and_its_deflection():
    night = make_night(5, method="time_angle", site_error_deg=0.0, give_eop=True, n_pairs=6)
    astro = time_angle.reduce(parse_document(night.doc), CTX)
    assert astro["coordinates"]["kind"] == "astronomical" and "as given" in astro["coordinates"]["text"]
    xi, eta = 4.0, -6.0
    s = night.doc["site"]
    lat_g, lon_g = _geodetic_of(s["latitude_deg"], s["longitude_deg"], xi, eta)
    geodetic_site = {**s, "latitude_deg": lat_g, "longitude_deg": lon_g}
    converted = time_angle.reduce(parse_document({**night.doc, "site": {
        **geodetic_site, "deflection_xi_arcsec": xi, "deflection_eta_arcsec": eta}}), CTX)
    for a, b in zip(astro["sightings"], converted["sightings"], strict=True):
        assert abs(a["daz_cos_el_arcsec"] - b["daz_cos_el_arcsec"]) < 0.001
        assert abs(a["del_arcsec"] - b["del_arcsec"]) < 0.001
    c = converted["coordinates"]
    assert c["kind"] == "geodetic" and c["deflection_xi_arcsec"] == xi and c["deflection_eta_arcsec"] == eta
    assert c["given"]["latitude_deg"] == lat_g
    assert converted["site"]["latitude_deg"] == pytest.approx(s["latitude_deg"], abs=1e-7)
    # the GNSS position taken as astronomical is off by the deflection: several arcseconds
    raw = time_angle.reduce(parse_document({**night.doc, "site": geodetic_site}), CTX)
    shift = [abs(a["daz_cos_el_arcsec"] - b["daz_cos_el_arcsec"]) + abs(a["del_arcsec"] - b["del_arcsec"])
             for a, b in zip(astro["sightings"], raw["sightings"], strict=True)]
    assert max(shift) > 3.0


@pytest.fixture(scope="module")
def base_point_night() -> dict:
    truth = gen.with_truth(gen.Truth(), noise_arcsec=0.5)
    start = datetime(2024, 3, 10, 12, 30, tzinfo=UTC)
    return gen.make_document(truth, [start], seed=5, n_stars=10, per_star=8)


def test_equal_altitude_known_coordinates_geodetic_with_deflection(base_point_night):
    doc = base_point_night
    astro = equal_altitude.reduce(parse_document(doc), CTX)
    assert astro["coordinates"]["kind"] == "astronomical"
    xi, eta = -2.5, 5.0
    lat_g, lon_g = _geodetic_of(doc["known_latitude_deg"], doc["known_longitude_deg"], xi, eta)
    geo = {**doc, "known_latitude_deg": lat_g, "known_longitude_deg": lon_g,
           "site": {**doc["site"], "deflection_xi_arcsec": xi, "deflection_eta_arcsec": eta}}
    converted = equal_altitude.reduce(parse_document(geo), CTX)
    assert converted["personal_equation_s"] == pytest.approx(astro["personal_equation_s"], abs=2e-5)
    assert converted["latitude_difference_arcsec"] == pytest.approx(astro["latitude_difference_arcsec"],
                                                                    abs=2e-4)
    c = converted["coordinates"]
    assert c["kind"] == "geodetic" and c["converted"] and "ξ = -2.5\"" in c["text"]
    assert c["given"]["known_longitude_deg"] == lon_g
    assert c["astronomical"]["known_longitude_deg"] == pytest.approx(doc["known_longitude_deg"], abs=1e-8)
    # taken as astronomical, the GNSS longitude shifts dλ by η sec φ: 5"/15 × sec 39.9034° = 0.43450 s
    raw = equal_altitude.reduce(parse_document({**geo, "site": doc["site"]}), CTX)
    assert astro["personal_equation_s"] - raw["personal_equation_s"] == pytest.approx(0.43450, abs=2e-5)


def test_one_component_alone_is_refused_by_name(base_point_night):
    for given, missing in (("deflection_xi_arcsec", "site.deflection_eta_arcsec"),
                           ("deflection_eta_arcsec", "site.deflection_xi_arcsec")):
        doc = {**base_point_night, "site": {**base_point_night["site"], given: 3.0}}
        with pytest.raises(InputError) as exc:
            equal_altitude.reduce(parse_document(doc), CTX)
        assert exc.value.field == missing and "both components" in str(exc.value)
    with pytest.raises(InputError) as exc:
        parse_document({**base_point_night, "site": {**base_point_night["site"],
                                                     "deflection_xi_arcsec": 400.0,
                                                     "deflection_eta_arcsec": 0.0}})
    assert exc.value.problems[0].field == "site.deflection_xi_arcsec"
