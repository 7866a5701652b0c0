"""History queries on 10 years / 5,000 synthetic sessions, checked against the generator's truth.

The truth is recomputed here with numpy from the generator's own records (not from the
database): which sessions count (newest reduction version, submitted/approved only), their
Δ, σ and dλ, the mean ± 2σ/3σ limits, adjacent changes against the 0.06 s / 0.08 s band of
GB/T 17943 grade 1 / 2, 12-month validity, and the pre/post pairs of each campaign.
"""

from __future__ import annotations

import os
import statistics
import sys
import threading
import uuid
from datetime import UTC, date, datetime
from pathlib import Path

import numpy as np
import pytest
from fastapi import FastAPI
from fastapi.testclient import TestClient
from sqlalchemy import func, insert, select, text
from starcal.api import errors
from starcal.api.routes import history as history_routes
from starcal.api.security import make_token
from starcal.db import models as m
from starcal.db.base import Base
from starcal.db.session import Database
from starcal.services import history

sys.path.insert(0, str(Path(__file__).resolve().parent))
import synthetic_history as synth  # noqa: E402

IN_CI = os.environ.get("CI", "").lower() in ("1", "true", "yes")
PG_URL = os.environ.get("STARCAL_TEST_DATABASE_URL", "postgresql+psycopg://postgres@127.0.0.1:5432/test")
NOW = datetime(2026, 1, 1, tzinfo=UTC)
#: GB/T 17943 (seed 001 §3): adjacent personal equations differ ≤ 0.06 s (grade 1) / 0.08 s (grade 2)
BAND_S = {1: 0.06, 2: 0.08}
#: and the σ of a point's longitude is at most 0.02 s (grade 1) / 0.04 s (grade 2)
SIGMA_LON_S = {1: 0.02, 2: 0.04}
#: with at least 12 (grade 1) / 6 (grade 2) groups at the point
GROUPS_MIN = {1: 12, 2: 6}


def a_year_on(at: datetime) -> datetime:
    """The same calendar date a year later (29 February → 28 February): 12 calendar months."""
    try:
        return at.replace(year=at.year + 1)
    except ValueError:
        return at.replace(year=at.year + 1, day=28)

KEY = "history-test-key-of-at-least-32-bytes!"


def _pg_available() -> bool:
    try:
        db = Database(PG_URL)
        with db.engine.connect() as c:
            c.execute(text("select 1"))
        db.dispose()
        return True
    except Exception:
        return False


ENGINES = ["sqlite"] + (["postgres"] if IN_CI or _pg_available() else [])


@pytest.fixture(scope="module", params=ENGINES)
def world(request, tmp_path_factory):
    schema = None
    if request.param == "sqlite":
        url = f"sqlite:///{tmp_path_factory.mktemp('hist') / 'h.sqlite3'}"
    else:
        schema = f"hist_{uuid.uuid4().hex[:10]}"
        admin = Database(PG_URL)
        with admin.engine.begin() as c:
            c.execute(text(f'CREATE SCHEMA "{schema}"'))
        admin.dispose()
        sep = "&" if "?" in PG_URL else "?"
        url = f"{PG_URL}{sep}options=-csearch_path%3D{schema}"
    db = Database(url)
    Base.metadata.create_all(db.engine)
    truth = synth.build(db.engine)
    app = FastAPI()
    app.state.database = db
    app.state.secret_key = KEY
    errors.install(app)
    app.include_router(history_routes.router)
    client = TestClient(app)
    client.headers["Authorization"] = "Bearer " + make_token(KEY, 1, "obs1", 3600)
    yield client, truth
    client.close()
    db.dispose()
    if schema:
        admin = Database(PG_URL)
        with admin.engine.begin() as c:
            c.execute(text(f'DROP SCHEMA "{schema}" CASCADE'))
        admin.dispose()


def _get(client, path, **params):
    r = client.get(f"/api/v1/history/{path}", params=params)
    assert r.status_code == 200, r.text
    return r.json()


def _limits_ok(limits, xs):
    xs = np.asarray(xs, float)
    assert limits["n"] == len(xs)
    assert limits["mean"] == pytest.approx(xs.mean(), rel=1e-9, abs=1e-12)
    sd = xs.std(ddof=1)
    assert limits["sigma"] == pytest.approx(sd, rel=1e-9)
    assert limits["upper_3sigma"] == pytest.approx(xs.mean() + 3 * sd, rel=1e-9, abs=1e-12)
    assert limits["lower_2sigma"] == pytest.approx(xs.mean() - 2 * sd, rel=1e-9, abs=1e-12)


def _robust_verdict(value, reference: dict, session_id: int, min_reference: int = 8) -> str:
    """The verdict against median ± k·1.4826·MAD of the reference without the session itself."""
    others = [v for k, v in reference.items() if k != session_id]
    if len(others) < min_reference:
        return "not_enough_history"
    med = statistics.median(others)
    sig = 1.482602218505602 * statistics.median([abs(v - med) for v in others])
    dev = abs(value - med)
    return "out" if dev > 3 * sig else "warning" if dev > 2 * sig else "in"


def test_synthetic_history_is_ten_years_of_5000_sessions(world):
    _client, truth = world
    assert len(truth.sessions) == 5000
    ats = [s["at"] for s in truth.sessions.values()]
    assert (max(ats) - min(ats)).days > 9.5 * 365


def test_requires_credentials(world):
    client, _ = world
    r = client.get("/api/v1/history/pointing", headers={"Authorization": ""})
    assert r.status_code == 401
    assert r.json()["detail"]


def test_pointing_per_instrument_matches_truth(world):
    client, truth = world
    for ins in (3, 11):
        got = _get(client, "pointing", instrument_id=ins)
        series = {s["quantity"]: s for s in got["series"]}
        want = [s for s in truth.counted() if s["instrument_id"] == ins and s["method"] == "arc_length"]
        arc = series["arc_delta"]
        assert [p["session_id"] for p in arc["points"]] == [s["id"] for s in want]
        np.testing.assert_allclose([p["value_arcsec"] for p in arc["points"]],
                                   [s["pointing_error_arcsec"] for s in want], rtol=1e-12)
        np.testing.assert_allclose([p["sigma_arcsec"] for p in arc["points"]],
                                   [s["sigma_arcsec"] for s in want], rtol=1e-12)
        assert [p["n"] for p in arc["points"]] == [s["n_pairs"] for s in want]
        _limits_ok(arc["limits"], [s["pointing_error_arcsec"] for s in want])
        approved = {s["id"]: s["pointing_error_arcsec"] for s in truth.counted(("approved",))
                    if s["instrument_id"] == ins and s["method"] == "arc_length"}
        spec = synth.LIMITS[ins]
        for p, s in zip(arc["points"], want, strict=True):
            assert p["control"] == _robust_verdict(p["value_arcsec"], approved, s["id"])
            assert p["control_n"] == len(approved) - (s["id"] in approved)
            checks = (("pointing_error", abs(s["pointing_error_arcsec"]),
                       spec["arc_pointing_error_max_arcsec"]),
                      ("sigma", s["sigma_arcsec"], spec["arc_sigma_max_arcsec"]))
            fails = [k for k, v, lim in checks if v > lim]
            assert (p["spec"], p["spec_failed"]) == ("out" if fails else "in", fails)
        assert {p["spec"] for p in arc["points"]} == {"in", "out"}
        assert arc["spec_limits"]["pointing_error_max_arcsec"] == spec["arc_pointing_error_max_arcsec"]
        assert arc["control_limits"]["median"] == pytest.approx(statistics.median(approved.values()))
        ta = [s for s in truth.counted() if s["instrument_id"] == ins and s["method"] == "time_angle"]
        for quantity, key in (("ta_daz_cos_el", "daz_cos_el_arcsec"), ("ta_del", "del_arcsec")):
            pts = series[quantity]["points"]
            rms = [s[f"rms_{key}"] for s in ta]
            np.testing.assert_allclose([p["rms_arcsec"] for p in pts], rms, rtol=1e-9)
            limit = spec.get(f"ta_{key.replace('_arcsec', '')}_rms_max_arcsec")
            want_spec = ["no_limits" if limit is None else "out" if x > limit else "in" for x in rms]
            assert [p["spec"] for p in pts] == want_spec
        if ins == 3:
            assert {p["spec"] for p in series["ta_del"]["points"]} == {"in", "out"}
        np.testing.assert_allclose([p["value_arcsec"] for p in series["ta_del"]["points"]],
                                   [s["mean_del_arcsec"] for s in ta], rtol=1e-12)
        _limits_ok(series["ta_daz_cos_el"]["limits"], [s["mean_daz_cos_el_arcsec"] for s in ta])
        assert got["names"]["instruments"][str(ins)] == f"T3000 SN-{ins:04d}"


def test_filters_date_observer_site_status(world):
    client, truth = world
    got = _get(client, "pointing", **{"from": "2019-01-01", "to": "2020-12-31", "observer_id": 5,
                                      "site_id": [2, 4], "method": "arc_length"})
    want = [s for s in truth.counted() if s["method"] == "arc_length" and s["observer_id"] == 5
            and s["site_id"] in (2, 4) and date(2019, 1, 1) <= s["at"].date() <= date(2020, 12, 31)]
    got_ids = sorted(p["session_id"] for s in got["series"] for p in s["points"])
    assert got_ids == sorted(s["id"] for s in want) and want
    returned = _get(client, "pointing", status="returned", instrument_id=2)
    want_ret = [s for s in truth.counted(("returned",)) if s["instrument_id"] == 2
                and s["method"] in ("arc_length", "time_angle")]
    got_ret = {p["session_id"] for s in returned["series"] if s["quantity"] != "ta_del" for p in s["points"]}
    assert got_ret == {s["id"] for s in want_ret} and want_ret


def test_only_newest_reduction_version_counts(world):
    client, truth = world
    got = _get(client, "pointing")
    values = [p["value_arcsec"] for s in got["series"] for p in s["points"]]
    assert max(abs(v) for v in values) < 100  # older versions hold 999
    versions = [p["reduction_version"] for s in got["series"] for p in s["points"]]
    assert 2 in versions
    n_counted = sum(1 for s in truth.counted() if s["method"] == "arc_length")
    assert sum(s["n"] for s in got["series"] if s["quantity"] == "arc_delta") == n_counted


def _pe_truth(truth, obs, ins):
    return [s for s in truth.counted() if s["method"] == "equal_altitude" and s["observer_id"] == obs
            and s["instrument_id"] == ins]


def test_personal_equation_series_changes_and_validity(world):
    client, truth = world
    got = _get(client, "personal-equation", now=NOW.isoformat())
    pairs = {(s["observer_id"], s["instrument_id"]) for s in truth.sessions.values()
             if s["method"] == "equal_altitude"}
    assert {(s["observer_id"], s["instrument_id"]) for s in got["series"]} == pairs
    n_failed_total = 0
    for series in got["series"]:
        want = _pe_truth(truth, series["observer_id"], series["instrument_id"])
        pe = np.array([s["personal_equation_s"] for s in want])
        assert [p["session_id"] for p in series["points"]] == [s["id"] for s in want]
        np.testing.assert_allclose([p["personal_equation_s"] for p in series["points"]], pe, rtol=1e-12)
        np.testing.assert_allclose([p["sigma_s"] for p in series["points"]], [s["sigma_s"] for s in want])
        _limits_ok(series["limits"], pe)
        grade = want[-1]["grade"]
        assert series["grade"] == grade and series["rules"]["change_limit_s"] == BAND_S[grade]
        assert series["rules"]["validity_months"] == 12
        np.testing.assert_allclose([c["change_s"] for c in series["changes"]], np.diff(pe), atol=1e-12)
        in_time = [b["at"].date() <= a_year_on(a["at"]).date()
                   for a, b in zip(want[:-1], want[1:], strict=True)]
        want_pass = (np.abs(np.diff(pe)) <= BAND_S[grade]) & np.array(in_time, dtype=bool)
        assert [c["passed"] for c in series["changes"]] == want_pass.tolist()
        n_failed_total += int((~want_pass).sum())
        expires = a_year_on(want[-1]["at"])
        v = series["validity"]
        assert datetime.fromisoformat(v["expires_at"]) == expires
        left = (expires - NOW).total_seconds() / 86400
        assert v["days_left"] == pytest.approx(left)
        assert v["status"] == ("expired" if left < 0 else "expiring" if left <= 30 else "valid")
        approved = {s["id"]: s["personal_equation_s"] for s in truth.counted(("approved",))
                    if s["method"] == "equal_altitude" and s["observer_id"] == series["observer_id"]
                    and s["instrument_id"] == series["instrument_id"]}
        assert [p["control"] for p in series["points"]] == [
            _robust_verdict(s["personal_equation_s"], approved, s["id"]) for s in want]
        # in specification: enough groups (the synthetic reports have 7) and σ of the point within
        # the grade's limits (φ: 0.2″ passes both), and the change from the one before within the band
        within_band = np.abs(np.diff(pe)) <= BAND_S[grade]
        want_spec = [GROUPS_MIN[grade] > 7 or s["sigma_s"] > SIGMA_LON_S[grade]
                     or (i > 0 and not within_band[i - 1]) for i, s in enumerate(want)]
        assert [p["spec"] == "out" for p in series["points"]] == want_spec
        assert series["stable"] == (bool(want_pass[-1]) and series["latest"]["control"] != "out"
                                    and v["status"] != "expired" and series["latest"]["spec"] == "in")
    assert n_failed_total > 0  # the generator's jumps are caught by the band


def test_grade_filter_and_observer_view(world):
    client, truth = world
    got = _get(client, "personal-equation", grade=1, observer_id=3, now=NOW.isoformat())
    want = [s for s in truth.counted() if s["method"] == "equal_altitude" and s["grade"] == 1
            and s["observer_id"] == 3]
    ids = sorted(p["session_id"] for s in got["series"] for p in s["points"])
    assert ids == sorted(s["id"] for s in want) and want
    assert all(s["rules"]["change_limit_s"] == 0.06 for s in got["series"])


def test_start_up_warms_the_history_cache(world, tmp_path):
    """``starcal serve``'s app reads every session's newest summary in a background thread at
    start-up, so the first dashboard query does not pay for it."""
    from starcal.api.app import create_app
    from starcal.config import Settings

    client, _ = world
    db = client.app.state.database
    history.CACHE.clear()
    app = create_app(Settings(data_dir=tmp_path, database_url=db.engine.url.render_as_string(False)), db)
    with TestClient(app):  # runs the lifespan: the warm-up thread starts
        for thread in threading.enumerate():
            if thread.name == "starcal-warm":
                thread.join(timeout=120)
    with db.engine.connect() as c:
        n_sessions = c.execute(select(func.count(func.distinct(m.Reduction.session_id)))).scalar_one()
    assert n_sessions > 1000 and len(history.CACHE.data[db.engine]) == n_sessions


def test_campaign_pre_post_pairs(world):
    client, truth = world
    got = _get(client, "campaigns", instrument_id=4)
    by_campaign: dict[int, dict] = {}
    for s in truth.counted():
        if s["method"] == "equal_altitude" and s["instrument_id"] == 4:
            by_campaign.setdefault(s["campaign_id"], {})[s["campaign_phase"]] = s
    assert {c["campaign_id"] for c in got["campaigns"]} == set(by_campaign)
    n_full = 0
    for c in got["campaigns"]:
        want = by_campaign[c["campaign_id"]]
        assert c["name"] == f"campaign {c['campaign_id']}"
        if "pre" in want and "post" in want:
            n_full += 1
            pre, post = want["pre"]["personal_equation_s"], want["post"]["personal_equation_s"]
            ch = c["change"]
            assert ch["change_s"] == pytest.approx(post - pre, abs=1e-12)
            assert ch["mean_s"] == pytest.approx((pre + post) / 2, abs=1e-12)
            assert ch["limit_s"] == BAND_S[want["post"]["grade"]]
            assert ch["passed_change"] == (abs(post - pre) <= BAND_S[want["post"]["grade"]])
        else:
            assert c["change"] is None
    assert n_full >= 5


def test_expiry_list_is_sorted_and_counts_states(world):
    client, truth = world
    now = datetime(2025, 8, 1, tzinfo=UTC)
    got = _get(client, "expiry", now=now.isoformat(), warn_days=60)
    left = [i["days_left"] for i in got["items"]]
    assert left == sorted(left)
    want_expired = 0
    for obs, ins in {(i["observer_id"], i["instrument_id"]) for i in got["items"]}:
        last = _pe_truth(truth, obs, ins)[-1]["at"]
        want_expired += a_year_on(last) < now
    assert got["n_expired"] == want_expired
    assert got["n_expiring"] == sum(0 <= i["days_left"] <= 60 for i in got["items"])


def test_summary_answers_in_spec(world):
    client, truth = world
    got = _get(client, "summary", instrument_id=7, now=NOW.isoformat())
    assert got["n_sessions"] == sum(1 for s in truth.counted() if s["instrument_id"] == 7)
    pe_series = _get(client, "personal-equation", instrument_id=7, now=NOW.isoformat())["series"]
    spec_problems = [d for s in pe_series for d in s["problem_details"] if d["kind"] == "spec"]
    pointing_out = [p for p in got["pointing"] if p["latest"]["spec"] == "out"]
    assert got["in_spec"] == (not spec_problems and not pointing_out)
    assert len(got["reasons"]) == len(spec_problems) + len(pointing_out)
    series = [*got["pointing"], *got["personal_equation"]]
    control_out = [p for p in series if p["latest"]["control"] == "out"]
    assert got["in_control"] == (not control_out)
    assert len(got["control_reasons"]) == len(control_out)
    # instrument 3 has limits: its latest arc and time-angle sessions are judged against them
    lim3 = _get(client, "summary", instrument_id=3, method="arc_length", now=NOW.isoformat())
    arc = [p for p in lim3["pointing"] if p["quantity"] == "arc_delta"][0]["latest"]
    assert arc["spec"] in ("in", "out") and arc["spec"] == (
        "out" if abs(arc["value_arcsec"]) > 2.5 or arc["sigma_arcsec"] > 1.2 else "in")
    facets = _get(client, "facets")
    assert sum(i["n_sessions"] for i in facets["instruments"]) == 5000
    assert len(facets["observers"]) == 24


def test_bad_filters_name_the_field(world):
    client, _ = world
    r = client.get("/api/v1/history/pointing", params={"from": "yesterday"})
    assert r.status_code == 422
    assert any("from" in (d.get("field") or "") for d in r.json()["detail"])
    r = client.get("/api/v1/history/personal-equation", params={"grade": 3})
    assert r.status_code == 422


def test_new_reduction_version_replaces_the_memoised_numbers(world):
    """Answers come from memoised scalars per reduction row; a new version must show at once."""
    client, truth = world
    first = _get(client, "pointing", instrument_id=5, method="arc_length")
    again = _get(client, "pointing", instrument_id=5, method="arc_length")
    assert first == again
    sid = first["series"][0]["points"][-1]["session_id"]
    db = client.app.state.database
    with db.engine.begin() as c:
        v = c.execute(select(func.max(m.Reduction.version)).where(m.Reduction.session_id == sid)).scalar()
        rid = c.execute(select(func.max(m.Reduction.id))).scalar() + 1  # ids were given explicitly
        c.execute(insert(m.Reduction).values(
            id=rid, session_id=sid, version=v + 1, method="arc_length", options={}, provenance={},
            sighting_ids=[],
            report={"pointing_error_arcsec": 12.345, "sigma_arcsec": 0.5, "n_pairs": 9},
            created_at=datetime(2026, 1, 2, tzinfo=UTC)))
    got = _get(client, "pointing", instrument_id=5, method="arc_length")["series"][0]
    last = [p for p in got["points"] if p["session_id"] == sid][0]
    got_values = (last["value_arcsec"], last["sigma_arcsec"], last["n"], last["reduction_version"])
    assert got_values == (12.345, 0.5, 9, v + 1)
    assert len(got["points"]) == len(first["series"][0]["points"])
    truth.sessions[sid].update(pointing_error_arcsec=12.345, sigma_arcsec=0.5, n_pairs=9)
