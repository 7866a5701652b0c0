"""Miss distance (脱靶量): the exact tangent-plane offset against an independent rotation-matrix
construction, the gnomonic property, the failure of dA = dx / cos E near the zenith, the
camera rotation and faces, and time-angle reductions of readings offset by known misses."""

from __future__ import annotations

import json

import erfa
import numpy as np
import pytest
from generators.pointing_truth import make_session
from starcal.astro.miss_distance import ARCSEC_PER_RAD, camera_to_horizontal, star_direction
from starcal.errors import InputError
from starcal.exchange import parse_document
from starcal.reductions import ReductionContext, reduce_document

RNG = np.random.default_rng(16)


def by_rotation_matrices(az, el, xi, eta):
    """Star direction built with rotation matrices: the point (1, ξ, η) of the boresight frame
    (x along the boresight, y toward increasing azimuth, z toward increasing elevation),
    turned by Ry(−E) then Rz(A) into (north, east, up)."""
    out_az, out_el = [], []
    for a, e, x, y in zip(az, el, xi, eta, strict=True):
        ry = np.array([[np.cos(e), 0, -np.sin(e)], [0, 1, 0], [np.sin(e), 0, np.cos(e)]])
        rz = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
        v = rz @ ry @ np.array([1.0, x, y])
        v /= np.linalg.norm(v)
        out_az.append(np.arctan2(v[1], v[0]) % (2 * np.pi))
        out_el.append(np.arcsin(v[2]))
    return np.array(out_az), np.array(out_el)


def separation_arcsec(a1, e1, a2, e2):
    return np.degrees(erfa.seps(a1, e1, a2, e2)) * 3600


def test_offset_matches_rotation_matrices_at_every_elevation():
    n = 2000
    az = RNG.uniform(0, 2 * np.pi, n)
    el = np.radians(np.concatenate([RNG.uniform(-10, 89.999, n - 3), [89.9, 89.99, 89.9999]]))
    xi, eta = RNG.uniform(-1, 1, (2, n)) * np.radians(1.0)
    a1, e1 = star_direction(az, el, xi, eta)
    a2, e2 = by_rotation_matrices(az, el, xi, eta)
    assert separation_arcsec(a1, e1, a2, e2).max() < 1e-6
    # the gnomonic property: the star is atan(√(ξ² + η²)) from the boresight
    expected = np.degrees(np.arctan(np.hypot(xi, eta))) * 3600
    assert np.abs(separation_arcsec(a1, e1, az, el) - expected).max() < 1e-6
    # and back into the tangent plane (ERFA tpxes, the forward projection)
    x2, y2 = erfa.tpxes(a1, e1, az, el)
    assert np.abs(x2 - xi).max() * ARCSEC_PER_RAD < 1e-6 and np.abs(y2 - eta).max() * ARCSEC_PER_RAD < 1e-6


def test_small_angle_shortcut_fails_near_the_zenith():
    """dA = ξ / cos E, dE = η for a 67″ miss: 0.01″ off at 45°, 7″ at 89.9°, 54″ at 89.99°."""
    xi, eta = np.radians(60 / 3600), np.radians(30 / 3600)
    for el_deg, lo, hi in ((45.0, 0.0, 0.05), (89.9, 5.0, 10.0), (89.99, 40.0, 100.0)):
        az, el = np.radians(120.0), np.radians(el_deg)
        a, e = star_direction(np.array([az]), np.array([el]), np.array([xi]), np.array([eta]))
        naive = separation_arcsec(az + xi / np.cos(el), el + eta, a, e)[0]
        assert lo <= naive < hi, (el_deg, naive)
        exact = np.degrees(np.arctan(np.hypot(xi, eta))) * 3600
        assert separation_arcsec(az, el, a, e)[0] == pytest.approx(exact, abs=1e-6)


def test_camera_rotation_and_face():
    x, y = np.array([10.0]), np.array([0.0])
    assert np.allclose(camera_to_horizontal(x, y, 0.0), ([10.0], [0.0]))
    assert np.allclose(camera_to_horizontal(x, y, np.radians(90.0)), ([0.0], [10.0]))  # x points up
    assert np.allclose(camera_to_horizontal(x, y, np.radians(30.0), True),
                       ([-10 * np.cos(np.radians(30))], [-10 * np.sin(np.radians(30))]))


CAMERA = {"rotation_deg": 30.0, "plate_scale_arcsec_per_px": 2.5, "field_of_view_x_arcsec": 1600.0,
          "field_of_view_y_arcsec": 1200.0}


@pytest.fixture(scope="module")
def offset_session():
    """A perfect time-angle night whose boresight misses each star by a known camera offset."""
    doc, az, el = make_session({}, n=16, noise_arcsec=0.0, seed=7)
    theta = np.radians(CAMERA["rotation_deg"])
    x_px = RNG.uniform(-300, 300, len(az))  # within the 640 × 480 px field
    y_px = RNG.uniform(-200, 200, len(az))
    xi, eta = camera_to_horizontal(x_px * 2.5 / ARCSEC_PER_RAD, y_px * 2.5 / ARCSEC_PER_RAD, theta)
    # the tangent point at which the star shows at (ξ, η): ERFA tpors (its ufunc: the wrapper
    # mistakes the count of solutions for an error status)
    bore_az, bore_el, _, _, n_solutions = erfa.ufunc.tpors(xi, eta, az, el)
    assert (n_solutions >= 1).all()
    for k, s in enumerate(doc["sightings"]):
        s.update(azimuth_deg=float(np.degrees(bore_az[k]) % 360), elevation_deg=float(np.degrees(bore_el[k])),
                 miss_x_px=float(x_px[k]), miss_y_px=float(y_px[k]))
    return doc, x_px, y_px


def residuals(rep):
    return np.array([[r["daz_cos_el_arcsec"], r["del_arcsec"]] for r in rep["sightings"]])


def test_time_angle_of_offset_readings_recovers_the_stars(offset_session):
    doc, x_px, y_px = offset_session
    rep = reduce_document(parse_document({**doc, "camera": CAMERA}), ReductionContext())
    assert np.abs(residuals(rep)).max() < 1e-3
    block = rep["provenance"]["miss_distance"]
    assert block["applied"] == 16 and block["sightings"] == list(range(16))
    assert block["largest_offset_arcsec"] == pytest.approx(np.hypot(x_px, y_px).max() * 2.5)
    # the same offsets in arcsec give the same report; without them the misses are residuals
    as_arcsec = json.loads(json.dumps(doc))
    for s in as_arcsec["sightings"]:
        s["miss_x_arcsec"], s["miss_y_arcsec"] = s.pop("miss_x_px") * 2.5, s.pop("miss_y_px") * 2.5
    rep2 = reduce_document(parse_document({**as_arcsec, "camera": CAMERA}), ReductionContext())
    assert np.abs(residuals(rep2) - residuals(rep)).max() < 1e-9
    bare = json.loads(json.dumps(as_arcsec))
    for s in bare["sightings"]:
        del s["miss_x_arcsec"], s["miss_y_arcsec"]
    plain = reduce_document(parse_document(bare), ReductionContext())
    assert "miss_distance" not in plain["provenance"]
    assert np.abs(residuals(plain)).max() > 100


def test_face_right_reading_with_its_turned_image(offset_session):
    doc, _, _ = offset_session
    doc = json.loads(json.dumps(doc))
    s = doc["sightings"][3]
    s.update(face="R", azimuth_deg=(s["azimuth_deg"] + 180) % 360, miss_x_px=-s["miss_x_px"],
             miss_y_px=-s["miss_y_px"])
    rep = reduce_document(parse_document({**doc, "camera": CAMERA}), ReductionContext())
    assert rep["sightings"][3]["face"] == "R"
    assert np.abs(residuals(rep)).max() < 1e-3


@pytest.mark.parametrize(("change", "field"), [
    (lambda d: d.pop("camera"), "camera"),
    (lambda d: d["camera"].pop("plate_scale_arcsec_per_px"), "sightings[0].miss_x_px"),
    (lambda d: d["sightings"][5].update(miss_y_px=250.0), "sightings[5].miss_y_px"),  # 625″ > 600″
    (lambda d: d["sightings"][2].pop("miss_y_px"), "sightings[2].miss_y_px"),
    (lambda d: d["sightings"][2].update(miss_x_arcsec=1.0, miss_y_arcsec=2.0), "sightings[2].miss_y_px"),
])
def test_bad_miss_distances_are_refused_by_name(offset_session, change, field):
    doc = json.loads(json.dumps({**offset_session[0], "camera": CAMERA}))
    change(doc)
    with pytest.raises(InputError) as exc:
        reduce_document(parse_document(doc), ReductionContext())
    assert exc.value.problems[0].field == field, exc.value.problems


def test_arc_length_night_with_misses_equals_the_night_on_the_cross():
    """The readings of an arc-length night moved off the stars by known camera offsets (the
    tracker reporting them) reduce to the same pairs as the readings on the cross."""
    from generators.arc_truth import make_night

    clean = make_night(5, options={"pairing": "preceding"}).doc
    moved = json.loads(json.dumps(clean))
    n = len(moved["sightings"])
    x_as, y_as = RNG.uniform(-400, 400, n), RNG.uniform(-300, 300, n)
    xi, eta = camera_to_horizontal(x_as / ARCSEC_PER_RAD, y_as / ARCSEC_PER_RAD, np.radians(112.0))
    az = np.radians([s["azimuth_deg"] for s in moved["sightings"]])
    el = np.radians([s["elevation_deg"] for s in moved["sightings"]])
    bore_az, bore_el, _, _, n_solutions = erfa.ufunc.tpors(xi, eta, az, el)
    assert (n_solutions >= 1).all()
    for k, s in enumerate(moved["sightings"]):
        s.update(azimuth_deg=float(np.degrees(bore_az[k]) % 360), elevation_deg=float(np.degrees(bore_el[k])),
                 miss_x_arcsec=float(x_as[k]), miss_y_arcsec=float(y_as[k]))
    moved["camera"] = {"rotation_deg": 112.0}
    a = reduce_document(parse_document(clean), ReductionContext())
    b = reduce_document(parse_document(moved), ReductionContext())
    assert b["provenance"]["miss_distance"]["applied"] == n
    d_a = np.array([p["d_minus_k_arcsec"] for p in a["pairs"]])
    d_b = np.array([p["d_minus_k_arcsec"] for p in b["pairs"]])
    assert d_a.size >= 10 and np.abs(d_a - d_b).max() < 1e-5
    assert b["pointing_error_arcsec"] == pytest.approx(a["pointing_error_arcsec"], abs=1e-5)
