"""The history's two verdicts and the instrument limits behind them, on SQLite and PostgreSQL.

A known history is written straight into the database: one instrument with limits and 15
approved arc-length nights (Δ ≈ 5 ± 0.5″), one approved wrong-star night (Δ −865″), and two
submitted nights after them (a clean one and a real 6σ shift). The truth is computed here
with the statistics module from those numbers: median and 1.4826·MAD of the *other*
approved sessions, and the limits as set.
"""

from __future__ import annotations

import math
import random
import statistics
from datetime import UTC, datetime, timedelta

import pytest
from sqlalchemy import func, select
from starcal.db import models as m

MAD = 1.482602218505602
T0 = datetime(2025, 3, 1, 20, 0, tzinfo=UTC)
LIMITS = {"arc_pointing_error_max_arcsec": 8.0, "arc_sigma_max_arcsec": 1.5,
          "ta_daz_cos_el_rms_max_arcsec": 3.0, "ta_del_rms_max_arcsec": 2.0}


def _truth(value, others, min_reference=8):
    if len(others) < min_reference:
        return "not_enough_history", None, None
    med = statistics.median(others)
    sig = MAD * statistics.median([abs(v - med) for v in others])
    dev = abs(value - med)
    return ("out" if dev > 3 * sig else "warning" if dev > 2 * sig else "in"), med, sig


def _instrument(api, serial, **limits):
    r = api.client.post("/api/v1/instruments", json={"kind": "theodolite", "model": "T3000", "serial": serial,
                                                     **limits}, headers=api.h("supervisor"))
    assert r.status_code == 201, r.text
    return r.json()


def _add(api, instrument_id, method, status, at, report):
    """A session and its one stored reduction, written as the server stores them."""
    with api.database.session() as db:
        s = m.ObservationSession(title="known", method=method, status=status,
                                 observer_id=api.users["observer"], instrument_id=instrument_id,
                                 options={}, notes="", started_at=at, created_at=at, updated_at=at)
        db.add(s)
        db.flush()
        db.add(m.Reduction(session_id=s.id, version=1, method=method, options={}, provenance={},
                           report={"method": method, **report}, sighting_ids=[], created_at=at))
        db.commit()
        return s.id


def _arc(delta, sigma, n=12, rejected=()):
    return {"pointing_error_arcsec": delta, "sigma_arcsec": sigma, "n_pairs": n, "rejected": list(rejected)}


@pytest.fixture(scope="module")
def known(api):
    ins = _instrument(api, "KNOWN-1", **LIMITS)
    rng = random.Random(5)
    approved = {}
    for k in range(15):
        delta, sigma = round(rng.gauss(5.0, 0.5), 3), round(abs(rng.gauss(1.0, 0.2)), 3)
        approved[_add(api, ins["id"], "arc_length", "approved", T0 + timedelta(days=10 * k),
                      _arc(delta, sigma))] = (delta, sigma)
        if k == 7:  # the wrong-star night, stored before the arc engine rejected such pairs
            blunder = _add(api, ins["id"], "arc_length", "approved", T0 + timedelta(days=10 * k + 1),
                           _arc(-865.0, 2268.0))
            approved[blunder] = (-865.0, 2268.0)
    # a clean submitted night whose reduction rejected one pair (the report's Δ leaves it out)
    rejected = [{"index": 9, "target": "HIP 11767", "residual_arcsec": -7012.4, "reason": "robust 3σ",
                 "identified_as": {"hip": 13847, "name": "Acamar", "residual_arcsec": 0.8}}]
    clean = _add(api, ins["id"], "arc_length", "submitted", T0 + timedelta(days=200),
                 _arc(5.2, 0.9, 11, rejected))
    shifted = _add(api, ins["id"], "arc_length", "submitted", T0 + timedelta(days=210), _arc(9.5, 1.0))
    # time angle: 3 nights are not enough history; RMS from mean, σ and n
    ta = [_add(api, ins["id"], "time_angle", "approved", T0 + timedelta(days=220 + k),
               {"n": 10, "mean_daz_cos_el_arcsec": 1.0 + 1.0 * k, "sigma_daz_cos_el_arcsec": 2.0,
                "mean_del_arcsec": -1.5, "sigma_del_arcsec": 1.0}) for k in range(3)]
    few = _instrument(api, "KNOWN-FEW", **LIMITS)
    for k in range(3):
        _add(api, few["id"], "arc_length", "approved", T0 + timedelta(days=k), _arc(1.0 + k, 0.5))
    return {"ins": ins["id"], "few": few["id"], "approved": approved, "blunder": blunder, "clean": clean,
            "shifted": shifted, "ta": ta}


def _get(api, path, **params):
    r = api.client.get(f"/api/v1/history/{path}", params=params, headers=api.h("observer"))
    assert r.status_code == 200, r.text
    return r.json()


def test_blunder_is_out_of_control_but_its_limits_come_from_the_others(api, known):
    got = _get(api, "pointing", instrument_id=known["ins"], method="arc_length")
    (series,) = got["series"]
    points = {p["session_id"]: p for p in series["points"]}
    approved = known["approved"]
    for sid, p in points.items():
        others = [d for k, (d, _) in approved.items() if k != sid]
        verdict, med, sig = _truth(p["value_arcsec"], others)
        assert p["control"] == verdict, sid
        assert p["control_n"] == len(others)
        assert p["control_z"] == pytest.approx((p["value_arcsec"] - med) / sig, abs=1e-3)
    b = points[known["blunder"]]
    assert b["control"] == "out" and b["control_n"] == 15 and b["control_z"] < -1000
    assert (b["spec"], b["spec_failed"]) == ("out", ["pointing_error", "sigma"])
    # the clean nights stay in control and in specification, whatever the blunder did
    clean_ids = [k for k in approved if k != known["blunder"]] + [known["clean"]]
    assert {points[k]["control"] for k in clean_ids} <= {"in", "warning"}
    assert {points[k]["spec"] for k in clean_ids} == {"in"}
    # a real 6σ shift is out of control and out of specification (|Δ| 9.5″ > 8″) ...
    s = points[known["shifted"]]
    assert (s["control"], s["spec"], s["spec_failed"]) == ("out", "out", ["pointing_error"])
    # ... which mean ± 2σ of every night (the old limits, inflated by the blunder) calls normal
    assert abs(9.5 - series["limits"]["mean"]) < 2 * series["limits"]["sigma"]
    assert series["limits"]["sigma"] > 200
    # the chart's control limits: the median and scale of every approved night
    all_approved = [d for d, _ in approved.values()]
    med = statistics.median(all_approved)
    assert series["control_limits"]["median"] == pytest.approx(med)
    assert series["control_limits"]["sigma"] == pytest.approx(
        MAD * statistics.median([abs(v - med) for v in all_approved]))
    assert series["spec_limits"] == {"pointing_error_max_arcsec": 8.0, "sigma_max_arcsec": 1.5,
                                     "rms_max_arcsec": None}
    # a rejected pair never reaches the history: the point is the report's Δ without it
    assert points[known["clean"]]["value_arcsec"] == 5.2 and points[known["clean"]]["n"] == 11


def test_time_angle_rms_and_not_enough_history(api, known):
    got = _get(api, "pointing", instrument_id=known["ins"], method="time_angle")
    series = {s["quantity"]: s for s in got["series"]}
    for k, p in enumerate(series["ta_daz_cos_el"]["points"]):
        rms = math.sqrt((1.0 + 1.0 * k) ** 2 + 4.0 * 9 / 10)
        assert p["rms_arcsec"] == pytest.approx(rms, rel=1e-12)
        assert p["spec"] == ("out" if rms > 3.0 else "in")
        assert p["control"] == "not_enough_history" and p["control_n"] == 2
    assert [p["spec"] for p in series["ta_daz_cos_el"]["points"]] == ["in", "in", "out"]
    rms_del = math.sqrt(1.5 ** 2 + 0.9)
    assert {(p["spec"], round(p["rms_arcsec"], 9)) for p in series["ta_del"]["points"]} == {
        ("in", round(rms_del, 9))}
    # fewer reference sessions may be asked for: 3 is the least
    got = _get(api, "pointing", instrument_id=known["ins"], method="time_angle", min_reference=3)
    assert {p["control"] for s in got["series"] for p in s["points"]} == {"not_enough_history"}
    r = api.client.get("/api/v1/history/pointing", params={"min_reference": 2}, headers=api.h("observer"))
    assert r.status_code == 422 and r.json()["detail"][0]["field"].endswith("min_reference")


def test_summary_gives_both_verdicts(api, known):
    got = _get(api, "summary", instrument_id=known["ins"])
    assert got["in_spec"] is False and got["in_control"] is False
    spec = {d["quantity"]: d for d in got["reason_details"]}
    assert set(spec) == {"arc_delta", "ta_daz_cos_el"}  # the shifted night; the last time-angle RMS
    assert spec["arc_delta"]["failed"] == ["pointing_error"] and spec["arc_delta"]["value"] == 9.5
    assert spec["ta_daz_cos_el"]["failed"] == ["rms"]
    (ctl,) = got["control_details"]  # time angle: not enough history
    assert ctl["code"] == "pointing_out" and ctl["kind"] == "control" and ctl["quantity"] == "arc_delta"
    # up to the clean night: in spec, in control
    day = (T0 + timedelta(days=205)).date().isoformat()
    got = _get(api, "summary", instrument_id=known["ins"], method="arc_length", to=day)
    assert got["in_spec"] is True and got["in_control"] is True
    assert got["pointing"][0]["latest"]["session_id"] == known["clean"]
    # three approved nights: no control verdict at all
    got = _get(api, "summary", instrument_id=known["few"])
    assert got["in_control"] is None and got["in_spec"] is True
    assert got["pointing"][0]["latest"]["control"] == "not_enough_history"


def test_personal_equation_judged_by_the_instruments_grade(api, known):
    grade1 = _instrument(api, "KNOWN-PE", pe_rule_set="gb/t 17943-2000", pe_grade=1)
    assert grade1["pe_rule_set"] == "GB/T 17943-2000"
    rep = {"personal_equation_s": 0.031, "sigma_personal_equation_s": 0.03, "sigma_longitude_s": 0.03,
           "sigma_latitude_arcsec": 0.2, "n_groups": 12, "rule_set": {"name": "GB/T 17943-2000", "grade": 2}}
    sid = _add(api, grade1["id"], "equal_altitude", "submitted", T0, rep)
    (series,) = _get(api, "personal-equation", instrument_id=grade1["id"], now=T0.isoformat())["series"]
    assert series["rules_from"] == "instrument" and series["grade"] == 1
    assert series["rules"]["change_limit_s"] == 0.06
    p = series["points"][0]
    assert p["session_id"] == sid and (p["spec"], p["spec_failed"]) == ("out", ["point_sigma_longitude_max"])
    assert p["control"] == "not_enough_history"
    # the same session judged by its own grade 2 once the instrument's grade is cleared
    r = api.client.patch(f"/api/v1/instruments/{grade1['id']}", json={"pe_grade": None, "pe_rule_set": None},
                         headers=api.h("supervisor"))
    assert r.status_code == 200 and r.json()["pe_grade"] is None
    (series,) = _get(api, "personal-equation", instrument_id=grade1["id"], now=T0.isoformat())["series"]
    assert series["rules_from"] == "session" and series["grade"] == 2 and series["points"][0]["spec"] == "in"


BAD_LIMITS = [
    ({"arc_sigma_max_arcsec": -1.0}, "arc_sigma_max_arcsec"),
    ({"arc_pointing_error_max_arcsec": 0}, "arc_pointing_error_max_arcsec"),
    ({"ta_del_rms_max_arcsec": 3601}, "ta_del_rms_max_arcsec"),
    ({"ta_daz_cos_el_rms_max_arcsec": "five"}, "ta_daz_cos_el_rms_max_arcsec"),
    ({"pe_grade": 3}, "pe_grade"),
    ({"pe_rule_set": "GB/T 0000-1999"}, "pe_rule_set"),
    ({"arc_limit_arcsec": 5}, "arc_limit_arcsec"),
]


def _count(api):
    with api.database.session() as db:
        return db.scalar(select(func.count()).select_from(m.Instrument))


@pytest.mark.parametrize(("body", "field"), BAD_LIMITS)
def test_bad_instrument_limits_name_the_field_and_store_nothing(api, body, field):
    before = _count(api)
    r = api.client.post("/api/v1/instruments", json={"kind": "theodolite", "serial": f"BAD-{field}", **body},
                        headers=api.h("supervisor"))
    assert r.status_code == 422, r.text
    assert any(d["field"].endswith(field) for d in r.json()["detail"]), r.json()
    assert _count(api) == before
    ins = _instrument(api, f"PATCH-{field}", arc_sigma_max_arcsec=1.0)
    r = api.client.patch(f"/api/v1/instruments/{ins['id']}", json={**body, "notes": "changed"},
                         headers=api.h("supervisor"))
    assert r.status_code == 422 and any(d["field"].endswith(field) for d in r.json()["detail"])
    stored = api.client.get(f"/api/v1/instruments/{ins['id']}", headers=api.h("observer")).json()
    assert stored["arc_sigma_max_arcsec"] == 1.0 and stored["notes"] == ""


def test_instrument_limits_round_trip_audited_supervisors_only(api):
    ins = _instrument(api, "ROUND-1", **LIMITS, pe_grade=2)
    got = api.client.get(f"/api/v1/instruments/{ins['id']}", headers=api.h("observer")).json()
    assert {k: got[k] for k in LIMITS} == LIMITS and got["pe_grade"] == 2 and got["pe_rule_set"] is None
    r = api.client.patch(f"/api/v1/instruments/{ins['id']}", json={"arc_sigma_max_arcsec": None},
                         headers=api.h("supervisor"))
    assert r.status_code == 200 and r.json()["arc_sigma_max_arcsec"] is None
    assert r.json()["arc_pointing_error_max_arcsec"] == 8.0  # the others stay
    r = api.client.patch(f"/api/v1/instruments/{ins['id']}", json={"arc_sigma_max_arcsec": 0.7},
                         headers=api.h("observer"))
    assert r.status_code == 403
    with api.database.session() as db:
        entry = db.scalars(select(m.AuditEntry).where(m.AuditEntry.entity == "instruments",
                                                      m.AuditEntry.entity_id == ins["id"],
                                                      m.AuditEntry.action == "update")).one()
    assert entry.before["arc_sigma_max_arcsec"] == 1.5 and entry.after["arc_sigma_max_arcsec"] is None
