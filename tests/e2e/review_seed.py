"""Seed a running server, over REST only, with the history the review tests look at.

One instrument and one site; an observer's arc-length nights (readings from the independent
atco13 generator, one sighting excluded with a reason), a time-angle night, and three
personal-equation calibrations by equal altitude at a base point, two of them the pre/post
pair of a campaign. Every session is reduced by the server and submitted; all but the
two newest arc-length nights are approved by a supervisor.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from datetime import UTC, datetime, timedelta

import httpx
from generators import equal_altitude_truth as ea
from generators.arc_truth import make_night


@dataclass
class Seeded:
    instrument_id: int
    site_id: int
    observer: tuple[str, str]
    supervisor: tuple[str, str]
    observer_id: int
    arc_sessions: list[int] = field(default_factory=list)
    ta_session: int | None = None
    ea_sessions: list[int] = field(default_factory=list)
    pending_sessions: list[int] = field(default_factory=list)  # submitted, waiting for review
    reports: dict[int, dict] = field(default_factory=dict)  # session id → newest stored report
    excluded_reason: str = "cloud passed over the star"


def _ok(r: httpx.Response, code: int = 200) -> dict:
    assert r.status_code == code, f"{r.request.method} {r.request.url}: {r.status_code} {r.text}"
    return r.json()


def _session(client: httpx.Client, h: dict, body: dict, sightings: list[dict]) -> int:
    sid = _ok(client.post("/api/v1/sessions", json=body, headers=h), 201)["id"]
    _ok(client.post(f"/api/v1/sessions/{sid}/sightings", json=sightings, headers=h), 201)
    return sid


def _reduce_submit(client, h, sid) -> dict:
    rep = _ok(client.post(f"/api/v1/sessions/{sid}/reduce", json={"options": {}}, headers=h), 201)["report"]
    _ok(client.patch(f"/api/v1/sessions/{sid}", json={"status": "submitted"}, headers=h))
    return rep


def seed(api_client: httpx.Client, make_user, token) -> Seeded:
    observer = make_user("observer")
    supervisor = make_user("supervisor")
    h_obs = {"Authorization": f"Bearer {token(*observer)}"}
    h_sup = {"Authorization": f"Bearer {token(*supervisor)}"}
    tag = observer[0].split("-")[-1]
    ins = _ok(api_client.post("/api/v1/instruments", json={"kind": "theodolite", "model": "T3000",
                                                             "serial": f"REV-{tag}"}), 201)
    truth = ea.Truth()
    site = _ok(api_client.post("/api/v1/sites", json={
        "name": f"Review site {tag}", "latitude_deg": truth.latitude_deg + 0.3,
        "longitude_deg": truth.longitude_deg - 0.4, "height_m": truth.height_m, "approximate": True}), 201)
    bp = _ok(api_client.post("/api/v1/base-points", json={
        "name": f"Base point {tag}", "latitude_deg": truth.latitude_deg, "longitude_deg": truth.longitude_deg,
        "height_m": truth.height_m, "sigma_longitude_s": 0.003}), 201)
    obs_id = _ok(api_client.get("/api/v1/auth/me", headers=h_obs))["id"]
    out = Seeded(ins["id"], site["id"], observer, supervisor, obs_id)
    common = {"instrument_id": ins["id"]}

    for k, seed_no in enumerate((11, 12, 13, 14, 15)):
        night = make_night(seed_no, n_pairs=8)
        sightings = [{**s, "client_id": f"arc{seed_no}-{i}"} for i, s in enumerate(night.doc["sightings"])]
        body = {**common, "method": "arc_length", "title": f"arc night {k + 1}", "site": night.doc["site"],
                "started_at": sightings[0]["utc"]}
        sid = _session(api_client, h_obs, body, sightings)
        if k == 0:  # exclude the last star sighting (its pair drops out) with a reason
            rows = _ok(api_client.get(f"/api/v1/sessions/{sid}/sightings"))
            _ok(api_client.patch(f"/api/v1/sessions/{sid}/sightings/{rows[-2]['id']}",
                                 json={"excluded": True, "reason": out.excluded_reason}, headers=h_obs))
        out.reports[sid] = _reduce_submit(api_client, h_obs, sid)
        out.arc_sessions.append(sid)

    night = make_night(21, n_pairs=10, method="time_angle", give_eop=True, site_error_deg=0.0)
    sightings = [{**s, "client_id": f"ta-{i}"} for i, s in enumerate(night.doc["sightings"])]
    body = {**common, "method": "time_angle", "title": "time-angle night", "site": night.doc["site"],
            "eop": night.doc["eop"], "started_at": sightings[0]["utc"]}
    sid = _session(api_client, h_obs, body, sightings)
    out.reports[sid] = _reduce_submit(api_client, h_obs, sid)
    out.ta_session = sid

    camp = _ok(api_client.post("/api/v1/campaigns", json={"name": f"Campaign {tag}", "observer_id": obs_id,
                                                           "instrument_id": ins["id"],
                                                           "base_point_id": bp["id"]}), 201)
    # dated from today: the newest calibration is 350 days old, so it expires within the
    # 30-day warning window whenever the tests run
    today = datetime.now(UTC).replace(hour=13, minute=0, second=0, microsecond=0)
    starts = [today - timedelta(days=560), today - timedelta(days=400), today - timedelta(days=350)]
    phases = [None, "pre", "post"]
    for k, (start, phase) in enumerate(zip(starts, phases, strict=True)):
        doc = ea.make_document(truth, [start], seed=30 + k, n_stars=12, per_star=10)
        sightings = [{**s, "client_id": f"ea{k}-{i}"} for i, s in enumerate(doc["sightings"])]
        body = {**common, "method": "equal_altitude", "title": f"personal equation {k + 1}",
                "site_id": site["id"], "base_point_id": bp["id"], "eop": doc["eop"],
                "options": {"grade": 2}, "started_at": start.isoformat()}
        if phase:
            body.update(campaign_id=camp["id"], campaign_phase=phase)
        sid = _session(api_client, h_obs, body, sightings)
        out.reports[sid] = _reduce_submit(api_client, h_obs, sid)
        out.ea_sessions.append(sid)

    out.pending_sessions = out.arc_sessions[-2:]
    for sid in [*out.arc_sessions[:-2], out.ta_session, *out.ea_sessions]:
        _ok(api_client.post(f"/api/v1/review/sessions/{sid}/decision",
                            json={"decision": "approve", "comment": "checked"}, headers=h_sup))
    return out


_SEEDED: dict[str, Seeded] = {}


def seeded_once(server_url: str, api_client: httpx.Client, make_user, token) -> Seeded:
    """The seed of this server, made once per test session and shared by the review tests."""
    if server_url not in _SEEDED:
        _SEEDED[server_url] = seed(api_client, make_user, token)
    return _SEEDED[server_url]


def sign_in(page, path: str, user: tuple[str, str]) -> None:
    """Open a review page; sign in on its form when asked; wait until the page has drawn."""
    page.goto(path)
    page.wait_for_selector("#login-form, body[data-ready='1']")
    if page.locator("#login-form").count():
        page.fill("#login-user", user[0])
        page.fill("#login-pass", user[1])
        page.click("#login-submit")
    page.wait_for_selector("body[data-ready='1']", timeout=60_000)


def plot_data(page, div_id: str) -> list[dict]:
    """The traces plotly holds in a graph div: name, type and the x/y (or theta/r) arrays."""
    return page.evaluate(
        """(id) => document.getElementById(id).data.map((t) => ({name: t.name, type: t.type,
             x: Array.from(t.x || t.theta || []), y: Array.from(t.y || t.r || [])}))""", div_id)


# --- stored pointing models and the arc research mode (test_review_pointing_models.py) -----------

#: the mount the research-mode night is read through (TPOINT terms, arcsec), as in
#: docs/pointing_model.md's truth-recovery example
ARC_TRUTH_MODEL = {"IA": 100.0, "IE": 20.0, "CA": -15.0, "NPAE": 10.0, "AN": 8.0, "AW": -6.0}
ARC_FIT_TERMS = ["IE", "CA", "NPAE", "AN", "AW"]


@dataclass
class PointingSeed:
    instrument_id: int  # a second instrument: the arc night's, with one model typed in
    arc_session: int  # reduced with options.fit_pointing_terms and that stored model
    model_id: int
    model_name: str
    model_terms: dict[str, float]
    arc_report: dict
    ta_no_instrument: int  # a reduced time-angle session naming no instrument


def seed_pointing_models(api_client: httpx.Client, seeded: Seeded, token) -> PointingSeed:
    """An arc-length night read through :data:`ARC_TRUTH_MODEL` (independent generator
    ``generators.arc_pointing_truth``) on a second instrument with a stored model typed in by
    the supervisor, reduced by the observer with ``fit_pointing_terms`` :data:`ARC_FIT_TERMS`
    and that model's id; and a time-angle night without an instrument."""
    from generators import arc_pointing_truth as apt

    h_obs = {"Authorization": f"Bearer {token(*seeded.observer)}"}
    h_sup = {"Authorization": f"Bearer {token(*seeded.supervisor)}"}
    tag = seeded.observer[0].split("-")[-1]
    ins = _ok(api_client.post("/api/v1/instruments", json={"kind": "theodolite", "model": "TM50",
                                                             "serial": f"ARC-{tag}"}), 201)
    terms = {"IE": 15.0, "CA": -10.0}
    name = f"TM50 ARC-{tag} typed in"
    model = _ok(api_client.post(f"/api/v1/instruments/{ins['id']}/pointing-models",
                                json={"name": name, "terms": terms, "errors": {"IE": 0.5, "CA": 2.0}},
                                headers=h_sup), 201)
    night = apt.make_night(ARC_TRUTH_MODEL, n_pairs=30, seed=7)
    sightings = [{**s, "client_id": f"arcpm-{i}"} for i, s in enumerate(night.doc["sightings"])]
    body = {"instrument_id": ins["id"], "method": "arc_length", "title": "arc night, research mode",
            "site": night.doc["site"], "started_at": sightings[0]["utc"]}
    sid = _session(api_client, h_obs, body, sightings)
    options = {"fit_pointing_terms": ARC_FIT_TERMS, "pointing_model_id": model["id"]}
    rep = _ok(api_client.post(f"/api/v1/sessions/{sid}/reduce", json={"options": options}, headers=h_obs),
              201)["report"]

    ta = make_night(22, n_pairs=8, method="time_angle", give_eop=True, site_error_deg=0.0)
    ta_sightings = [{**s, "client_id": f"ta-noins-{i}"} for i, s in enumerate(ta.doc["sightings"])]
    ta_body = {"method": "time_angle", "title": "time-angle night, no instrument", "site": ta.doc["site"],
               "eop": ta.doc["eop"], "started_at": ta_sightings[0]["utc"]}
    ta_sid = _session(api_client, h_obs, ta_body, ta_sightings)
    _reduce_submit(api_client, h_obs, ta_sid)
    return PointingSeed(ins["id"], sid, model["id"], name, terms, rep, ta_sid)


_POINTING: dict[str, PointingSeed] = {}


def pointing_seeded_once(server_url: str, api_client: httpx.Client, seeded: Seeded, token) -> PointingSeed:
    """:func:`seed_pointing_models` once per server (after :func:`seeded_once`)."""
    if server_url not in _POINTING:
        _POINTING[server_url] = seed_pointing_models(api_client, seeded, token)
    return _POINTING[server_url]
