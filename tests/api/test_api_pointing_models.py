"""Pointing models stored per instrument and applied by id, over REST, on SQLite and PostgreSQL.

Truths: the fit of the real MMT run (tests/data/pytelpoint/k_and_e.dat) read back term for
term; readings corrected by a stored model equal those corrected by the same terms inline,
and, parsed independently from the file, land on the observed places within the fit's sky
RMS; an arc-length session reduced with ``pointing_model_id`` reports what the inline
``options.pointing_model`` reports.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from generators.arc_truth import make_night

FIT = "/api/v1/pointing/fit"
CORRECT = "/api/v1/pointing/correct"
SESSIONS = "/api/v1/sessions"


@pytest.fixture(scope="module")
def mmt_text(data_dir) -> str:
    return (data_dir / "pytelpoint" / "k_and_e.dat").read_text()


def mmt_points(text: str) -> tuple[np.ndarray, ...]:
    """(observed az, el, raw az, el) in degrees, azimuth north through east, parsed here from
    the file's own statement "tpoint convention (South = 0, East=90)": A = 180° − A′."""
    rows = []
    for line in text.splitlines()[20:]:
        parts = line.split("!")[0].split()
        if len(parts) >= 4 and parts[0] != "END":
            rows.append([float(x) for x in parts[:4]])
    a = np.array(rows)
    return (180.0 - a[:, 0]) % 360.0, a[:, 1], (180.0 - a[:, 2]) % 360.0, a[:, 3]


_serials = iter(range(1, 10_000))


def new_instrument(api, name="K&E theodolite") -> int:
    r = api.client.post("/api/v1/instruments", json={"kind": "theodolite", "serial": f"pm-{next(_serials)}",
                                                     "model": name}, headers=api.h("supervisor"))
    assert r.status_code == 201, r.text
    return r.json()["id"]


@pytest.fixture(scope="module")
def mmt_fit(api, mmt_text) -> dict:
    r = api.client.post(FIT, json={"tpoint": mmt_text}, headers=api.h("observer"))
    assert r.status_code == 200, r.text
    return r.json()


@pytest.fixture(scope="module")
def stored(api, mmt_fit) -> dict:
    inst = new_instrument(api, "MMT")
    r = api.client.post(f"/api/v1/instruments/{inst}/pointing-models",
                        json={"name": "MMT 2021-08-21, six terms", "fit": mmt_fit},
                        headers=api.h("supervisor"))
    assert r.status_code == 201, r.text
    return r.json()


def test_store_a_real_fit_and_read_it_back(api, mmt_fit, stored):
    assert stored["terms"] == mmt_fit["terms"]  # every float bit for bit
    assert stored["errors"] == mmt_fit["errors"]
    assert stored["terms"]["IA"] == pytest.approx(1209.19, rel=0.01)
    assert stored["sky_rms_arcsec"] == mmt_fit["sky_rms_arcsec"] == pytest.approx(3.833, rel=0.01)
    assert stored["n_points"] == 80
    assert stored["source"] == "tpoint file: MMT Pointing Data from 08/21/2021"
    assert stored["fit_report"] == mmt_fit and stored["has_fit_report"] is True
    assert stored["created_by_id"] == api.users["supervisor"]
    got = api.client.get(f"/api/v1/pointing-models/{stored['id']}", headers=api.h("observer"))
    assert got.status_code == 200 and got.json() == stored
    # the write is audited
    log = api.client.get("/api/v1/audit", params={"entity": "pointing_models", "entity_id": stored["id"]},
                         headers=api.h("supervisor")).json()
    assert [e["action"] for e in log] == ["create"]
    assert log[0]["after"]["terms"] == mmt_fit["terms"] and log[0]["after"]["name"] == stored["name"]


def test_list_newest_first_and_manual_models(api):
    inst = new_instrument(api)
    url = f"/api/v1/instruments/{inst}/pointing-models"
    assert api.client.get(url, headers=api.h("observer")).json() == []
    ids = []
    for i, who in enumerate(("supervisor", "admin")):
        r = api.client.post(url, json={"name": f"manual {i}", "terms": {"ia": 30.0 + i, "IE": -5.0},
                                       "errors": {"IA": 1.5, "IE": None}}, headers=api.h(who))
        assert r.status_code == 201, r.text
        ids.append(r.json()["id"])
        assert r.json()["terms"] == {"IA": 30.0 + i, "IE": -5.0}  # term names upper-cased
        assert r.json()["errors"] == {"IA": 1.5, "IE": None}
        assert r.json()["source"] == "manual" and r.json()["fit_report"] is None
    listed = api.client.get(url, headers=api.h("observer")).json()
    assert [x["id"] for x in listed] == ids[::-1]
    assert all("fit_report" not in x and x["has_fit_report"] is False for x in listed)
    assert api.client.get("/api/v1/instruments/999999/pointing-models",
                          headers=api.h("observer")).status_code == 404
    assert api.client.get("/api/v1/pointing-models/999999", headers=api.h("observer")).status_code == 404


def test_observers_may_not_store_models(api):
    inst = new_instrument(api)
    url = f"/api/v1/instruments/{inst}/pointing-models"
    r = api.client.post(url, json={"name": "mine", "terms": {"IA": 1.0}}, headers=api.h("observer"))
    assert r.status_code == 403
    assert api.client.post(url, json={"name": "mine", "terms": {"IA": 1.0}}).status_code == 401
    assert api.client.get(url, headers=api.h("observer")).json() == []


@pytest.mark.parametrize(("body", "field"), [
    ({"name": "x", "terms": {"IA": 1.0, "XX": 2.0}}, "terms.XX"),
    ({"name": "x", "terms": {}}, "terms"),
    ({"name": "x"}, "terms"),
    ({"name": "x", "terms": {"IA": 20000.0}}, "terms.IA"),
    ({"name": "x", "terms": {"IA": "a lot"}}, "terms.IA"),
    ({"name": "x", "terms": {"IA": 1.0}, "errors": {"CA": 1.0}}, "errors.CA"),
    ({"name": "x", "terms": {"IA": 1.0}, "errors": {"IA": -1.0}}, "errors.IA"),
    ({"name": "", "terms": {"IA": 1.0}}, "name"),
    ({"name": "x", "fit": {"terms": {"QQ": 1.0}}}, "fit.terms.QQ"),
    ({"name": "x", "fit": {"method": "arc_length", "terms": {"IA": 1.0}}}, "fit.method"),
    ({"name": "x", "fit": {"terms": {"IA": 1.0}, "n": "many"}}, "fit.n"),
    ({"name": "x", "fit": {"terms": {"IA": 1.0}}, "terms": {"IA": 1.0}}, "terms"),
])
def test_bad_models_are_422_naming_the_field(api, body, field):
    inst = new_instrument(api)
    r = api.client.post(f"/api/v1/instruments/{inst}/pointing-models", json=body, headers=api.h("supervisor"))
    assert r.status_code == 422, r.text
    assert r.json()["detail"][0]["field"] == field, r.json()
    assert r.json()["detail"][0]["message"]


def test_nan_is_refused(api):
    inst = new_instrument(api)
    for text in ('{"name": "x", "terms": {"IA": NaN}}', '{"name": "x", "fit": {"terms": {"IA": Infinity}}}'):
        r = api.client.post(f"/api/v1/instruments/{inst}/pointing-models", content=text,
                            headers={**api.h("supervisor"), "Content-Type": "application/json"})
        assert r.status_code == 422, r.text
        assert r.json()["detail"][0]["message"]
    assert api.client.get(f"/api/v1/instruments/{inst}/pointing-models",
                          headers=api.h("observer")).json() == []


def test_correct_by_id_equals_inline_and_lands_on_the_sky(api, stored, mmt_text):
    obs_az, obs_el, raw_az, raw_el = mmt_points(mmt_text)
    assert len(raw_az) == 80
    readings = {"azimuth_deg": raw_az.tolist(), "elevation_deg": raw_el.tolist()}
    by_id = api.client.post(CORRECT, json={"pointing_model_id": stored["id"], **readings},
                            headers=api.h("observer"))
    assert by_id.status_code == 200, by_id.text
    inline = api.client.post(CORRECT, json={"model": stored["terms"], **readings}, headers=api.h("observer"))
    assert inline.status_code == 200, inline.text
    a, b = by_id.json(), inline.json()
    assert a["azimuth_deg"] == b["azimuth_deg"] and a["elevation_deg"] == b["elevation_deg"]
    assert a["model"] == stored["terms"]
    assert a["pointing_model_id"] == stored["id"] and a["pointing_model_name"] == stored["name"]
    assert b["pointing_model_id"] is None
    # independently: the corrected readings sit on the observed places to the fit's sky RMS
    daz = (np.array(a["azimuth_deg"]) - obs_az + 180.0) % 360.0 - 180.0
    ds = daz * np.cos(np.radians(obs_el)) * 3600.0
    de = (np.array(a["elevation_deg"]) - obs_el) * 3600.0
    before = math.sqrt(np.mean(((raw_az - obs_az + 180) % 360 - 180) ** 2 * np.cos(np.radians(obs_el)) ** 2
                               * 3600 ** 2 + ((raw_el - obs_el) * 3600) ** 2))
    assert before > 700
    assert math.sqrt(np.mean(ds ** 2 + de ** 2)) == pytest.approx(stored["sky_rms_arcsec"], abs=0.02)


@pytest.mark.parametrize(("extra", "field", "status"), [
    ({}, "model", 422),
    ({"model": {"IA": 1.0}, "pointing_model_id": 1}, "pointing_model_id", 422),
    ({"pointing_model_id": 999999}, "pointing_model_id", 422),
    ({"pointing_model_id": 0}, "pointing_model_id", 422),
    ({"pointing_model_id": "one"}, "pointing_model_id", 422),
])
def test_correct_needs_exactly_one_model(api, extra, field, status):
    r = api.client.post(CORRECT, json={"azimuth_deg": [10.0], "elevation_deg": [30.0], **extra},
                        headers=api.h("observer"))
    assert r.status_code == status, r.text
    assert r.json()["detail"][0]["field"] == field


@pytest.fixture(scope="module")
def night():
    # index and collimation errors the model removes (as tests/core/reductions/test_pointing_model_session.py)
    return make_night(31, n_pairs=8, ie_arcsec=45.0, collimation_arcsec=25.0, noise_arcsec=0.3)


def arc_session(api, night, instrument_id=None) -> int:
    body = {"method": "arc_length", "title": "arc night", "site": night.doc.get("site")}
    if instrument_id is not None:
        body["instrument_id"] = instrument_id
    r = api.client.post(SESSIONS, json=body, headers=api.h("observer"))
    assert r.status_code == 201, r.text
    sid = r.json()["id"]
    r = api.client.post(f"{SESSIONS}/{sid}/sightings", json=night.doc["sightings"], headers=api.h("observer"))
    assert r.status_code == 201, r.text
    return sid


def store_manual(api, instrument_id, terms, name="arc model") -> dict:
    r = api.client.post(f"/api/v1/instruments/{instrument_id}/pointing-models",
                        json={"name": name, "terms": terms}, headers=api.h("supervisor"))
    assert r.status_code == 201, r.text
    return r.json()


NUMBERS = ("pointing_error_arcsec", "sigma_arcsec", "n_pairs")


def test_arc_session_reduced_with_a_stored_model_equals_inline(api, night):
    terms = {"IA": -night.ia_arcsec, "IE": -night.ie_arcsec, "CA": -25.0}
    inst = new_instrument(api)
    model = store_manual(api, inst, terms)
    sid = arc_session(api, night, inst)
    r = api.client.post(f"{SESSIONS}/{sid}/reduce", json={"options": {"pointing_model": terms}},
                        headers=api.h("observer"))
    assert r.status_code == 201, r.text
    inline = r.json()
    r = api.client.post(f"{SESSIONS}/{sid}/reduce", json={"options": {"pointing_model_id": model["id"]}},
                        headers=api.h("observer"))
    assert r.status_code == 201, r.text
    by_id = r.json()
    a, b = by_id["report"], inline["report"]
    for key in NUMBERS:
        assert a[key] == b[key], key
    assert a["pointing_model"]["before"] == b["pointing_model"]["before"]
    assert a["pointing_model"]["after"] == b["pointing_model"]["after"]
    assert a["pointing_model"]["explained_arcsec"] == b["pointing_model"]["explained_arcsec"]
    assert abs(b["pointing_model"]["before"]["pointing_error_arcsec"]) > 5
    assert abs(a["pointing_error_arcsec"]) < 0.5  # the model removes the index and collimation errors
    assert a["warnings"] == b["warnings"]
    assert not any("pointing_model" in w for w in a["warnings"])
    # provenance: the stored version says which model (id and name) it used, and its terms
    assert by_id["options"]["pointing_model_id"] == model["id"]
    assert by_id["options"]["pointing_model"] == terms
    assert a["options"]["pointing_model_id"] == model["id"]
    for where in (a["pointing_model"]["stored_model"], by_id["provenance"]["pointing_model"]):
        assert where["id"] == model["id"] and where["name"] == "arc model"
        assert where["instrument_id"] == inst and where["terms"] == terms
    assert "pointing_model" not in inline["provenance"] and "pointing_model_id" not in inline["options"]
    stored = api.client.get(f"{SESSIONS}/{sid}/reductions/{by_id['version']}", headers=api.h("observer"))
    assert stored.json()["provenance"]["pointing_model"]["id"] == model["id"]


def test_stateless_reduction_takes_a_stored_model_by_id(api, night):
    terms = {"IA": -night.ia_arcsec, "IE": -night.ie_arcsec, "CA": -25.0}
    model = store_manual(api, new_instrument(api), terms, "stateless model")
    h = api.h("observer")

    def reduce(options):
        doc = {**night.doc, "options": {**night.doc.get("options", {}), **options}}
        return api.client.post("/api/v1/reductions", json=doc, headers=h)

    inline, by_id = reduce({"pointing_model": terms}), reduce({"pointing_model_id": model["id"]})
    assert inline.status_code == by_id.status_code == 200, by_id.text
    a, b = by_id.json(), inline.json()
    for key in NUMBERS:
        assert a[key] == b[key], key
    assert a["pointing_model"]["explained_arcsec"] == b["pointing_model"]["explained_arcsec"]
    assert abs(a["pointing_error_arcsec"]) < 0.5
    assert a["provenance"]["pointing_model"]["id"] == model["id"]
    assert a["pointing_model"]["stored_model"]["name"] == "stateless model"
    for options, words in (({"pointing_model_id": 999999}, "no pointing model with id 999999"),
                           ({"pointing_model_id": model["id"], "pointing_model": terms}, "not both")):
        r = reduce(options)
        assert r.status_code == 422, r.text
        (item,) = r.json()["detail"]
        assert item["field"] == "options.pointing_model_id" and words in item["message"], item


def test_wrong_instrument_unknown_id_and_no_instrument(api, night):
    terms = {"IA": -night.ia_arcsec, "IE": -night.ie_arcsec, "CA": -25.0}
    mine, other = new_instrument(api), new_instrument(api)
    foreign = store_manual(api, other, terms, "the other theodolite")
    sid = arc_session(api, night, mine)
    url = f"{SESSIONS}/{sid}/reduce"
    h = api.h("observer")
    for options, words in (
        ({"pointing_model_id": foreign["id"]}, f"belongs to instrument {other}"),
        ({"pointing_model_id": 999999}, "no pointing model with id 999999"),
        ({"pointing_model_id": "x"}, "positive integer"),
        ({"pointing_model_id": foreign["id"], "pointing_model": terms}, "not both"),
    ):
        r = api.client.post(url, json={"options": options}, headers=h)
        assert r.status_code == 422, r.text
        (item,) = r.json()["detail"]
        assert item["field"] == "options.pointing_model_id" and words in item["message"], item
    assert api.client.get(f"{SESSIONS}/{sid}/reductions", headers=h).json() == []  # nothing stored
    # a session with no instrument may use any instrument's model
    free = arc_session(api, night)
    r = api.client.post(f"{SESSIONS}/{free}/reduce", json={"options": {"pointing_model_id": foreign["id"]}},
                        headers=h)
    assert r.status_code == 201, r.text
    assert r.json()["provenance"]["pointing_model"]["instrument_id"] == other


def test_only_arc_length_sessions_take_a_stored_model(api):
    inst = new_instrument(api)
    model = store_manual(api, inst, {"IA": 10.0})
    r = api.client.post(SESSIONS, json={"method": "time_angle", "title": "ta", "instrument_id": inst},
                        headers=api.h("observer"))
    sid = r.json()["id"]
    sighting = {"target": "Vega", "azimuth_deg": 100.0, "elevation_deg": 50.0,
                "utc": "2024-06-01T22:00:00.000Z"}
    assert api.client.post(f"{SESSIONS}/{sid}/sightings", json=sighting,
                           headers=api.h("observer")).status_code == 201
    r = api.client.post(f"{SESSIONS}/{sid}/reduce", json={"options": {"pointing_model_id": model["id"]}},
                        headers=api.h("observer"))
    assert r.status_code == 422
    assert r.json()["detail"][0]["field"] == "options.pointing_model_id"


def test_a_fit_of_a_stored_session_says_which_session(api):
    from generators.pointing_truth import make_session

    model = {"IA": 250.0, "IE": -35.0, "CA": -12.0, "NPAE": 6.0, "AN": -15.0, "AW": 22.0}
    doc, _, _ = make_session(model, n=30, noise_arcsec=0.5, seed=2, max_mag=3.0)
    inst = new_instrument(api)
    r = api.client.post(SESSIONS, json={"method": "time_angle", "title": "pointing run", "site": doc["site"],
                                        "eop": doc["eop"], "instrument_id": inst}, headers=api.h("observer"))
    sid = r.json()["id"]
    r = api.client.post(f"{SESSIONS}/{sid}/sightings", json=doc["sightings"], headers=api.h("observer"))
    assert r.status_code == 201, r.text
    fit = api.client.post(FIT, json={"session_id": sid, "terms": list(model)},
                          headers=api.h("observer")).json()
    assert fit["source"]["session_id"] == sid
    r = api.client.post(f"/api/v1/instruments/{inst}/pointing-models", json={"name": "run 1", "fit": fit},
                        headers=api.h("supervisor"))
    assert r.status_code == 201, r.text
    got = r.json()
    assert got["source"] == f"session {sid}" and got["n_points"] == fit["n"] == 30
    assert got["terms"] == fit["terms"]
    for name, value in model.items():
        assert abs(got["terms"][name] - value) < 3 * got["errors"][name], name


def test_the_table_refuses_unknown_terms_whoever_writes():
    from starcal.db import models as m
    from starcal.errors import InputError

    row = m.PointingModel(name="x", terms={"ia": 1}, errors={"ia": 0.5})
    assert row.terms == {"IA": 1.0} and row.errors == {"IA": 0.5}
    for kwargs, field in (({"terms": {"XX": 1.0}}, "terms.XX"), ({"terms": {"IA": math.nan}}, "terms.IA"),
                          ({"terms": {"IA": 1.0}, "errors": {"IA": math.inf}}, "errors.IA")):
        with pytest.raises(InputError) as err:
            m.PointingModel(name="x", **kwargs)
        assert err.value.field == field
