"""The arc-length plan's bright-star table: what it costs and how good it is.

Prints, for a 1 h (default), 3 h and 6 h window at 40° N:
- plan-building CPU time with the table vs without (``ArcPlanOptions(bright_table=False)``), best
  of several runs, and the ratio;
- the tracks alone: one vectorized ``observed_places`` call (as the plan makes them, inside
  its one call with the targets' tracks) vs the naive way, one call per bright star;
- the table's size (stars, bytes of JSON as the API sends it, and gzip'd) beside the whole plan;
- the interpolation error of the tracks (the tablet's 4-point Lagrange on 1e-3° values) vs
  direct observed places at 2000 random instants.

    .venv/bin/python bench/plan_bright_stars.py
"""

from __future__ import annotations

import gzip
import json
import time
import warnings

import numpy as np
from astropy.time import Time, TimeDelta
from starcal.astro import Site, observed_places
from starcal.astro.spherical import ARCSEC_PER_RAD, arc_rad
from starcal.astro.stars import default_catalog
from starcal.planning import ArcPlanOptions, plan_arc_length

SITE = Site(40.0, 116.3, 50.0)
START = Time("2026-12-14T13:00:00", scale="utc")
RUNS = 15


def best_s(fn, runs: int = RUNS) -> float:
    """Best CPU time of ``fn`` [s] (process time: the 2-core machine is shared, wall time drifts)."""
    out = []
    for _ in range(runs):
        t0 = time.process_time()
        fn()
        out.append(time.process_time() - t0)
    return min(out)


def best_pair_s(fn_a, fn_b, runs: int = RUNS) -> tuple[float, float]:
    """Best times of two functions run alternately (a loaded machine drifts between runs)."""
    a, b = [], []
    for _ in range(runs):
        a.append(best_s(fn_a, 1))
        b.append(best_s(fn_b, 1))
    return min(a), min(b)


def lagrange4(track: dict, step_s: float, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    az, el = np.radians(track["azimuth_deg"]), np.radians(track["elevation_deg"])
    v = np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], axis=-1)
    x = t_s / step_s
    j = np.clip(np.floor(x).astype(int) - 1, 0, az.size - 4)
    u = x - j
    w = [-(u - 1) * (u - 2) * (u - 3) / 6, u * (u - 2) * (u - 3) / 2,
         -u * (u - 1) * (u - 3) / 2, u * (u - 1) * (u - 2) / 6]
    p = sum(w[k][:, None] * v[j + k] for k in range(4))
    return np.mod(np.arctan2(p[:, 1], p[:, 0]), 2 * np.pi), np.arctan2(p[:, 2], np.hypot(p[:, 0], p[:, 1]))


def max_error_arcsec(plan: dict, n: int = 2000) -> float:
    table = plan["ephemeris"]["bright"]
    cat = default_catalog()
    rng = np.random.default_rng(1)
    k = rng.integers(0, len(table["stars"]), n)
    t_s = rng.uniform(0.0, (table["n_times"] - 1) * table["step_s"], n)
    rows = np.array([cat.index_of_hip(table["stars"][i]["hip"]) for i in k])
    t0 = Time(table["start_utc"].rstrip("Z"), scale="utc")
    op = observed_places(cat.take(rows), t0 + TimeDelta(t_s, format="sec"), SITE)
    err = 0.0
    for i in np.unique(k):
        sel = k == i
        az, el = lagrange4(table["stars"][i], table["step_s"], t_s[sel])
        d = arc_rad(az, el, op.azimuth_rad[sel], op.elevation_unrefracted_rad[sel]) * ARCSEC_PER_RAD
        err = max(err, float(d.max()))
    return err


def main() -> None:
    warnings.simplefilter("ignore")
    cat = default_catalog()
    plan_arc_length(SITE, START)  # warm caches
    for window_s in (3600.0, 3 * 3600.0, 6 * 3600.0):
        with_o = ArcPlanOptions(window_s=window_s)
        bare_o = ArcPlanOptions(window_s=window_s, bright_table=False)
        plan = plan_arc_length(SITE, START, with_o)
        with_s, bare_s = best_pair_s(lambda o=with_o: plan_arc_length(SITE, START, o),
                                     lambda o=bare_o: plan_arc_length(SITE, START, o))
        table = plan["ephemeris"]["bright"]
        grid = TimeDelta(np.arange(table["n_times"]) * table["step_s"], format="sec")
        t0 = Time(table["start_utc"].rstrip("Z"), scale="utc")
        rows = [cat.index_of_hip(s["hip"]) for s in table["stars"]]

        def naive(rows=rows, grid=grid, t0=t0):
            for i in rows:  # the naive way: one ERFA call per bright star
                observed_places(cat.take(np.full(grid.size, i)), t0 + grid, SITE)

        def vectorized(rows=rows, grid=grid, t0=t0):  # the same tracks in one call
            idx = np.repeat(np.array(rows, dtype=int), grid.size)
            observed_places(cat.take(idx), t0 + TimeDelta(np.tile(grid.sec, len(rows)), format="sec"), SITE)

        naive_s = best_s(naive, 3)
        one_s = best_s(vectorized)
        table_bytes = len(json.dumps(table).encode())
        plan_bytes = len(json.dumps(plan).encode())
        gzip_bytes = len(gzip.compress(json.dumps(table).encode()))
        print(f"window {window_s / 3600:.0f} h: {len(table['stars'])} bright stars × {table['n_times']} "
              f"instants; table {table_bytes / 1000:.1f} kB JSON ({gzip_bytes / 1000:.1f} kB gzip) of a "
              f"{plan_bytes / 1000:.1f} kB plan")
        print(f"  plan with the table {with_s * 1000:.0f} ms, without {bare_s * 1000:.0f} ms: "
              f"ratio {with_s / bare_s:.2f} (+{(with_s - bare_s) * 1000:.0f} ms); "
              f"the tracks alone: one vectorized call {one_s * 1000:.0f} ms vs one call per star "
              f"{naive_s * 1000:.0f} ms ({naive_s / one_s:.0f}x)")
        print(f"  max interpolation error vs direct observed places: {max_error_arcsec(plan):.2f}\" "
              f"(bound 30\")")


if __name__ == "__main__":
    main()
