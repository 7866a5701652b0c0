"""Ray-traced refraction of 10,000 readings: one vectorized call vs a per-reading loop.

Times the direct form (reading → vacuum, as arc length uses it) and the inverse (computed
place → observed, fixed-point), each against the same model called reading by reading
(timed on 300 and scaled), and against SLALIB's Fortran sla_REFRO in a loop when pyslalib is
installed. Then the two-term (ERFA refco) vs ray-trace table for the standard atmosphere.

    .venv/bin/python bench/refraction.py
"""

from __future__ import annotations

import math

import numpy as np
from starcal.astro import refraction as two_term
from starcal.astro import refraction_raytrace as rt
from starcal.astro.refraction import Meteo
from starcal.astro.spherical import ARCSEC_PER_RAD
from timing import best

N, N_LOOP = 10_000, 300
STANDARD = Meteo(1013.25, 15.0, 0.5, 0.55)  # sea level, latitude 45°, 0.0065 K/m


def main() -> None:
    rng = np.random.default_rng(11)
    el = np.radians(rng.uniform(5.0, 90.0, N))
    p, t, rh = rng.uniform(600, 1040, N), rng.uniform(-25, 35, N), rng.uniform(0.1, 0.9, N)
    h, lat = rng.uniform(0, 4000, N), np.radians(rng.uniform(-60, 60, N))
    meteo = Meteo(p, t, rh, 0.55)

    fast_s, el_true = best(lambda: rt.unrefract_rad(el, meteo, h, lat), 3)
    inv_s, el_back = best(lambda: rt.refract_rad(el_true, meteo, h, lat), 3)

    def loop(fn):
        for i in range(N_LOOP):
            fn(el[i], Meteo(p[i], t[i], rh[i], 0.55), h[i], lat[i])
    loop_s = best(lambda: loop(rt.unrefract_rad), 1)[0] * N / N_LOOP
    loop_inv_s = best(lambda: loop(rt.refract_rad), 1)[0] * N / N_LOOP
    print(f"ray trace, {N:,} readings 5-90°, random meteo/height/latitude")
    print(f"  observed -> vacuum: {fast_s * 1e3:7.1f} ms vectorized; per-reading loop "
          f"{loop_s:6.2f} s ({loop_s / fast_s:,.0f}x)")
    print(f"  vacuum -> observed: {inv_s * 1e3:7.1f} ms vectorized; per-reading loop "
          f"{loop_inv_s:6.2f} s ({loop_inv_s / inv_s:,.0f}x); round trip worst "
          f"{np.abs(el_back - el).max() * ARCSEC_PER_RAD * 1e6:.3f} µas")
    try:
        from pyslalib import slalib
    except ImportError:
        print("  (pyslalib not installed: no sla_REFRO comparison)")
    else:
        def sla_loop():
            return [slalib.sla_refro(math.pi / 2 - el[i], h[i], t[i] + 273.15, p[i], rh[i], 0.55, lat[i],
                                     0.0065, 1e-9) for i in range(N)]
        sla_s, ref = best(sla_loop, 1)
        err = np.abs(el - el_true - np.array(ref)) * ARCSEC_PER_RAD
        print(f"  SLALIB sla_REFRO (Fortran, eps 1e-9) in a loop: {sla_s * 1e3:.0f} ms "
              f"({sla_s / fast_s:.1f}x); worst difference {err.max():.1e}\"")

    print("\nstandard atmosphere (1013.25 hPa, 15 °C, RH 0.5, 0.55 µm, sea level, 45°, 0.0065 K/m)")
    print("| elevation | two-term (ERFA refco) | ray trace | ray trace − two-term |")
    print("|---|---|---|---|")
    grid = np.radians([5.0, 7.0, 10.0, 15.0, 20.0, 45.0])
    r2 = two_term.refraction_of_observed_rad(grid, STANDARD) * ARCSEC_PER_RAD
    r3 = rt.refraction_of_observed_rad(grid, STANDARD) * ARCSEC_PER_RAD
    for e, a, b in zip(np.degrees(grid), r2, r3, strict=True):
        print(f"| {e:.0f}° | {a:.3f}\" | {b:.3f}\" | {b - a:+.3f}\" |")
    mas = ARCSEC_PER_RAD * 1e3
    trip2 = (two_term.unrefract_rad(two_term.refract_rad(grid, STANDARD), STANDARD) - grid) * mas
    trip3 = (rt.unrefract_rad(rt.refract_rad(grid, STANDARD), STANDARD) - grid) * mas
    print("forward then inverse (mas): two-term " + ", ".join(f"{x:+.1f}" for x in trip2)
          + "; ray trace " + ", ".join(f"{x:+.4f}" for x in trip3))


if __name__ == "__main__":
    main()
