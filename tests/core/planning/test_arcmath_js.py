"""frontend/js/arcmath.js (the tablet's provisional arc residuals) against the Python truth.

The JS runs in node (tests/core/planning/arcmath_runner.mjs) on cases generated here:
refraction removal vs starcal.astro.refraction (< 1e-4"), the arc formula vs
starcal.astro.spherical.arc_rad (< 1e-6"), the ephemeris interpolation vs direct observed
places (< 0.001"), and whole provisional pair residuals vs the server's compensated-mode
reduction of the same sightings (< 0.02").
"""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from astropy.time import Time, TimeDelta
from starcal.astro import Meteo, Site
from starcal.astro.places import observed_places
from starcal.astro.refraction import coefficients, unrefract_rad
from starcal.astro.spherical import ARCSEC_PER_RAD, arc_rad
from starcal.astro.stars import resolve_targets
from starcal.planning import ArcPlanOptions, plan_arc_length
from starcal.reductions import reduce_document

REPO = Path(__file__).resolve().parents[3]
MODULE = REPO / "frontend" / "js" / "arcmath.js"
RUNNER = Path(__file__).with_name("arcmath_runner.mjs")
PLAN_SITE = Site(40.0, 116.3, 50.0)  # the session's (approximate) site
TRUE_SITE = Site(40.004, 116.296, 57.0)  # where the instrument really stands
START = Time("2026-12-14T13:00:00", scale="utc")


def run_js(cases: dict) -> dict:
    node = shutil.which("node")
    if node is None:
        pytest.fail("node not found: the tablet's JS is tested with node (20+)")
    proc = subprocess.run([node, str(RUNNER)], input=json.dumps({"module": str(MODULE), **cases}),
                          capture_output=True, text=True, timeout=120, check=False)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


@pytest.fixture(scope="module")
def plan():
    return plan_arc_length(PLAN_SITE, START, ArcPlanOptions(n_stars=10, max_mag=4.5))


def test_refraction_removal_matches_the_server(plan):
    rng = np.random.default_rng(1)
    n = 400
    el = np.radians(rng.uniform(5.0, 89.9, n))
    el[:4] = np.radians([5.0, 12.0, 45.0, 89.99])
    p = rng.uniform(550.0, 1060.0, n)
    t = rng.uniform(-30.0, 40.0, n)
    rh = rng.uniform(0.0, 1.0, n)
    wl = np.where(rng.uniform(size=n) < 0.8, 0.55, rng.uniform(0.4, 2.0, n))
    wl[:3] = [0.55, 1.0, 200.0]  # 200 µm: ERFA's radio branch
    out = run_js({"refraction": np.stack([el, p, t, rh, wl], axis=1).tolist(),
                  "refco": np.stack([p, t, rh, wl], axis=1).tolist()})
    meteo = Meteo(p, t, rh, wl)
    a_py, b_py = coefficients(meteo)
    a_js, b_js = np.array(out["refco"]).T
    assert np.max(np.abs(a_js - a_py) * ARCSEC_PER_RAD) < 1e-9
    assert np.max(np.abs(b_js - b_py) * ARCSEC_PER_RAD) < 1e-9
    err = np.abs(np.array(out["refraction"]) - unrefract_rad(el, meteo)) * ARCSEC_PER_RAD
    print(f"refraction removal JS vs Python: worst {err.max():.1e}\"")
    assert err.max() < 1e-4


def test_arc_formula_matches_arc_rad():
    rng = np.random.default_rng(2)
    n = 500
    lon1, lon2 = rng.uniform(-2 * np.pi, 4 * np.pi, (2, n))
    lat1, lat2 = rng.uniform(-np.pi / 2, np.pi / 2, (2, n))
    # tiny arcs and near-antipodal ones, where acos would lose precision
    lon2[:100] = lon1[:100] + rng.normal(0, 1e-6, 100)
    lat2[:100] = lat1[:100] + rng.normal(0, 1e-6, 100)
    lon2[100:150] = lon1[100:150] + np.pi + rng.normal(0, 1e-7, 50)
    lat2[100:150] = -lat1[100:150] + rng.normal(0, 1e-7, 50)
    out = run_js({"arcs": np.stack([lon1, lat1, lon2, lat2], axis=1).tolist()})
    err = np.abs(np.array(out["arcs"]) - arc_rad(lon1, lat1, lon2, lat2)) * ARCSEC_PER_RAD
    print(f"arc formula JS vs arc_rad: worst {err.max():.1e}\"")
    assert err.max() < 1e-6


def test_js_interpolation_reproduces_observed_places(plan):
    eph = plan["ephemeris"]
    t0 = Time(eph["start_utc"].rstrip("Z"), scale="utc")
    span = (eph["n_times"] - 1) * eph["step_s"]
    names = [t["target"] for t in eph["targets"]]
    rng = np.random.default_rng(3)
    n = 25
    t_s = rng.uniform(0.0, span, (len(names), n))
    t_s[:, 0] = rng.uniform(0, eph["step_s"], len(names))  # first and last interval
    t_s[:, 1] = span - rng.uniform(0, eph["step_s"], len(names))
    # names as a crew may type them: Polaris by another name, a plan star in lower case / as HIP
    typed = list(names)
    typed[0] = "alpha UMi"
    typed[1] = names[1].lower()
    typed[2] = f"HIP {eph['targets'][2]['hip']}"
    t0_ms = eph["start_unix_ms"]
    queries = [[typed[i], t0_ms + 1000.0 * t_s[i, k]] for i in range(len(names)) for k in range(n)]
    queries += [["Polaris", t0_ms - 1.0], ["Polaris", t0_ms + span * 1000 + 1.0],
                ["Sirius-not-planned", t0_ms + 1e6]]
    out = run_js({"directions": {"ephemeris": eph, "queries": queries}})["directions"]
    assert out[-3:] == [None, None, None]  # outside the grid, or not in the plan
    got = np.array(out[:-3], dtype=float)
    truth = observed_places(resolve_targets(names).take(np.repeat(np.arange(len(names)), n)),
                            t0 + TimeDelta(t_s.ravel(), format="sec"), PLAN_SITE)
    err = arc_rad(got[:, 0], got[:, 1], truth.azimuth_rad, truth.elevation_unrefracted_rad) * ARCSEC_PER_RAD
    print(f"JS ephemeris interpolation vs observed places: worst {err.max():.1e}\"")
    assert err.max() < 0.001


def _night(plan: dict, seed: int, layout: list[tuple[str, float]], meteo_missing: tuple[int, ...] = (),
           faces: dict[int, str] | None = None, typed: dict[int, str] | None = None) -> list[dict]:
    """Sightings read by a simulated instrument (index errors, 1" noise, refracted readings with
    each sighting's own meteo) at start + offset for each (target, offset_s) of ``layout``."""
    rng = np.random.default_rng(seed)
    targets = [t for t, _ in layout]
    utc = START + TimeDelta(np.array([o for _, o in layout]) + rng.uniform(0, 1, len(layout)), format="sec")
    iso = [s[:23] + "Z" for s in utc.isot]  # the tablet's ms
    utc = Time([s.rstrip("Z") for s in iso], scale="utc")
    p = rng.uniform(990.0, 1025.0, len(layout))
    tc = rng.uniform(-5.0, 15.0, len(layout))
    rh = rng.uniform(0.2, 0.9, len(layout))
    op = observed_places(resolve_targets(targets), utc, TRUE_SITE, meteo=Meteo(p, tc, rh, 0.55))
    ia, ie = 40.0 / 3600, 12.0 / 3600
    noise = rng.normal(0.0, 1.0 / 3600, (2, len(layout)))
    out = []
    for i, target in enumerate(targets):
        face = (faces or {}).get(i, "L")
        az = (op.azimuth_deg[i] + ia + noise[0, i] / np.cos(op.elevation_rad[i])
              + (180.0 if face == "R" else 0.0))
        s = {"target": (typed or {}).get(i, target), "utc": iso[i], "azimuth_deg": float(az % 360.0),
             "elevation_deg": float(op.elevation_deg[i] + ie + noise[1, i]), "face": face,
             "client_id": f"c{seed}-{i}"}
        if i not in meteo_missing:
            s.update(temperature_c=float(tc[i]), pressure_hpa=float(p[i]), relative_humidity=float(rh[i]))
        out.append(s)
    return out


def _server(sightings: list[dict]) -> dict:
    doc = {"format": "starcal-observations/1", "method": "arc_length",
           "site": {"latitude_deg": PLAN_SITE.latitude_deg, "longitude_deg": PLAN_SITE.longitude_deg,
                    "height_m": PLAN_SITE.height_m, "approximate": True},
           "sightings": [{k: v for k, v in s.items() if k != "client_id"} for s in sightings]}
    rep = reduce_document(doc)
    assert rep["mode"] == "compensated"
    return rep


def _layouts(plan: dict) -> list[dict]:
    stars = [s["target"] for s in plan["stars"]]
    # 1: the guided sequence P S P S ... P, 40-200 s between readings (bracketed, last preceding)
    rng = np.random.default_rng(5)
    t, seq = 60.0, []
    for s in stars:
        seq += [("Polaris", t), (s, t + rng.uniform(40, 200))]
        t = seq[-1][1] + rng.uniform(40, 200)
    seq.append(("Polaris", t))
    # 2: irregular: a star before any Polaris (following), two stars between two Polaris, a
    #    gap over 900 s (preceding), a star last (preceding); typed names; missing meteo
    irregular = [(stars[0], 30.0), ("Polaris", 100.0), (stars[1], 180.0), (stars[2], 260.0),
                 ("Polaris", 330.0), (stars[3], 400.0), ("Polaris", 1500.0), (stars[4], 1600.0),
                 ("Polaris", 1700.0), (stars[5], 1800.0)]
    return [
        {"layout": seq, "seed": 11},
        {"layout": seq[:5], "seed": 12},  # P S P S P: two bracketed pairs
        {"layout": seq[:4], "seed": 13},  # P S P S: the e2e sequence (bracketed, then preceding)
        {"layout": irregular, "seed": 14, "meteo_missing": (2, 6),
         "typed": {1: "alpha UMi", 3: stars[2].upper()}},
    ]


def test_provisional_residuals_match_the_servers_compensated_mode(plan):
    nights = []
    for spec in _layouts(plan):
        sightings = _night(plan, spec["seed"], spec["layout"], spec.get("meteo_missing", ()),
                           typed=spec.get("typed"))
        nights.append(sightings)
    out = run_js({"nights": [{"ephemeris": plan["ephemeris"], "sightings": s} for s in nights]})["nights"]
    worst_dk = worst_res = 0.0
    kinds = set()
    for sightings, prov in zip(nights, out, strict=True):
        rep = _server(sightings)
        assert prov["n_pairs"] == rep["n_pairs"]
        by_star = {p["star_index"]: p for p in prov["pairs"]}
        for row in rep["pairs"]:
            mine = by_star[row["star_sightings"][0]]
            assert mine["pairing"] == row["pairing"]
            assert sorted(mine["polaris_indices"]) == row["polaris_sightings"]
            kinds.add(row["pairing"])
            worst_dk = max(worst_dk, abs(mine["d_minus_k_arcsec"] - row["d_minus_k_arcsec"]))
            worst_res = max(worst_res, abs(mine["residual_arcsec"] - row["residual_arcsec"]))
            assert mine["dt_s"] == pytest.approx(row["dt_s"], abs=1e-6)
        assert prov["delta_arcsec"] == pytest.approx(rep["pointing_error_arcsec"], abs=0.02)
        if rep["sigma_arcsec"] is not None:
            assert prov["sigma_arcsec"] == pytest.approx(rep["sigma_arcsec"], abs=0.02)
    print(f"provisional vs server compensated mode: worst |Δ(d−K)| {worst_dk:.1e}\", "
          f"worst |Δ residual| {worst_res:.1e}\"")
    assert kinds == {"bracketed", "preceding", "following"}
    assert worst_dk < 0.02 and worst_res < 0.02


def test_face_right_and_unplanned_or_out_of_window_sightings_are_left_out(plan):
    stars = [s["target"] for s in plan["stars"]]
    layout = [("Polaris", 60.0), (stars[0], 120.0), ("Polaris", 180.0), (stars[1], 240.0), ("Polaris", 300.0),
              (stars[2], 360.0), ("Polaris", 420.0), ("Polaris", 5500.0), (stars[3], 5560.0)]
    sightings = _night(plan, 21, layout, faces={3: "R"})
    out = run_js({"nights": [{"ephemeris": plan["ephemeris"], "sightings": sightings}]})["nights"][0]
    # star 1 is face right (the tablet computes face left only); the last pair is past the grid
    assert [p["star_index"] for p in out["pairs"]] == [1, 5]
    assert {p["pairing"] for p in out["pairs"]} == {"bracketed"}
    none = run_js({"nights": [{"ephemeris": None, "sightings": sightings}]})["nights"][0]
    assert none["pairs"] == [] and none["delta_arcsec"] is None
