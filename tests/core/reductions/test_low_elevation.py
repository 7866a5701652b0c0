"""Low stars in every method: refused below the minimum, warned below 15° with each reading's
refraction-model uncertainty, and the ray trace recovering readings made in a ray-traced
atmosphere (truth: SLALIB's sla_REFRO through pyslalib, places from pyerfa atco13)."""

from __future__ import annotations

import math
from datetime import UTC, datetime, timedelta

import numpy as np
import pytest
from generators import equal_altitude_truth as ea_gen
from generators import slalib_refraction as sla
from generators.arc_truth import AS, iso, make_night, observe, unrefract
from starcal.astro.spherical import ARCSEC_PER_RAD
from starcal.astro.stars import default_catalog
from starcal.errors import InputError
from starcal.exchange import parse_document
from starcal.reductions import arc_length, equal_altitude, time_angle
from starcal.reductions.common import ReductionContext

CTX = ReductionContext()
METHODS = {"arc_length": arc_length, "time_angle": time_angle, "equal_altitude": equal_altitude}
SITE = dict(latitude_deg=36.2, longitude_deg=-105.4, height_m=2100.0)
METEO = dict(pressure_hpa=790.0, temperature_c=4.0, relative_humidity=0.4, wavelength_um=0.55)
EOP = (0.1234, 0.05, 0.31)
MJD = 59950.15


def sla_site(site=SITE):
    return dict(height_m=site["height_m"], latitude_rad=math.radians(site["latitude_deg"]))


def sla_meteo():
    return METEO["pressure_hpa"], METEO["temperature_c"], METEO["relative_humidity"], METEO["wavelength_um"]


def time_angle_doc(options=None):
    """Bright stars from 5.5° to 60° at one instant, read exactly in a ray-traced atmosphere."""
    cat = default_catalog()
    bright = np.flatnonzero((cat.mag < 4.0) & (cat.parallax_mas > 0))
    mjd = np.full(bright.size, MJD)
    az, el = observe(cat, bright, mjd, SITE["latitude_deg"], SITE["longitude_deg"], SITE["height_m"], EOP)
    low = bright[(el > np.radians(5.5)) & (el < np.radians(14.0))][:10]
    high = bright[(el > np.radians(20.0)) & (el < np.radians(60.0))][:6]
    idx = np.concatenate([low, high])
    t = MJD + np.arange(idx.size) * 20.0 / 86400
    az, el_true = observe(cat, idx, t, SITE["latitude_deg"], SITE["longitude_deg"], SITE["height_m"], EOP)
    el_read = sla.refract_rad(el_true, *sla_meteo(), **sla_site())
    sightings = [{"target": f"HIP {int(cat.hip[i])}", "utc": u, "azimuth_deg": float(np.degrees(a)),
                  "elevation_deg": float(np.degrees(e)), **METEO}
                 for i, u, a, e in zip(idx, iso(t), az, el_read, strict=True)]
    doc = {"format": "starcal-observations/1", "method": "time_angle", "site": SITE,
           "eop": {"dut1_s": EOP[0], "xp_arcsec": EOP[1], "yp_arcsec": EOP[2]},
           "options": dict(options or {}), "sightings": sightings}
    return doc, el_read, len(low)


def run(doc):
    return METHODS[doc["method"]].reduce(parse_document(doc), CTX)


def test_time_angle_raytrace_recovers_a_ray_traced_atmosphere():
    doc, el_read, n_low = time_angle_doc({"refraction_model": "raytrace"})
    rep = run(doc)
    de = np.array([s["del_arcsec"] for s in rep["sightings"]])
    daz = np.array([s["daz_cos_el_arcsec"] for s in rep["sightings"]])
    assert np.max(np.abs(de)) < 1e-3 and np.max(np.abs(daz)) < 1e-3
    assert rep["provenance"]["refraction"]["name"] == "raytrace"
    assert "fixed-point" in rep["provenance"]["refraction"]["mode"]
    # the default two-term model reads the same sky short by |ray trace - two-term| at the low stars
    doc["options"] = {}
    two = run(doc)
    de2 = np.array([s["del_arcsec"] for s in two["sightings"]])
    assert de2[:n_low].max() > 1.0 and np.max(np.abs(de2[n_low:])) < 0.05
    low = two["provenance"]["refraction"]["low_elevation"]
    assert [x["field"] for x in low] == [f"sightings[{k}]" for k in range(n_low)]
    unc = np.array([x["refraction_uncertainty_arcsec"] for x in low])
    np.testing.assert_allclose(unc, de2[:n_low], rtol=0.02, atol=0.01)  # the uncertainty is the error made


def test_every_method_refuses_below_5_degrees_by_name_and_takes_the_override():
    doc, el_read, _ = time_angle_doc()
    doc["sightings"][3]["elevation_deg"] = 4.2
    with pytest.raises(InputError) as exc:
        run(doc)
    p = exc.value.problems[0]
    assert p.field == "sightings[3].elevation_deg"
    assert "4.2° is below 5°" in p.message and "options.min_elevation_deg" in p.message
    truth = abs(sla.refraction_rad(math.radians(4.2), *sla_meteo(), **sla_site())
                - _two_term(math.radians(4.2))) * ARCSEC_PER_RAD
    assert f'uncertain by {truth:.1f}"' in p.message
    doc["options"] = {"min_elevation_deg": 4.0}
    rep = run(doc)
    assert any(w.startswith("sightings[3] (") and "4.20° is below 15°" in w for w in rep["warnings"])


def _two_term(el_rad):
    from starcal.astro.refraction import Meteo, refraction_of_observed_rad

    return float(refraction_of_observed_rad(el_rad, Meteo(METEO["pressure_hpa"], METEO["temperature_c"],
                                                          METEO["relative_humidity"], 0.55)))


@pytest.mark.parametrize("method", ["arc_length", "equal_altitude"])
def test_arc_and_equal_altitude_refuse_and_warn_the_same_way(method):
    if method == "arc_length":
        doc = make_night(21, n_pairs=4).doc
    else:
        doc = ea_gen.make_document(ea_gen.Truth(), [datetime(2024, 3, 10, 12, 30, tzinfo=UTC)], seed=2)
    doc["sightings"][5]["elevation_deg"] = 3.0
    with pytest.raises(InputError) as exc:
        run(doc)
    assert exc.value.field == "sightings[5].elevation_deg" and "below 5°" in str(exc.value)
    doc["sightings"][5]["elevation_deg"] = 12.0
    doc["options"] = {**doc["options"], "warn_elevation_deg": 13.0}
    if method == "equal_altitude":
        doc["options"]["reject_sigma"] = 0
    rep = run(doc)
    warned = [w for w in rep["warnings"] if "(options.warn_elevation_deg)" in w]
    assert len(warned) == 1 and warned[0].startswith("sightings[5] (")
    low = rep["provenance"]["refraction"]["low_elevation"]
    assert [x["field"] for x in low] == ["sightings[5]"] and low[0]["refraction_uncertainty_arcsec"] > 0.1
    assert rep["provenance"]["refraction"]["name"] == "two_term"
    assert "the default" in rep["provenance"]["refraction"]["model"]


@pytest.mark.parametrize("options,field", [
    ({"refraction_model": "bennett"}, "options.refraction_model"),
    ({"min_elevation_deg": "low"}, "options.min_elevation_deg"),
    ({"warn_elevation_deg": 95}, "options.warn_elevation_deg"),
])
@pytest.mark.parametrize("method", sorted(METHODS))
def test_bad_refraction_options_are_named(method, options, field):
    doc, _, _ = time_angle_doc(options)
    doc["method"] = method
    with pytest.raises(InputError) as exc:
        run(doc)
    assert exc.value.field == field


def test_equal_altitude_at_10_degrees_in_a_ray_traced_atmosphere():
    """Noise-free readings near 10° (no index error): the ray trace recovers the site, τ and a zero
    altitude term; two-term leaves its refraction deficit at 10° in the altitude term."""
    truth = ea_gen.with_truth(ea_gen.Truth(), noise_arcsec=0.0, index_error_arcsec=0.0)
    doc = ea_gen.make_document(truth, [datetime(2024, 3, 10, 12, 30, tzinfo=UTC)], seed=3,
                               altitude_deg=10.0, options={"reject_sigma": 0})
    rows = doc["sightings"]
    true_t = [ea_gen.parse_utc(s["utc"]) - timedelta(seconds=truth.tau_s) for s in rows]
    hip = [int(s["target"].split()[1]) for s in rows]
    _, el_true = ea_gen.observed(hip, true_t, truth.latitude_deg, truth.longitude_deg, truth, refracted=False)
    meteo = (truth.pressure_hpa, truth.temperature_c, truth.relative_humidity, truth.wavelength_um)
    site = dict(height_m=doc["site"]["height_m"], latitude_rad=math.radians(doc["site"]["latitude_deg"]))
    el_rt = sla.refract_rad(el_true, *meteo, **site)
    for s, e in zip(rows, el_rt, strict=True):
        s["elevation_deg"] = float(np.degrees(e))
    rep = run({**doc, "options": {"reject_sigma": 0, "refraction_model": "raytrace"}})
    g = rep["groups"][0]
    assert abs(g["altitude_term_arcsec"]) < 0.002
    assert abs(g["latitude_deg"] - truth.latitude_deg) * 3600 < 0.002
    assert abs(rep["personal_equation_s"] - 1.00273781191135448 * truth.tau_s) < 1e-4
    assert len(rep["provenance"]["refraction"]["low_elevation"]) == len(rows)
    two = run(doc)
    deficit = (sla.refraction_rad(el_rt, *meteo, **site) - el_rt + unrefract(el_rt, meteo)) / AS
    assert two["groups"][0]["altitude_term_arcsec"] == pytest.approx(float(np.mean(deficit)), abs=0.05)
    assert np.mean(deficit) > 0.4


def test_arc_length_raytrace_removes_sla_refro_from_each_reading():
    night = make_night(7, options={"pairing": "preceding", "refraction_model": "raytrace"},
                       site_error_deg=0.0)
    rows = night.doc["sightings"]
    el_read = np.radians([s["elevation_deg"] for s in rows])
    meteo = tuple(np.array([s[k] for s in rows]) for k in
                  ("pressure_hpa", "temperature_c", "relative_humidity", "wavelength_um"))
    site = dict(height_m=night.doc["site"]["height_m"],
                latitude_rad=math.radians(night.doc["site"]["latitude_deg"]))
    # the same vacuum directions, seen through a ray-traced atmosphere
    el_rt = sla.refract_rad(unrefract(el_read, meteo), *meteo, **site)
    for s, e in zip(rows, el_rt, strict=True):
        s["elevation_deg"] = float(np.degrees(e))
    rep = run(night.doc)
    d_minus_k = np.array([p["d_minus_k_arcsec"] for p in rep["pairs"]])
    assert np.max(np.abs(d_minus_k - night.truth_diff_arcsec)) < 0.003
    assert rep["pointing_error_arcsec"] == pytest.approx(night.truth_delta_arcsec, abs=0.002)
    assert rep["provenance"]["refraction"]["name"] == "raytrace"


def test_low_readings_are_named_by_their_position_in_the_submitted_document():
    """After a lenient parse drops sightings[1] and skip_bad_sightings drops the 3° reading,
    the warning still names the file's own sightings[5]."""
    doc, _, _ = time_angle_doc({"skip_bad_sightings": True})
    for s in doc["sightings"]:
        s["elevation_deg"] = max(s["elevation_deg"], 20.0)
    doc["sightings"][1]["elevation_deg"] = 200.0  # out of range: dropped by the parse
    doc["sightings"][3]["elevation_deg"] = 3.0  # below 5°: skipped by the reduction
    doc["sightings"][5]["elevation_deg"] = 12.0
    rep = time_angle.reduce(parse_document(doc, skip_bad=True), CTX)
    skipped = [s["field"] for s in rep["skipped"]]
    assert skipped == ["sightings[1].elevation_deg", "sightings[3].elevation_deg"]
    assert "below 5°, the minimum elevation" in rep["skipped"][1]["message"]
    assert [x["field"] for x in rep["provenance"]["refraction"]["low_elevation"]] == ["sightings[5]"]
    assert sum(w.startswith("sightings[5] (") for w in rep["warnings"]) == 1
