"""Fit a pointing model: StarCal's vectorized fit vs a per-point loop, and correcting readings.

Data: the MMT run tests/data/pytelpoint/k_and_e.dat (80 points, six basic terms) and a
synthetic run of 20,000 points (seven terms, 1" noise). StarCal's time covers
``pointing_model.fit`` (design matrix, SVD, errors, correlations, residuals, outliers).
The naive way builds the normal equations point by point with ``math`` and solves them
(the textbook loop); it is timed on the same points. ``correct_readings`` (vectorized
fixed-point inversion) is compared with a per-reading loop of the same iteration.
Agreement of the two ways is printed too.

    .venv/bin/python bench/pointing_model.py
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from starcal.reductions import pointing_model as pm
from starcal.reductions.tpoint_file import read_tpoint
from timing import best

AS = 206264.80624709636
MMT = Path(__file__).resolve().parents[1] / "tests" / "data" / "pytelpoint" / "k_and_e.dat"
TERMS7 = ("IA", "IE", "CA", "NPAE", "AN", "AW", "TF")
TRUTH = {"IA": 350.0, "IE": -42.0, "CA": 25.0, "NPAE": -12.0, "AN": 18.0, "AW": -9.0, "TF": 7.5}


def _row(name, a_n, e):
    """Residual (raw − ideal: ΔA·cos E, ΔE) of one term for one point: −Δ, TPOINT formulas in
    A' = π − A (north-based ΔA = −ΔA')."""
    a = math.pi - a_n
    da, de = _delta(name, a, e)
    return -da, -de


def _delta(name, a, e):
    if name == "IA":
        return math.cos(e), 0.0
    if name == "IE":
        return 0.0, 1.0
    if name == "CA":
        return 1.0, 0.0
    if name == "NPAE":
        return math.sin(e), 0.0
    if name == "AN":
        return math.sin(a) * math.sin(e), -math.cos(a)
    if name == "AW":
        return math.cos(a) * math.sin(e), math.sin(a)
    if name == "TF":
        return 0.0, -math.cos(e)
    raise ValueError(name)


def naive_fit(az, el, raz, rel, terms):
    m = len(terms)
    ata = [[0.0] * m for _ in range(m)]
    aty = [0.0] * m
    for a, e, ra, re in zip(az, el, raz, rel, strict=True):
        da = (ra - a + math.pi) % (2 * math.pi) - math.pi
        ys = (da * math.cos(e) * AS, (re - e) * AS)
        rows = [_row(t, a, e) for t in terms]
        for k in range(2):
            for i in range(m):
                aty[i] += rows[i][k] * ys[k]
                for j in range(m):
                    ata[i][j] += rows[i][k] * rows[j][k]
    return np.linalg.solve(np.array(ata), np.array(aty))


def naive_correct(az, el, model):
    out_a, out_e = [], []
    for ra, re in zip(az, el, strict=True):
        a, e = ra, re
        for _ in range(4):
            da, de = pm.model_offsets_rad(model, a, e)
            a, e = ra + float(da), re + float(de)
        out_a.append(a % (2 * math.pi))
        out_e.append(e)
    return np.array(out_a), np.array(out_e)


def main() -> None:
    run = read_tpoint(MMT.read_text())
    mmt = pm.PointingData(run.observed_azimuth_rad, run.observed_elevation_rad, run.raw_azimuth_rad,
                          run.raw_elevation_rad)
    rng = np.random.default_rng(1)
    n = 20_000
    az = rng.uniform(0, 2 * np.pi, n)
    el = np.radians(rng.uniform(10, 85, n))
    raz, rel = pm.predict_raw(az, el, TRUTH)
    raz = raz + rng.normal(0, 1 / AS, n) / np.cos(el)
    rel = rel + rng.normal(0, 1 / AS, n)
    big = pm.PointingData(az, el, raz, rel)
    print(f"{'case':<34}{'StarCal':>12}{'naive':>12}{'ratio':>9}   agreement")
    for label, data, terms, rep in (("MMT run, 80 points, 6 terms", mmt, pm.BASIC_TERMS, 200),
                                    ("synthetic, 20,000 points, 7 terms", big, TERMS7, 5)):
        t_fast, f = best(lambda d=data, t=terms: pm.fit(d, t), rep)
        t_slow, x = best(lambda d=data, t=terms: naive_fit(d.observed_azimuth_rad, d.observed_elevation_rad,
                                                           d.raw_azimuth_rad, d.raw_elevation_rad, t), 3)
        diff = np.max(np.abs(f.values_arcsec - x))
        print(f"{label:<34}{t_fast * 1e3:>10.2f}ms{t_slow * 1e3:>10.1f}ms{t_slow / t_fast:>8.1f}x"
              f"   max |Δterm| {diff:.1e}″, sky RMS {f.sky_rms_arcsec:.3f}″")
    k = 2000
    t_fast, (ca, ce) = best(lambda: pm.correct_readings(raz[:k], rel[:k], TRUTH), 20)
    t_slow, (na, ne) = best(lambda: naive_correct(raz[:k], rel[:k], TRUTH), 1)
    diff = max(np.abs((ca - na + np.pi) % (2 * np.pi) - np.pi).max(), np.abs(ce - ne).max()) * AS
    print(f"{'correct_readings, 2,000 readings':<34}{t_fast * 1e3:>10.2f}ms{t_slow * 1e3:>10.1f}ms"
          f"{t_slow / t_fast:>8.1f}x   max difference {diff:.1e}″")


if __name__ == "__main__":
    main()
