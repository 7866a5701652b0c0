"""Time-angle method against the independent atco13 generator (exact UTC, surveyed site, EOP)."""

from __future__ import annotations

import numpy as np
import pytest
from generators.arc_truth import AS, make_night
from starcal.errors import InputError
from starcal.exchange import parse_document
from starcal.reductions import time_angle
from starcal.reductions.common import ReductionContext

CTX = ReductionContext()


def night_for_time_angle(seed, **kw):
    return make_night(seed, method="time_angle", site_error_deg=0.0, give_eop=True, **kw)


def truth(night):
    rows = night.doc["sightings"]
    az = np.radians([s["azimuth_deg"] for s in rows])
    el = np.radians([s["elevation_deg"] for s in rows])
    is_r = np.array([s.get("face") == "R" for s in rows])
    daz = (az - np.where(is_r, np.pi, 0.0) - night.true_az_rad + np.pi) % (2 * np.pi) - np.pi
    return daz * np.cos(night.true_el_rad) / AS, (el - night.true_el_rad) / AS


@pytest.mark.parametrize("seed,faces", [(0, False), (1, False), (2, True)])
def test_residuals_match_atco13_truth(seed, faces):
    night = night_for_time_angle(seed, faces=faces, collimation_arcsec=25.0 if faces else 0.0)
    rep = time_angle.reduce(parse_document(night.doc), CTX)
    daz_true, del_true = truth(night)
    daz = np.array([s["daz_cos_el_arcsec"] for s in rep["sightings"]])
    de = np.array([s["del_arcsec"] for s in rep["sightings"]])
    assert np.max(np.abs(daz - daz_true)) < 0.001
    assert np.max(np.abs(de - del_true)) < 0.001
    assert rep["n"] == len(night.doc["sightings"])
    assert rep["mean_daz_cos_el_arcsec"] == pytest.approx(np.mean(daz_true), abs=0.001)
    assert rep["mean_del_arcsec"] == pytest.approx(np.mean(del_true), abs=0.001)
    assert rep["sigma_daz_cos_el_arcsec"] == pytest.approx(np.std(daz_true, ddof=1), abs=0.001)
    assert rep["sigma_del_arcsec"] == pytest.approx(np.std(del_true, ddof=1), abs=0.001)
    # the elevation index error is what ΔE shows (1" noise, ~24 readings)
    if not faces:
        assert rep["mean_del_arcsec"] == pytest.approx(night.ie_arcsec, abs=1.0)
    else:
        assert rep["faces"]["L"]["mean_del_arcsec"] == pytest.approx(night.ie_arcsec, abs=1.0)
        assert rep["faces"]["R"]["mean_del_arcsec"] == pytest.approx(-night.ie_arcsec, abs=1.0)
    assert rep["provenance"]["eop"]["source"] == "override"
    assert rep["provenance"]["site_approximate"] is False


def test_refused_without_site_or_with_approximate_site():
    night = night_for_time_angle(3, n_pairs=2)
    doc = dict(night.doc)
    doc.pop("site")
    with pytest.raises(InputError) as exc:
        time_angle.reduce(parse_document(doc), CTX)
    assert exc.value.field == "site" and "arc-length" in str(exc.value)
    approx = {**night.doc, "site": {**night.doc["site"], "approximate": True}}
    with pytest.raises(InputError) as exc:
        time_angle.reduce(parse_document(approx), CTX)
    assert exc.value.field == "site.approximate"


def test_missing_utc_is_named():
    night = night_for_time_angle(4, n_pairs=2)
    night.doc["sightings"][2].pop("utc")
    with pytest.raises(InputError) as exc:
        time_angle.reduce(parse_document(night.doc), CTX)
    assert exc.value.field == "sightings[2].utc"
