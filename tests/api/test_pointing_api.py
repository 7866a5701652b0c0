"""``/api/v1/pointing``: TPOINT files, time-angle documents and stored sessions fitted over HTTP."""

from __future__ import annotations

import pytest
from generators.pointing_truth import make_session

MODEL = {"IA": 250.0, "IE": -35.0, "CA": -12.0, "NPAE": 6.0, "AN": -15.0, "AW": 22.0}
URL = "/api/v1/pointing/fit"


@pytest.fixture(scope="module")
def mmt_text(data_dir) -> str:
    return (data_dir / "pytelpoint" / "k_and_e.dat").read_text()


@pytest.fixture(scope="module")
def truth_doc():
    doc, _, _ = make_session(MODEL, n=30, noise_arcsec=0.5, seed=2, max_mag=3.0)
    return doc


def test_fit_a_tpoint_file(api, mmt_text):
    r = api.client.post(URL, json={"tpoint": mmt_text}, headers=api.h("observer"))
    assert r.status_code == 200, r.text
    rep = r.json()
    assert rep["terms"]["IA"] == pytest.approx(1209.19, rel=0.01)
    assert rep["terms"]["AW"] == pytest.approx(-9.597, rel=0.01)
    assert rep["sky_rms_arcsec"] == pytest.approx(3.833, rel=0.01)
    assert rep["population_sd_arcsec"] == pytest.approx(3.986, rel=0.01)
    assert rep["n"] == 80 and rep["source"]["kind"] == "tpoint"
    assert rep["source"]["azimuth_convention_source"] == "stated by the file (line 13)"
    row = rep["residuals"][0]
    assert row["label"] == "line 21" and row["azimuth_deg"] == pytest.approx(347.6139717, abs=1e-6)
    assert len(rep["residuals_before"]) == 80 and rep["correlations"]["CA"]["NPAE"] < -0.95


def test_fixed_terms(api, mmt_text):
    r = api.client.post(URL, json={"tpoint": mmt_text, "fixed": {"CA": 0.0}}, headers=api.h("observer"))
    assert r.status_code == 200, r.text
    rep = r.json()
    assert rep["fixed"] == ["CA"] and rep["errors"]["CA"] is None
    assert set(rep["terms"]) == {"IA", "IE", "CA", "NPAE", "AN", "AW"}
    r = api.client.post(URL, json={"tpoint": mmt_text, "terms": ["IA", "CA"], "fixed": {"CA": 0.0}},
                        headers=api.h("observer"))
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "fixed.CA"


def test_exclusions_come_back_and_stay_out(api, mmt_text):
    r = api.client.post(URL, json={"tpoint": mmt_text, "terms": ["IA", "IE", "CA", "NPAE", "AN", "AW", "TF"],
                                   "iterate": True, "clip_sigma": 2.5}, headers=api.h("observer"))
    assert r.status_code == 200, r.text
    first = r.json()
    out = [x["index"] for x in first["excluded"]]
    assert out and all(x["reason"].startswith("outlier") for x in first["excluded"])
    # the caller sends them back with one more of its own: they stay out of the refit
    r = api.client.post(URL, json={"tpoint": mmt_text, "terms": list(first["terms"]),
                                   "excluded": out + [0]}, headers=api.h("observer"))
    again = r.json()
    assert sorted(x["index"] for x in again["excluded"]) == sorted(out + [0])
    assert again["n"] == 80 - len(out) - 1
    assert {x["index"] for x in again["residuals"]}.isdisjoint(out + [0])


def test_bad_file_names_the_line(api):
    text = "caption\n: ALTAZ\n+31 41 19.6 2021 8 21 13 741 2608 0.75\n10 40 10.1 40.1\n1 2 x 4\n"
    r = api.client.post(URL, json={"tpoint": text}, headers=api.h("observer"))
    assert r.status_code == 422
    (item,) = r.json()["detail"]
    assert item["field"] == "line 5" and "expected 4 numbers" in item["message"]


@pytest.mark.parametrize("body", [
    {},
    {"tpoint": "x", "session_id": 1},
    {"tpoint": "x", "terms": ["IA", "XX"]},
    {"tpoint": "x", "terms": ["TF", "HECE"]},
    {"tpoint": "x", "clip_sigma": 0},
])
def test_bad_requests_are_422_naming_the_problem(api, body):
    r = api.client.post(URL, json=body, headers=api.h("observer"))
    assert r.status_code == 422, r.text
    assert r.json()["detail"][0]["message"]


def test_sign_in_required(api, mmt_text):
    assert api.client.post(URL, json={"tpoint": mmt_text}).status_code == 401


def test_fit_a_time_angle_document(api, truth_doc):
    r = api.client.post(URL, json={"document": truth_doc, "terms": list(MODEL)}, headers=api.h("observer"))
    assert r.status_code == 200, r.text
    rep = r.json()
    for name, value in MODEL.items():
        assert abs(rep["terms"][name] - value) < 3 * rep["errors"][name], name
    bad = {**truth_doc, "sightings": [{**truth_doc["sightings"][0], "elevation_deg": 95}]}
    r = api.client.post(URL, json={"document": bad}, headers=api.h("observer"))
    assert r.status_code == 422
    assert r.json()["detail"][0]["field"] == "document.sightings[0].elevation_deg"


def test_fit_a_stored_session_honours_its_exclusion_flags(api, truth_doc):
    h = api.h("observer")
    r = api.client.post("/api/v1/sessions", json={
        "method": "time_angle", "title": "pointing run", "site": truth_doc["site"], "eop": truth_doc["eop"]},
        headers=h)
    assert r.status_code == 201, r.text
    sid = r.json()["id"]
    r = api.client.post(f"/api/v1/sessions/{sid}/sightings", json=truth_doc["sightings"], headers=h)
    assert r.status_code == 201, r.text
    third = r.json()[2]["id"]
    r = api.client.patch(f"/api/v1/sessions/{sid}/sightings/{third}",
                         json={"excluded": True, "reason": "cloud"}, headers=h)
    assert r.status_code == 200, r.text
    r = api.client.post(URL, json={"session_id": sid, "terms": list(MODEL)}, headers=h)
    assert r.status_code == 200, r.text
    rep = r.json()
    assert rep["n"] == 29 and rep["source"]["sightings_flagged_excluded"] == [2]
    assert "sightings[2]" not in {x["label"] for x in rep["residuals"]}
    for name, value in MODEL.items():
        assert abs(rep["terms"][name] - value) < 3 * rep["errors"][name], name
    assert api.client.post(URL, json={"session_id": 999999}, headers=h).status_code == 404


def test_correct_arrays(api):
    body = {"model": {"IA": 36.0, "IE": 18.0}, "azimuth_deg": [10.0, 350.0], "elevation_deg": [30.0, 60.0]}
    r = api.client.post("/api/v1/pointing/correct", json=body, headers=api.h("observer"))
    assert r.status_code == 200, r.text
    out = r.json()
    assert out["azimuth_deg"] == pytest.approx([10.0 + 0.01, 350.0 + 0.01], abs=1e-12)  # ideal = raw + Δ
    assert out["elevation_deg"] == pytest.approx([30.0 + 0.005, 60.0 + 0.005], abs=1e-12)
    r = api.client.post("/api/v1/pointing/correct", json={**body, "elevation_deg": [30.0]},
                        headers=api.h("observer"))
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "elevation_deg"
    r = api.client.post("/api/v1/pointing/correct", json={**body, "model": {"QQ": 1}},
                        headers=api.h("observer"))
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "model.QQ"
