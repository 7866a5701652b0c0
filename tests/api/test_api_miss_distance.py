"""Miss distances over REST: the instrument's camera in the register, sightings with pixel
offsets stored as sent, a stored reduction that applies them (SQLite and PostgreSQL), the
camera frozen at submission, and refusals by name."""

from __future__ import annotations

import uuid

import erfa
import numpy as np
import pytest
from generators.pointing_truth import EOP, SITE, make_session
from starcal.astro.miss_distance import ARCSEC_PER_RAD, camera_to_horizontal

CAMERA = {"rotation_deg": -20.0, "plate_scale_arcsec_per_px": 1.8, "field_of_view_x_arcsec": 1200.0,
          "field_of_view_y_arcsec": 900.0}


@pytest.fixture(scope="module")
def frames():
    """Sightings whose boresight misses each star by a known pixel offset (no other error)."""
    doc, az, el = make_session({}, n=12, noise_arcsec=0.0, seed=11, max_mag=3.0)
    rng = np.random.default_rng(4)
    x_px, y_px = rng.uniform(-300, 300, len(az)), rng.uniform(-240, 240, len(az))
    xi, eta = camera_to_horizontal(x_px * 1.8 / ARCSEC_PER_RAD, y_px * 1.8 / ARCSEC_PER_RAD,
                                   np.radians(CAMERA["rotation_deg"]))
    bore_az, bore_el, _, _, n = erfa.ufunc.tpors(xi, eta, az, el)  # ERFA: the tangent point
    assert (n >= 1).all()
    for k, s in enumerate(doc["sightings"]):
        s.update(azimuth_deg=float(np.degrees(bore_az[k]) % 360), elevation_deg=float(np.degrees(bore_el[k])),
                 miss_x_px=float(x_px[k]), miss_y_px=float(y_px[k]))
    return doc["sightings"]


def _instrument(api, camera) -> dict:
    r = api.client.post("/api/v1/instruments", headers=api.h("supervisor"), json={
        "kind": "phototheodolite", "serial": f"PT-{uuid.uuid4().hex[:8]}",
        **({"camera": camera} if camera else {})})
    assert r.status_code == 201, r.text
    return r.json()


def _session(api, instrument_id: int) -> int:
    r = api.client.post("/api/v1/sessions", headers=api.h("observer"), json={
        "method": "time_angle", "instrument_id": instrument_id, "site": SITE,
        "eop": {"dut1_s": EOP[0], "xp_arcsec": EOP[1], "yp_arcsec": EOP[2]}})
    assert r.status_code == 201, r.text
    return r.json()["id"]


def test_stored_session_applies_the_instruments_camera(api, frames):
    inst = _instrument(api, CAMERA)
    assert inst["camera"] == CAMERA
    sid = _session(api, inst["id"])
    h = api.h("observer")
    assert api.client.post(f"/api/v1/sessions/{sid}/sightings", headers=h, json=frames).status_code == 201
    doc = api.client.get(f"/api/v1/sessions/{sid}/document", headers=h).json()
    assert doc["camera"] == CAMERA and doc["sightings"][0]["miss_x_px"] == frames[0]["miss_x_px"]
    r = api.client.post(f"/api/v1/sessions/{sid}/reduce", headers=h)
    assert r.status_code == 201, r.text
    report = r.json()["report"]
    assert report["provenance"]["miss_distance"]["applied"] == 12
    worst = max(max(abs(x["daz_cos_el_arcsec"]), abs(x["del_arcsec"])) for x in report["sightings"])
    assert worst < 1e-3
    # submitted: the camera is frozen with the context; a later edit of the register leaves it
    r = api.client.patch(f"/api/v1/sessions/{sid}", headers=h, json={"status": "submitted"})
    assert r.status_code == 200, r.text
    r = api.client.patch(f"/api/v1/instruments/{inst['id']}", headers=api.h("supervisor"),
                         json={"camera": {**CAMERA, "rotation_deg": 70.0}})
    assert r.status_code == 200 and r.json()["camera"]["rotation_deg"] == 70.0
    doc = api.client.get(f"/api/v1/sessions/{sid}/document", headers=h).json()
    assert doc["camera"]["rotation_deg"] == -20.0


def test_refusals_name_the_field(api, frames):
    bare = _instrument(api, None)
    sid = _session(api, bare["id"])
    h = api.h("observer")
    r = api.client.post(f"/api/v1/sessions/{sid}/sightings", headers=h,
                        json=[frames[0], {k: v for k, v in frames[1].items() if k != "miss_y_px"}])
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "sightings[1].miss_y_px"
    assert api.client.get(f"/api/v1/sessions/{sid}/sightings", headers=h).json() == []  # nothing stored
    assert api.client.post(f"/api/v1/sessions/{sid}/sightings", headers=h, json=frames).status_code == 201
    r = api.client.post(f"/api/v1/sessions/{sid}/reduce", headers=h)
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "camera"
    r = api.client.post("/api/v1/instruments", headers=api.h("supervisor"), json={
        "kind": "phototheodolite", "serial": f"PT-{uuid.uuid4().hex[:8]}",
        "camera": {**CAMERA, "plate_scale_arcsec_per_px": 0}})
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "camera.plate_scale_arcsec_per_px"
    narrow = _instrument(api, {**CAMERA, "field_of_view_x_arcsec": 100.0})
    sid = _session(api, narrow["id"])
    api.client.post(f"/api/v1/sessions/{sid}/sightings", headers=h, json=frames)
    r = api.client.post(f"/api/v1/sessions/{sid}/reduce", headers=h)
    assert r.status_code == 422
    first = next(k for k, s in enumerate(frames) if abs(s["miss_x_px"] * 1.8) > 50)
    assert r.json()["detail"][0]["field"] == f"sightings[{first}].miss_x_px"
    assert "field of view" in r.json()["detail"][0]["message"]
