"""Concurrent reductions give their serial answers bit for bit (issue 11 §1).

Earth orientation must reach ERFA per call, never through astropy's process-global IERS table
or ``erfa_astrom`` state: mixed documents (tests/generators/mixed_documents.py: different
``eop`` overrides and tables, different dates; equal altitude, arc length compensated /
classic / without a site, time angle) are reduced from several threads released together by
a barrier, many times over, with the interpreter switching threads every 10 µs so that the
threads interleave inside every ERFA step; the planners (with the arc plan's tablet ephemeris)
join the race. Each answer must equal its serial answer byte for byte, and the serial places
themselves follow ``erfa.atco13`` given each case's own UT1−UTC, xp, yp.
"""

from __future__ import annotations

import json
import sys
import threading
from concurrent.futures import ThreadPoolExecutor

import astropy.units as u
import erfa
import numpy as np
import pytest
from astropy.coordinates.erfa_astrom import ErfaAstromInterpolator, erfa_astrom
from astropy.time import Time
from astropy.utils import iers
from generators.mixed_documents import mixed_documents
from starcal.astro.catalog import propagate
from starcal.astro.eop import EopOverride, earth_orientation
from starcal.astro.places import Site, apparent_places, gast_rad, observed_places
from starcal.astro.spherical import ARCSEC_PER_RAD
from starcal.astro.stars import default_catalog
from starcal.planning import ArcPlanOptions, EqualAltitudePlanOptions, plan_arc_length, plan_equal_altitude
from starcal.reductions import reduce_document

THREADS = 6
ROUNDS = 4
MAS_PER_RAD = ARCSEC_PER_RAD * 1000.0


def _canonical(report: dict) -> str:
    return json.dumps(report, sort_keys=True)


@pytest.fixture(scope="module")
def documents() -> list[dict]:
    return mixed_documents()


@pytest.fixture(scope="module")
def serial(documents) -> list[str]:
    return [_canonical(reduce_document(d)) for d in documents]


@pytest.fixture
def fine_thread_switching():
    """Switch threads every 10 µs (default 5 ms) so the threads interleave within each call."""
    before = sys.getswitchinterval()
    sys.setswitchinterval(1e-5)
    yield
    sys.setswitchinterval(before)


def _race(task, n_tasks: int) -> list[tuple[int, object]]:
    """Run ``task(i)`` for every i, ROUNDS times, from THREADS threads started by one barrier;
    at each moment the threads hold different tasks."""
    barrier = threading.Barrier(THREADS)

    def worker(w: int) -> list[tuple[int, object]]:
        barrier.wait()
        return [((j + w + r) % n_tasks, task((j + w + r) % n_tasks))
                for r in range(ROUNDS) for j in range(n_tasks)]

    with ThreadPoolExecutor(THREADS) as pool:
        return [out for chunk in pool.map(worker, range(THREADS)) for out in chunk]


def test_serial_reductions_are_reproducible_and_differ_between_documents(documents, serial):
    assert [_canonical(reduce_document(d)) for d in documents] == serial
    assert len(set(serial)) == len(serial)
    methods = {json.loads(s)["method"] for s in serial}
    assert methods == {"equal_altitude", "arc_length", "time_angle"}
    sources = [json.loads(s)["provenance"]["eop"]["source"] for s in serial]
    assert sources.count("override") == len(serial) - 1 and "bundled" in sources


def test_mixed_reductions_in_threads_equal_their_serial_answers(documents, serial, fine_thread_switching):
    results = _race(lambda i: _canonical(reduce_document(documents[i])), len(documents))
    assert len(results) == THREADS * ROUNDS * len(documents)
    wrong = [i for i, got in results if got != serial[i]]
    assert wrong == [], f"{len(wrong)}/{len(results)} concurrent answers differ ({sorted(set(wrong))})"


@pytest.fixture(scope="module")
def place_cases():
    """Four Earth orientations (three overrides far apart, one from the table) on four dates,
    each with 20 instants (ERFA at every instant) and 150 (interpolated astrometry)."""
    rng = np.random.default_rng(20261216)
    cat = default_catalog()
    cases = []
    for day, override in (("2018-02-01", EopOverride(0.4, 0.5, -0.2)),
                         ("2020-07-15", EopOverride(-0.6, -0.4, 0.6)),
                         ("2023-11-30", EopOverride(0.0, 0.0, 0.0)),
                         ("2016-05-05", None)):
        for n in (20, 150):
            stars = cat.take(rng.integers(0, len(cat), n))
            utc = Time(f"{day}T00:00:00", scale="utc") + np.sort(rng.uniform(0, 0.4, n)) * u.day
            site = Site(float(rng.uniform(-60, 60)), float(rng.uniform(-180, 180)),
                        float(rng.uniform(0, 3000)))
            cases.append((stars, utc, site, earth_orientation(utc, override)))
    return cases


def _places(case) -> tuple[np.ndarray, ...]:
    stars, utc, site, eo = case
    obs = observed_places(stars, utc, site, eo=eo)
    ra, dec, _ = apparent_places(stars, utc, eo)
    return obs.azimuth_rad, obs.elevation_rad, ra, dec, gast_rad(utc, eo)


def test_serial_places_follow_atco13_with_each_cases_own_earth_orientation(place_cases):
    for case in place_cases:
        stars, utc, site, eo = case
        az, el, *_ = _places(case)
        tt = utc.tt
        ra, dec, px = propagate(stars, tt.jd1, tt.jd2)
        aob, zob, *_ = erfa.atco13(
            ra, dec, 0.0, 0.0, px, 0.0, utc.jd1, utc.jd2, eo.dut1_s, np.radians(site.longitude_deg),
            np.radians(site.latitude_deg), site.height_m, eo.xp_arcsec / ARCSEC_PER_RAD,
            eo.yp_arcsec / ARCSEC_PER_RAD, 0.0, 0.0, 0.0, 0.55)
        up = (np.pi / 2 - zob) > np.radians(5)
        assert np.abs(erfa.anpm(az - aob) * np.cos(el))[up].max() * MAS_PER_RAD < 1e-3
        assert np.abs(el - (np.pi / 2 - zob))[up].max() * MAS_PER_RAD < 1e-3


def test_places_in_threads_equal_their_serial_values(place_cases, fine_thread_switching):
    serial = [_places(c) for c in place_cases]
    results = _race(lambda i: _places(place_cases[i]), len(place_cases))
    wrong = [i for i, got in results
             if not all(np.array_equal(a, b) for a, b in zip(got, serial[i], strict=True))]
    assert wrong == [], f"{len(wrong)}/{len(results)} concurrent place sets differ"


def test_astropy_process_global_state_is_neither_read_nor_replaced(documents, serial, place_cases):
    """A foreign IERS table (polar motion 5", UT1−UTC 0.9 s) and a one-day astrometry
    interpolator installed process-wide change nothing, and stay installed."""
    days = np.arange(57000.0, 61000.0)
    foreign = iers.IERS_B({
        "MJD": days * u.d, "UT1_UTC": np.full(days.size, 0.9) * u.s,
        "PM_x": np.full(days.size, 5.0) * u.arcsec, "PM_y": np.full(days.size, 5.0) * u.arcsec,
        "dX_2000A": np.zeros(days.size) * u.arcsec, "dY_2000A": np.zeros(days.size) * u.arcsec,
    })
    coarse = ErfaAstromInterpolator(1 * u.day)
    places_before = [_places(c) for c in place_cases]
    with iers.earth_orientation_table.set(foreign), erfa_astrom.set(coarse):
        answers = [_canonical(reduce_document(d)) for d in documents]
        places = [_places(c) for c in place_cases]
        assert iers.earth_orientation_table.get() is foreign
        assert erfa_astrom.get() is coarse
    assert answers == serial
    for got, want in zip(places, places_before, strict=True):
        assert all(np.array_equal(a, b) for a, b in zip(got, want, strict=True))


def test_plans_and_their_ephemeris_in_threads_equal_their_serial_plans(documents, serial,
                                                                       fine_thread_switching):
    """The planners (tables on two dates, the arc plan's tablet ephemeris included) raced with
    reductions that carry overrides."""
    tasks = [
        lambda: plan_arc_length(Site(40.0, 116.3, 50.0), Time("2026-12-14T13:00:00", scale="utc"),
                                ArcPlanOptions(n_stars=6, window_s=1200.0)),
        lambda: plan_equal_altitude(Site(-30.0, 20.0, 1000.0), Time("2017-04-01T20:00:00", scale="utc"),
                                    EqualAltitudePlanOptions(n_stars=8, window_s=900.0)),
        lambda: reduce_document(documents[0]),
        lambda: reduce_document(documents[3]),
    ]
    alone = [_canonical(task()) for task in tasks]
    assert alone[2:] == [serial[0], serial[3]]
    assert json.loads(alone[0])["ephemeris"]["targets"][0]["hip"] == 11767
    results = _race(lambda i: _canonical(tasks[i]()), len(tasks))
    wrong = [i for i, got in results if got != alone[i]]
    assert wrong == [], f"{len(wrong)}/{len(results)} concurrent plans or reductions differ ({set(wrong)})"
