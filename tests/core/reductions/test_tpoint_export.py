"""TPOINT export of a time-angle session: read back by the importer, the observed places equal
an independent pyerfa atco13 computation, the raw readings the document's, and the fit of
the exported file equals the fit of the session."""

from __future__ import annotations

import json
from datetime import date

import numpy as np
import pytest
from generators.pointing_truth import METEO, SITE, make_session
from starcal.errors import InputError
from starcal.exchange import parse_document
from starcal.reductions import ReductionContext
from starcal.reductions import pointing_session as ps
from starcal.reductions.tpoint_export import time_angle_tpoint, write_tpoint
from starcal.reductions.tpoint_file import read_tpoint

MODEL = {"IA": -300.0, "IE": 40.0, "CA": 15.0, "NPAE": -8.0, "AN": 12.0, "AW": -20.0}
AS = 180 * 3600 / np.pi


def wrap_arcsec(a_rad, b_rad):
    return np.abs((np.asarray(a_rad) - b_rad + np.pi) % (2 * np.pi) - np.pi) * AS


@pytest.fixture(scope="module")
def session():
    return make_session(MODEL, n=30, noise_arcsec=0.5, seed=3)


def test_round_trip_through_the_importer(session):
    doc, az_true, el_true = session
    text = time_angle_tpoint(parse_document(doc), ReductionContext(), "PT-3 night 1")
    run = read_tpoint(text)
    assert run.n == 30 and run.caption == "PT-3 night 1" and run.options == ["ALTAZ"]
    assert run.azimuth_convention == "south0_east90" and "stated by the file" in run.convention_source
    assert abs(run.latitude_deg - SITE["latitude_deg"]) * 3600 < 1e-4
    assert run.date == date.fromisoformat(doc["sightings"][0]["utc"][:10])
    p, t, rh, wl = METEO
    assert (run.temperature_c, run.pressure_hpa, run.height_m, run.relative_humidity,
            run.wavelength_um) == (t, p, SITE["height_m"], rh, wl)
    # observed = the star's place by pyerfa atco13 (independent of StarCal's astropy route)
    assert wrap_arcsec(run.observed_azimuth_rad, az_true).max() * np.cos(el_true).max() < 1e-3
    assert np.abs(run.observed_elevation_rad - el_true).max() * AS < 1e-3
    # raw = the readings exactly as entered (to the file's 1e-8°)
    raw_az = np.radians([s["azimuth_deg"] for s in doc["sightings"]])
    raw_el = np.radians([s["elevation_deg"] for s in doc["sightings"]])
    assert wrap_arcsec(run.raw_azimuth_rad, raw_az).max() < 1e-4
    assert np.abs(run.raw_elevation_rad - raw_el).max() * AS < 1e-4


def test_the_exported_file_fits_as_the_session_does(session):
    doc = parse_document(session[0])
    direct = ps.fit_document(doc, ReductionContext(), list(MODEL))
    via_file = ps.fit_tpoint_text(time_angle_tpoint(doc, ReductionContext(), "x"), list(MODEL))
    for name in MODEL:
        assert via_file["terms"][name] == pytest.approx(direct["terms"][name], abs=1e-3), name
        assert abs(via_file["terms"][name] - MODEL[name]) < 3 * via_file["errors"][name], name
    assert via_file["sky_rms_arcsec"] == pytest.approx(direct["sky_rms_arcsec"], abs=1e-4)


def test_face_right_and_excluded_readings_are_left_out(session):
    raw = json.loads(json.dumps(session[0]))
    raw["sightings"][4].update(face="R", azimuth_deg=(raw["sightings"][4]["azimuth_deg"] + 180) % 360,
                               elevation_deg=raw["sightings"][4]["elevation_deg"])
    raw["sightings"][7].update(excluded=True, exclusion_reason="cloud")
    text = time_angle_tpoint(parse_document(raw), ReductionContext(), "x")
    assert "! 1 face-right readings left out" in text
    run = read_tpoint(text)
    assert run.n == 28
    assert "sightings[4]" not in text and "sightings[7]" not in text and "sightings[8]" in text
    for s in raw["sightings"]:
        s["face"] = "R"
    with pytest.raises(InputError) as exc:
        time_angle_tpoint(parse_document(raw), ReductionContext(), "x")
    assert exc.value.field == "sightings"


@pytest.mark.parametrize("lat", [-0.5, -33.8688, 0.0, 89.99999, 39.9])
def test_latitudes_and_azimuths_round_trip(lat):
    az = np.array([0.0, 359.99999999, 180.0, 90.0, 271.25])
    el = np.array([10.0, 45.0, 89.5, 0.0, 60.0])
    text = write_tpoint("cap ! with a bang", lat, date(2024, 2, 29), az, el, az + 0.01, el - 0.01,
                        [f"p{k}" for k in range(5)], run=(-12.5, 990.0, None, 0.5))
    run = read_tpoint(text)
    assert run.caption == "cap with a bang"
    assert abs(run.latitude_deg - lat) * 3600 < 1e-4
    assert (run.temperature_c, run.pressure_hpa, run.height_m) == (-12.5, 990.0, None)
    assert wrap_arcsec(run.observed_azimuth_rad, np.radians(az)).max() < 1e-4
    assert wrap_arcsec(run.raw_azimuth_rad, np.radians(az + 0.01)).max() < 1e-4
    assert np.abs(np.degrees(run.raw_elevation_rad) - (el - 0.01)).max() < 1e-8
