"""Node unit tests of the frontend's pure modules (tests/frontend/*.test.mjs, `node --test`),
each given a truth file computed here in Python: astropy's Angle for the DMS parser, ERFA
observed places for "where to point, now" and for the theoretical arcs of pairs whose star
comes from the coarse bright-star table, the server's reduction of the same nights, the
server's planner and MAX_GAP_S for the equal-altitude countdown and the pair timer.
outbox/sync run on fake-indexeddb against a fake server whose ledger is their truth (0 lost,
0 duplicated).

node_modules comes from `npm ci` (the Makefile's lint step does it, `make test` runs lint first).
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from datetime import UTC, datetime
from pathlib import Path

import astropy.units as u
import numpy as np
import pytest
from astropy.coordinates import Angle
from astropy.time import Time, TimeDelta
from starcal.astro import Meteo, Site
from starcal.astro.places import observed_places
from starcal.astro.spherical import arc_rad
from starcal.astro.stars import default_catalog, resolve_targets
from starcal.planning import ArcPlanOptions, EqualAltitudePlanOptions, plan_arc_length, plan_equal_altitude
from starcal.planning.ephemeris import arc_ephemeris
from starcal.reductions import reduce_document
from starcal.reductions.arc_length import MAX_GAP_S

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
SITE = Site(40.0, 116.3, 50.0)
START = Time("2026-12-14T13:00:00", scale="utc")


def run_node(name: str, truth: dict | None, tmp_path: Path) -> int:
    """Run tests/frontend/<name>.test.mjs with its truth; the number of node tests that passed."""
    node = shutil.which("node")
    if node is None:
        pytest.fail("node not found: the frontend's JS is tested with node (20+)")
    if not (REPO / "node_modules" / "fake-indexeddb").is_dir():
        pytest.fail("node_modules is missing: run `npm ci` at the repository root (make lint does)")
    env = {"PATH": str(Path(node).parent) + ":/usr/bin:/bin"}
    if truth is not None:
        path = tmp_path / f"{name}.truth.json"
        path.write_text(json.dumps(truth))
        env["STARCAL_TRUTH"] = str(path)
    proc = subprocess.run([node, "--test", str(HERE / f"{name}.test.mjs")], cwd=REPO, env=env,
                          capture_output=True, text=True, timeout=300, check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out[-6000:]
    passed = int(re.search(r"^# pass (\d+)$", out, re.M).group(1))
    assert re.search(r"^# fail 0$", out, re.M), out[-3000:]
    assert passed >= 1, out
    print(f"{name}: {passed} node tests passed")
    tap = ("Subtest:", "tests ", "suites ", "pass ", "fail ", "cancelled ", "skipped ", "todo ",
           "duration_ms ")
    for line in re.findall(r"^# (.+)$", out, re.M):  # what the tests logged (measured numbers)
        if not line.startswith(tap):
            print(f"  {name}: {line}")
    return passed


def _dms_strings(rng: np.random.Generator, n: int) -> list[tuple[str, float]]:
    cases = []
    for _ in range(n):
        d = int(rng.integers(0, 360))
        m = int(rng.integers(0, 60))
        s = float(np.round(rng.uniform(0, 59.99), 2))
        neg = bool(rng.uniform() < 0.3)
        want = float(Angle(f"{'-' if neg else ''}{d}d{m}m{s}s").deg)
        style = int(rng.integers(0, 7))
        sign = "-" if neg else ""
        text = [f"{sign}{d} {m:02d} {s:05.2f}", f"{sign}{d}°{m:02d}′{s:.2f}″", f"{sign}{d}:{m}:{s}",
                f"{sign}{d}d{m}m{s}s", f"{d} {m} {s} {'S' if neg else 'N'}",
                f"{'W' if neg else 'E'}{d}°{m}'{s}\"",
                f"{sign}{d} {m:02d} {str(s).replace('.', ',')}"][style]
        cases.append((text, want))
    for x in rng.uniform(-400, 400, 100):
        cases.append((f"{x:.7f}", float(Angle(f"{x:.7f}", unit=u.deg).deg)))
    return cases


def test_angles(tmp_path):
    rng = np.random.default_rng(31)
    edges = [0.0, 59.99 / 3600, 359.99999, -0.5, 1 / 60 - 1e-7]
    values = np.concatenate([rng.uniform(-360, 360, 600), edges])
    truth = {
        "parse": _dms_strings(rng, 600),
        "refused": ["", "abc", "40 61 00", "40 30 60", "40.5 30", "1 2 3 4", "--40", "40°30.5′20″"],
        "format": [[float(x), str(Angle(x, u.deg).to_string(unit=u.deg, sep=("°", "′", "″"), precision=1))]
                   for x in values],
    }
    assert run_node("angles", truth, tmp_path) == 3


def test_pairguard(tmp_path):
    rng = np.random.default_rng(32)
    cases = []
    for _ in range(200):
        options = {}
        kind = int(rng.integers(0, 4))
        if kind == 1:
            options = {"mode": "classic"}
        elif kind == 2:
            options = {"mode": "compensated", "max_gap_s": float(np.round(rng.uniform(30, 900), 1))}
        elif kind == 3:
            options = {"max_gap_s": -1}  # not a usable guard: the server's default
        tol = float(np.round(rng.uniform(3, 400), 1))
        mode = "classic" if options.get("mode") == "classic" else "compensated"
        limit = tol if mode == "classic" else (options["max_gap_s"] if kind == 2 else float(MAX_GAP_S))
        dt = float(np.round(rng.uniform(0, 1000), 1))
        cases.append({"options": options, "tolerance_s": tol, "mode": mode, "limit_s": limit,
                      "dt_s": dt, "over": dt > limit})
    assert run_node("pairguard", {"max_gap_s": float(MAX_GAP_S), "cases": cases}, tmp_path) == 2


def test_crossings(tmp_path):
    plan = plan_equal_altitude(SITE, START, EqualAltitudePlanOptions(n_stars=10, max_mag=4.5))
    stars = sorted(plan["stars"], key=lambda s: s["crossing_utc"])
    assert len(stars) >= 6
    ms = [int(datetime.fromisoformat(s["crossing_utc"].replace("Z", "+00:00")).timestamp() * 1000)
          for s in stars]
    rng = np.random.default_rng(33)
    far_deg, early_s = 0.5, 300
    readings = []
    for s, c_ms in zip(stars, ms, strict=True):
        for off_deg, before_s in [(0.0, 0.0), (0.3, 120.0), (-0.7, 10.0), (0.9, 600.0), (0.1, 301.0),
                                  (float(rng.uniform(-2, 2)), float(rng.uniform(-100, 900)))]:
            utc = datetime.fromtimestamp((c_ms - before_s * 1000) / 1000, UTC)
            data = {"target": s["target"], "elevation_deg": plan["altitude_deg"] + off_deg,
                    "utc": utc.isoformat(timespec="milliseconds").replace("+00:00", "Z")}
            kinds = ((["altitude"] if abs(off_deg) > far_deg else [])
                     + (["early"] if before_s > early_s else []))
            readings.append({"data": data, "kinds": kinds})
    lead_ms = rng.uniform(-3.6e6, 3.6e6, len(ms))
    countdowns = [[c, c - int(d), int(np.floor(int(d) / 1000))] for c, d in zip(ms, lead_ms, strict=True)]
    truth = {"plan": plan, "order": [s["target"] for s in stars], "crossing_ms": ms, "readings": readings,
             "countdowns": countdowns, "far_deg": far_deg, "early_s": early_s}
    assert run_node("crossings", truth, tmp_path) == 4


def test_pointnow(tmp_path):
    plan = plan_arc_length(SITE, START, ArcPlanOptions(n_stars=8, max_mag=4.5))
    eph = plan["ephemeris"]
    names = [t["target"] for t in eph["targets"]]
    t0 = Time(eph["start_utc"].rstrip("Z"), scale="utc")
    span_s = (eph["n_times"] - 1) * eph["step_s"]
    rng = np.random.default_rng(34)
    n = 20
    who = np.repeat(np.arange(len(names)), n)
    t_s = rng.uniform(0.0, span_s, who.size)
    p, tc = rng.uniform(800, 1030, who.size), rng.uniform(-25, 30, who.size)
    rh = rng.uniform(0.05, 0.95, who.size)
    when = t0 + TimeDelta(t_s, format="sec")
    op = observed_places(resolve_targets(names).take(who), when, SITE, meteo=Meteo(p, tc, rh, 0.55))
    ms = eph["start_unix_ms"] + 1000.0 * t_s
    places = [{"target": names[w], "ms": float(ms[k]), "azimuth_deg": float(op.azimuth_deg[k]),
               "elevation_deg": float(op.elevation_deg[k]),
               "meteo": {"pressure_hpa": float(p[k]), "temperature_c": float(tc[k]),
                         "relative_humidity": float(rh[k])}}
              for k, w in enumerate(who)]
    # a Polaris sighting read on a circle turned by 123.4567°: its reading is true azimuth + that
    orient = 123.4567
    k0 = int(np.argmax(who == names.index("Polaris"))) if "Polaris" in names else 0
    assert names[who[k0]] == "Polaris"
    t_pol = datetime.fromtimestamp(ms[k0] / 1000, UTC)
    pol_true = observed_places(resolve_targets(["Polaris"]), Time(t_pol), SITE)
    polaris = {"target": "Polaris", "utc": t_pol.isoformat().replace("+00:00", "Z"),
               "azimuth_deg": float((pol_true.azimuth_deg[0] + orient) % 360), "elevation_deg": 40.0}
    encoder = [{**q, "azimuth_deg": (q["azimuth_deg"] + orient) % 360}
               for q in places if q["target"] != "Polaris"]
    truth = {"ephemeris": eph, "true_places": places, "encoder_places": encoder, "polaris_sighting": polaris,
             "orientation_deg": orient, "tolerance_arcsec": 0.01}
    assert run_node("pointnow", truth, tmp_path) == 3


def test_outbox(tmp_path):
    assert run_node("outbox", None, tmp_path) == 3


def test_sync(tmp_path):
    assert run_node("sync", None, tmp_path) == 4


def test_every_node_test_file_has_its_wrapper():
    files = sorted(p.name.removesuffix(".test.mjs") for p in HERE.glob("*.test.mjs"))
    me = "test_every_node_test_file_has_its_wrapper"
    wrapped = sorted(n.removeprefix("test_") for n in globals() if n.startswith("test_") and n != me)
    assert files == wrapped


def test_fieldstate(tmp_path):
    assert run_node("fieldstate", None, tmp_path) == 3


ARC_CASES = {  # the bright-star table's own test cases (tests/core/planning/test_plan_bright_stars.py)
    "beijing-1h": (Site(40.0, 116.3, 50.0), Time("2026-12-14T13:00:00", scale="utc"),
                   ArcPlanOptions(n_stars=6)),
    "south-3h": (Site(-33.9, 18.4, 1200.0), Time("2027-05-02T19:30:00", scale="utc"),
                 ArcPlanOptions(window_s=3 * 3600.0, min_elevation_deg=25.0, n_stars=8, max_mag=3.0)),
}


def _iso_ms(t: Time) -> list[str]:
    return [x[:23] + "Z" for x in np.atleast_1d(t.isot)]


def _coarse_arcs(plan: dict, site: Site, rng: np.random.Generator, per_star: int) -> list[dict]:
    """ERFA arcs Polaris (at t_p) – bright-table star (at t_s, |t_s − t_p| ≤ 900 s), unrefracted,
    at random instants over the whole of both grids."""
    eph, table = plan["ephemeris"], plan["ephemeris"]["bright"]
    span_s = min((eph["n_times"] - 1) * eph["step_s"], (table["n_times"] - 1) * table["step_s"])
    cat = default_catalog()
    stars = table["stars"]
    n = len(stars) * per_star
    t_s = rng.uniform(0.0, span_s, n)
    t_s[::per_star] = 0.0  # the grid's ends: the one-sided Lagrange intervals
    t_s[1::per_star] = span_s
    t_p = np.clip(t_s + rng.uniform(-900.0, 900.0, n), 0.0, span_s)
    t0 = Time(eph["start_utc"].rstrip("Z"), scale="utc")
    rows = np.repeat([cat.index_of_hip(s["hip"]) for s in stars], per_star)
    pol = np.full(n, cat.index_of_hip(11767))
    op = observed_places(cat.take(np.concatenate([rows, pol])),
                         t0 + TimeDelta(np.concatenate([t_s, t_p]), format="sec"), site)
    az, el = op.azimuth_rad, op.elevation_unrefracted_rad
    arc = arc_rad(az[:n], el[:n], az[n:], el[n:])
    names = np.repeat([s["target"] for s in stars], per_star)
    ms0 = eph["start_unix_ms"]
    return [{"target": str(names[k]), "star_ms": ms0 + 1000.0 * t_s[k], "polaris_ms": ms0 + 1000.0 * t_p[k],
             "arc_rad": float(arc[k])} for k in range(n)]


def _read(site: Site, layout: list[tuple[str, str, float]], start: Time,
          rng: np.random.Generator) -> list[dict]:
    """Face-left sightings of (typed name, catalog name, offset_s) read by an instrument with
    index errors and 1" noise, refracted with each sighting's own meteo (as
    tests/core/planning/test_arcmath_js.py)."""
    utc = Time([x.rstrip("Z") for x in _iso_ms(start + TimeDelta([o for *_, o in layout], format="sec"))],
               scale="utc")
    n = len(layout)
    p, tc, rh = rng.uniform(990, 1025, n), rng.uniform(-5, 15, n), rng.uniform(0.2, 0.9, n)
    op = observed_places(resolve_targets([c for _, c, _ in layout]), utc, site, meteo=Meteo(p, tc, rh, 0.55))
    noise = rng.normal(0.0, 1.0 / 3600, (2, n))
    az = (op.azimuth_deg + 40 / 3600 + noise[0] / np.cos(op.elevation_rad)) % 360
    return [{"target": typed, "utc": _iso_ms(utc[i])[0], "face": "L", "client_id": f"c{i}",
             "azimuth_deg": float(az[i]),
             "elevation_deg": float(op.elevation_deg[i] + 12 / 3600 + noise[1, i]),
             "temperature_c": float(tc[i]), "pressure_hpa": float(p[i]), "relative_humidity": float(rh[i])}
            for i, (typed, _, _) in enumerate(layout)]


def _reduce(site: Site, sightings: list[dict]) -> dict:
    doc = {"format": "starcal-observations/1", "method": "arc_length",
           "site": {"latitude_deg": site.latitude_deg, "longitude_deg": site.longitude_deg,
                    "height_m": site.height_m, "approximate": True},
           "sightings": [{k: v for k, v in s.items() if k != "client_id"} for s in sightings]}
    rep = reduce_document(doc)
    assert rep["mode"] == "compensated"
    return rep


def test_arcmath(tmp_path):
    rng = np.random.default_rng(35)
    cases = []
    for name, (site, start, opts) in ARC_CASES.items():
        plan = plan_arc_length(site, start, opts)
        cases.append({"name": name, "ephemeris": plan["ephemeris"],
                      "arcs": _coarse_arcs(plan, site, rng, 16)})
    # one night at 40° N: Polaris, planned stars and bright-table stars named as the tablet writes
    # them after a re-target (the table's name), in lower case, as "HIP n" and in Chinese
    site, start, opts = ARC_CASES["beijing-1h"]
    plan = plan_arc_length(site, start, opts)
    eph = plan["ephemeris"]
    op = observed_places(resolve_targets([s["target"] for s in eph["bright"]["stars"]]),
                         start + TimeDelta(np.full(len(eph["bright"]["stars"]), 600.0), format="sec"), site)
    up = [s for s, e in zip(eph["bright"]["stars"], op.elevation_deg, strict=True) if 20 < e < 80]
    zh = next(s for s in up if s.get("name_zh"))
    others = [s for s in up if s is not zh][:3]
    planned = [s["target"] for s in plan["stars"]]
    typed = [(others[0]["target"], others[0]["target"]), (others[1]["target"].lower(), others[1]["target"]),
             (f"HIP {others[2]['hip']}", others[2]["target"]), (zh["name_zh"], zh["target"])]
    layout, t = [], 60.0
    for k in range(4):
        layout += [("Polaris", "Polaris", t), (planned[k], planned[k], t + 70),
                   ("Polaris", "Polaris", t + 140), (typed[k][0], typed[k][1], t + 210)]
        t += 280
    layout.append(("Polaris", "Polaris", t))
    sightings = _read(site, layout, start, rng)
    night = {"ephemeris": eph, "sightings": sightings, "server": _reduce(site, sightings),
             "coarse_index": [i for i, (ty, _, _) in enumerate(layout)
                              if ty not in planned and ty != "Polaris"]}
    # the same stars both fine (the targets' 60 s, 1e-9° grid) and coarse (the bright table's)
    both_cat = resolve_targets(["Polaris"] + [s["target"] for s in up[:6]])
    both = arc_ephemeris(both_cat, site, start, opts.window_s,
                         bright=both_cat.take(np.arange(1, len(both_cat))))
    truth = {"cases": cases, "night": night, "both": both, "fine_tolerance_arcsec": 0.02}
    assert run_node("arcmath", truth, tmp_path) == 4
