"""Ten years of synthetic calibration history (5,000 sessions) with the truth kept aside.

Used by tests/api/test_history*.py (answers checked against ``History.truth``) and
bench/history.py (latency). Reports have the shapes and sizes of the real reductions:
arc-length pairs, time-angle sightings, equal-altitude groups with stars and checks.
Instruments 3 and 11 carry arc-length and time-angle limits (:data:`LIMITS`).
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field
from datetime import UTC, datetime, timedelta

from sqlalchemy import insert
from sqlalchemy.engine import Engine
from starcal.db import models as m

START = datetime(2016, 1, 1, 20, 0, tzinfo=UTC)
END = datetime(2025, 12, 31, 20, 0, tzinfo=UTC)
SPAN_DAYS = (END - START).days
#: the specification of two instruments (the others have none)
LIMITS = {3: {"arc_pointing_error_max_arcsec": 2.5, "arc_sigma_max_arcsec": 1.2,
              "ta_daz_cos_el_rms_max_arcsec": 2.2, "ta_del_rms_max_arcsec": 2.9},
          11: {"arc_pointing_error_max_arcsec": 6.0, "arc_sigma_max_arcsec": 1.1}}
_NO_LIMITS = dict.fromkeys(("arc_pointing_error_max_arcsec", "arc_sigma_max_arcsec",
                            "ta_daz_cos_el_rms_max_arcsec", "ta_del_rms_max_arcsec"))


@dataclass
class History:
    instruments: list[int]
    observers: list[int]
    sites: list[int]
    #: session id → dict(method, status, at, instrument_id, observer_id, site_id, values…, campaign…)
    sessions: dict[int, dict] = field(default_factory=dict)

    def counted(self, statuses=("submitted", "approved")) -> list[dict]:
        return sorted((s for s in self.sessions.values() if s["status"] in statuses),
                      key=lambda s: (s["at"], s["id"]))


def _arc_report(rng: random.Random, delta: float, sigma: float, n_pairs: int, at: datetime) -> dict:
    res = [rng.gauss(delta, sigma) for _ in range(n_pairs)]
    mean = sum(res) / n_pairs
    sd = (sum((r - mean) ** 2 for r in res) / (n_pairs - 1)) ** 0.5
    pairs = [{"target": f"HIP {rng.randint(1000, 99999)}",
              "polaris_utc": (at + timedelta(minutes=3 * i)).isoformat(),
              "star_utc": (at + timedelta(minutes=3 * i, seconds=60)).isoformat(), "dt_s": 60.0,
              "measured_arc_deg": 40 + i, "theoretical_arc_deg": 40 + i + r / 3600, "residual_arcsec": r,
              "tolerance_1as_s": 30.0, "tolerance_05as_s": 15.0, "within_tolerance": True,
              "pairing": "preceding", "star_azimuth_deg": rng.uniform(0, 360),
              "star_elevation_deg": rng.uniform(15, 75)} for i, r in enumerate(res)]
    return {"method": "arc_length", "mode": "compensated", "pointing_error_arcsec": mean, "sigma_arcsec": sd,
            "n_pairs": n_pairs, "pairs": pairs,
            "provenance": {"catalog": "Hipparcos-2", "eop": {"source": "IERS", "predicted": False},
                           "software_version": "0.1.0"}}


def _ta_report(rng: random.Random, daz: float, dele: float, n: int) -> dict:
    rows = [{"target": f"HIP {rng.randint(1000, 99999)}", "azimuth_deg": rng.uniform(0, 360),
             "elevation_deg": rng.uniform(15, 75), "daz_cos_el_arcsec": rng.gauss(daz, 1.5),
             "del_arcsec": rng.gauss(dele, 1.5)} for _ in range(n)]

    def stats(key):
        xs = [r[key] for r in rows]
        mu = sum(xs) / n
        return mu, (sum((x - mu) ** 2 for x in xs) / (n - 1)) ** 0.5

    (ma, sa), (me, se) = stats("daz_cos_el_arcsec"), stats("del_arcsec")
    return {"method": "time_angle", "n": n, "mean_daz_cos_el_arcsec": ma, "mean_del_arcsec": me,
            "sigma_daz_cos_el_arcsec": sa, "sigma_del_arcsec": se, "sightings": rows}


def _ea_report(rng: random.Random, pe: float, sigma: float, grade: int) -> dict:
    groups = [{"group": str(g + 1), "latitude_deg": 39.9 + rng.gauss(0, 1e-4), "longitude_deg": 116.3,
               "n_sightings": 168, "n_stars": 14,
               "stars": [{"target": f"HIP {rng.randint(1000, 99999)}", "azimuth_deg": rng.uniform(0, 360),
                          "mean_residual_arcsec": rng.gauss(0, 0.8), "n": 12} for _ in range(14)],
               "rejected": []} for g in range(7)]
    return {"method": "equal_altitude", "latitude_deg": 39.9, "longitude_deg": 116.3,
            "sigma_latitude_arcsec": 0.2, "sigma_longitude_s": sigma, "unit_weight_rms_arcsec": 1.4,
            "personal_equation_s": pe, "sigma_personal_equation_s": sigma, "n_groups": 7, "groups": groups,
            "checks": [{"rule": "groups_min", "value": 7, "limit": 6, "unit": "groups", "passed": True}],
            "rule_set": {"name": "GB/T 17943-2000", "edition": "2000", "grade": grade}}


def build(engine: Engine, n_sessions: int = 5000, seed: int = 20261214) -> History:
    """Insert users, instruments, sites, campaigns, sessions and reductions; return the truth."""
    rng = random.Random(seed)
    n_ins, n_obs, n_sites = 12, 24, 6
    with engine.begin() as c:
        c.execute(insert(m.User), [{"id": i + 1, "username": f"obs{i + 1}", "full_name": f"Observer {i + 1}",
                                    "role": "observer", "password_hash": "x", "active": True,
                                    "created_at": START} for i in range(n_obs)])
        c.execute(insert(m.Instrument), [{"id": i + 1, "kind": "theodolite", "model": "T3000",
                                          "serial": f"SN-{i + 1:04d}", "owner": "", "notes": "",
                                          "created_at": START, **_NO_LIMITS, **LIMITS.get(i + 1, {})}
                                         for i in range(n_ins)])
        c.execute(insert(m.Site), [{"id": i + 1, "name": f"Site {i + 1}", "latitude_deg": 30 + i,
                                    "longitude_deg": 100 + i, "height_m": 50.0, "approximate": False,
                                    "notes": "", "created_at": START} for i in range(n_sites)])
    hist = History(list(range(1, n_ins + 1)), list(range(1, n_obs + 1)), list(range(1, n_sites + 1)))

    # personal-equation calibrations: 40 observer × instrument series, pre/post per campaign
    n_pe = n_sessions // 5
    pairs = [(1 + k % n_obs, 1 + (k + k // n_obs) % n_ins) for k in range(40)]  # 40 distinct
    per_series = n_pe // len(pairs)
    sessions, reductions, campaigns = [], [], []
    sid = rid = cid = 0
    statuses = ["approved"] * 8 + ["submitted", "returned"]

    def add(method, at, ins, obs, site, report, status, values, campaign_id=None, phase=None, versions=1):
        nonlocal sid, rid
        sid += 1
        sessions.append({"id": sid, "title": f"s{sid}", "method": method, "status": status,
                         "observer_id": obs,
                         "instrument_id": ins, "site_id": site, "campaign_id": campaign_id,
                         "campaign_phase": phase, "options": {}, "notes": "", "started_at": at,
                         "created_at": at, "updated_at": at, "review_comment": ""})
        for v in range(1, versions + 1):
            rid += 1
            rep = report if v == versions else {**report, **{k: 999.0 for k in values}}
            reductions.append({"id": rid, "session_id": sid, "version": v, "method": method, "options": {},
                               "provenance": {}, "report": rep, "sighting_ids": [],
                               "created_at": at + timedelta(hours=v)})
        hist.sessions[sid] = {"id": sid, "method": method, "status": status, "at": at, "instrument_id": ins,
                              "observer_id": obs, "site_id": site, "campaign_id": campaign_id,
                              "campaign_phase": phase, **values}

    for k, (obs, ins) in enumerate(pairs):
        grade = 1 + k % 2
        base_pe = rng.uniform(-0.15, 0.15)
        at = START + timedelta(days=rng.uniform(0, 60))
        step_days = SPAN_DAYS / per_series
        for j in range(per_series):
            phase = "pre" if j % 2 == 0 else "post"
            if phase == "pre":
                cid += 1
                campaigns.append({"id": cid, "name": f"campaign {cid}", "observer_id": obs,
                                  "instrument_id": ins,
                                  "notes": "", "created_at": at})
            if rng.random() < 0.05:
                base_pe += rng.choice([-1, 1]) * 0.12  # a jump: the change band must catch it
            pe = base_pe + rng.gauss(0, 0.02)
            sigma = abs(rng.gauss(0.02, 0.005)) + 0.005
            rep = _ea_report(rng, pe, sigma, grade)
            add("equal_altitude", at, ins, obs, 1 + k % n_sites, rep, rng.choice(statuses),
                {"personal_equation_s": pe, "sigma_s": sigma, "grade": grade}, cid, phase,
                versions=2 if rng.random() < 0.1 else 1)
            at += timedelta(days=step_days * rng.uniform(0.5, 1.3))

    for _ in range(n_sessions - len(sessions)):
        at = START + timedelta(days=rng.uniform(0, SPAN_DAYS), seconds=rng.uniform(0, 3600))
        ins, obs, site = rng.randint(1, n_ins), rng.randint(1, n_obs), rng.randint(1, n_sites)
        status = rng.choice(statuses + ["draft"])
        versions = 2 if rng.random() < 0.1 else 1
        if rng.random() < 0.75:
            delta_true = 0.5 * ins + rng.gauss(0, 0.6)
            rep = _arc_report(rng, delta_true, 1.0, rng.randint(8, 24), at)
            add("arc_length", at, ins, obs, site, rep, status,
                {"pointing_error_arcsec": rep["pointing_error_arcsec"], "sigma_arcsec": rep["sigma_arcsec"],
                 "n_pairs": rep["n_pairs"]}, versions=versions)
        else:
            rep = _ta_report(rng, rng.gauss(1.0, 0.8), rng.gauss(-2.0, 0.8), rng.randint(10, 30))
            add("time_angle", at, ins, obs, site, rep, status,
                {**{k: rep[k] for k in ("mean_daz_cos_el_arcsec", "mean_del_arcsec",
                                        "sigma_daz_cos_el_arcsec", "sigma_del_arcsec", "n")},
                 # RMS about zero of the sightings' residuals, straight from the rows
                 **{f"rms_{k}": (sum(r[k] ** 2 for r in rep["sightings"]) / rep["n"]) ** 0.5
                    for k in ("daz_cos_el_arcsec", "del_arcsec")}}, versions=versions)
    with engine.begin() as c:
        c.execute(insert(m.Campaign), campaigns)
        for i in range(0, len(sessions), 1000):
            c.execute(insert(m.ObservationSession), sessions[i:i + 1000])
        for i in range(0, len(reductions), 1000):
            c.execute(insert(m.Reduction), reductions[i:i + 1000])
    return hist
