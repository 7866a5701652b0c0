"""Observed places of 10,000 (star, instant) pairs: StarCal's vectorized path vs a per-pair loop.

The naive way is one ``SkyCoord(...).transform_to(AltAz(...))`` per sighting; it is timed on
200 pairs and scaled up. StarCal's time is the best of 5 (Earth orientation lookup included).
Accuracy is checked against pyerfa ``atco13`` on all 10,000.

    .venv/bin/python bench/observed_places.py
"""

from __future__ import annotations

import time

import astropy.units as u
import erfa
import numpy as np
from astropy.coordinates import AltAz, SkyCoord
from astropy.time import Time
from starcal.astro import Meteo, Site, earth_orientation, observed_places
from starcal.astro.catalog import propagate
from starcal.astro.spherical import ARCSEC_PER_RAD
from starcal.astro.stars import default_catalog
from timing import best

N, N_LOOP = 10_000, 200
REPEAT = 5


def main() -> None:
    rng = np.random.default_rng(7)
    cat = default_catalog()
    stars = cat.take(rng.integers(0, len(cat), N))
    utc = Time("2025-09-20T12:00:00", scale="utc") + np.sort(rng.uniform(0, 0.5, N)) * u.day
    site = Site(36.5, 101.8, 2300.0)
    meteo = Meteo(770.0, 5.0, 0.4, 0.55)
    observed_places(stars.take(np.arange(100)), utc[:100], site, meteo)  # warm caches

    def vectorized():
        eo = earth_orientation(utc)
        return eo, observed_places(stars, utc, site, meteo, eo)

    fast_s, (eo, obs) = best(vectorized, REPEAT)

    loc = site.location()
    tt = utc.tt
    ra, dec, px = propagate(stars, tt.jd1, tt.jd2)
    t0 = time.perf_counter()
    for i in range(N_LOOP):
        t = utc[i]
        t.delta_ut1_utc = eo.dut1_s[i]
        c = SkyCoord(ra=ra[i] * u.rad, dec=dec[i] * u.rad, distance=(1 / max(px[i], 1e-9)) * u.pc)
        c.transform_to(AltAz(obstime=t, location=loc, pressure=770 * u.hPa, temperature=5 * u.deg_C,
                             relative_humidity=0.4, obswl=0.55 * u.um))
    loop_s = (time.perf_counter() - t0) * N / N_LOOP

    aob, zob, *_ = erfa.atco13(ra, dec, 0, 0, px, 0, utc.jd1, utc.jd2, eo.dut1_s,
                               np.radians(site.longitude_deg), np.radians(site.latitude_deg),
                               site.height_m, eo.xp_arcsec / ARCSEC_PER_RAD,
                               eo.yp_arcsec / ARCSEC_PER_RAD, 770.0, 5.0, 0.4, 0.55)
    el = np.pi / 2 - zob
    up = el > np.radians(5)
    mas = ARCSEC_PER_RAD * 1000
    worst_mas = max(np.abs(erfa.anpm(obs.azimuth_rad - aob)[up] * np.cos(el[up])).max() * mas,
                    np.abs(obs.elevation_rad - el)[up].max() * mas)
    print(f"observed places, {N} pairs with distinct instants")
    print(f"  vectorized StarCal : {fast_s:8.3f} s (best of {REPEAT}, Earth orientation included)")
    print(f"  per-pair SkyCoord  : {loop_s:8.1f} s (timed on {N_LOOP}, scaled)")
    print(f"  ratio              : {loop_s / fast_s:8.0f}x")
    print(f"  worst |Δ| vs atco13 above 5°: {worst_mas:.2e} mas over {int(up.sum())} pairs")


if __name__ == "__main__":
    main()
