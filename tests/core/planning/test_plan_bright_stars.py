"""The arc-length plan's bright-star table (planning.ephemeris ``bright``): every catalog star
with Hp ≤ 3.5 in view during the window and not planned, as coarse tracks that the tablet's
4-point Lagrange interpolation turns into the observed places (ERFA, zero pressure) to ≤ 30",
named as the plan names its targets, computed in the plan's one ERFA call."""

from __future__ import annotations

import numpy as np
import pytest
from astropy.time import Time, TimeDelta
from starcal.astro import Site
from starcal.astro.names import display_name, resolve_hip
from starcal.astro.places import observed_places
from starcal.astro.spherical import ARCSEC_PER_RAD, arc_rad
from starcal.astro.stars import default_catalog
from starcal.planning import ArcPlanOptions, ephemeris, plan_arc_length
from starcal.planning.ephemeris import BRIGHT_MAX_MAG, BRIGHT_SAMPLING_MARGIN_DEG, BRIGHT_STEP_S

BOUND_ARCSEC = 30.0
CASES = {
    "beijing-1h": (Site(40.0, 116.3, 50.0), Time("2026-12-14T13:00:00", scale="utc"), ArcPlanOptions()),
    "south-3h": (Site(-33.9, 18.4, 1200.0), Time("2027-05-02T19:30:00", scale="utc"),
                 ArcPlanOptions(window_s=3 * 3600.0, min_elevation_deg=25.0, n_stars=8, max_mag=3.0)),
}


@pytest.fixture(scope="module", params=list(CASES))
def case(request):
    site, start, opts = CASES[request.param]
    return site, start, opts, plan_arc_length(site, start, opts)


def lagrange4(track: dict, step_s: float, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The tablet's interpolation (frontend/js/arcmath.js directionAt), in numpy."""
    az, el = np.radians(track["azimuth_deg"]), np.radians(track["elevation_deg"])
    v = np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], axis=-1)
    x = np.asarray(t_s) / step_s
    j = np.clip(np.floor(x).astype(int) - 1, 0, az.size - 4)
    u = x - j
    w = [-(u - 1) * (u - 2) * (u - 3) / 6, u * (u - 2) * (u - 3) / 2,
         -u * (u - 1) * (u - 3) / 2, u * (u - 1) * (u - 2) / 6]
    p = sum(w[k][:, None] * v[j + k] for k in range(4))
    return np.mod(np.arctan2(p[:, 1], p[:, 0]), 2 * np.pi), np.arctan2(p[:, 2], np.hypot(p[:, 0], p[:, 1]))


def test_tracks_interpolated_at_random_instants_match_direct_observed_places(case):
    site, _, _, plan = case
    table = plan["ephemeris"]["bright"]
    assert table["step_s"] == BRIGHT_STEP_S and table["start_unix_ms"] == plan["ephemeris"]["start_unix_ms"]
    stars = table["stars"]
    assert len(stars) > 20
    span_s = (table["n_times"] - 1) * table["step_s"]
    assert span_s >= plan["window_s"] + 3600.0  # the targets' margins are covered too
    rng = np.random.default_rng(13)
    per_star = 25
    t_s = rng.uniform(0.0, span_s, (len(stars), per_star))
    t_s[:, 0] = 0.0  # both ends (the one-sided Lagrange intervals)
    t_s[:, 1] = span_s
    cat = default_catalog()
    rows = np.array([cat.index_of_hip(s["hip"]) for s in stars])
    t0 = Time(table["start_utc"].rstrip("Z"), scale="utc")
    op = observed_places(cat.take(np.repeat(rows, per_star)), t0 + TimeDelta(t_s.ravel(), format="sec"), site)
    err = np.empty_like(t_s)
    for i, s in enumerate(stars):  # interpolation per track (numpy), truth from the one call above
        assert len(s["azimuth_deg"]) == len(s["elevation_deg"]) == table["n_times"]
        az, el = lagrange4(s, table["step_s"], t_s[i])
        sl = slice(i * per_star, (i + 1) * per_star)
        err[i] = arc_rad(az, el, op.azimuth_rad[sl], op.elevation_unrefracted_rad[sl]) * ARCSEC_PER_RAD
    # measured: ≤ 3" (bench/plan_bright_stars.py), the 1e-3° rounding of the nodes carried through
    # the Lagrange weights; the interpolation itself errs by < 0.1"
    assert err.max() <= BOUND_ARCSEC
    assert err.max() < 5.0


def test_every_bright_star_in_view_is_in_the_table_and_nothing_else(case):
    site, start, opts, plan = case
    table = plan["ephemeris"]["bright"]
    floor = table["elevation_floor_deg"]
    assert floor == max(0.0, opts.min_elevation_deg - 10.0)
    # independent: the whole catalog to the limit, direct places every 60 s over the window
    cat = default_catalog()
    rows = np.flatnonzero(cat.mag <= BRIGHT_MAX_MAG)
    assert rows.size == 266  # Hipparcos-2 Hp ≤ 3.5
    offsets = np.arange(0.0, opts.window_s + 1.0, 60.0)
    op = observed_places(cat.take(np.repeat(rows, offsets.size)),
                         start + TimeDelta(np.tile(offsets, rows.size), format="sec"), site)
    top_deg = np.degrees(op.elevation_unrefracted_rad.reshape(rows.size, offsets.size)).max(axis=1)
    planned = {plan["polaris"]["hip"]} | {s["hip"] for s in plan["stars"]}
    in_view = {int(h) for h in cat.hip[rows[top_deg >= floor]]} - planned
    near = {int(h) for h in cat.hip[rows[top_deg >= floor - BRIGHT_SAMPLING_MARGIN_DEG - 0.1]]} - planned
    got = [s["hip"] for s in table["stars"]]
    assert len(got) == len(set(got))
    assert in_view <= set(got) <= near
    assert len(in_view) <= len(got) <= len(near)
    assert not set(got) & planned
    # the planned stars obey the plan's own magnitude limit even when the table reaches fainter
    assert all(s["mag"] <= opts.max_mag for s in plan["stars"])
    assert [s["mag"] for s in table["stars"]] == sorted(s["mag"] for s in table["stars"])


def test_stars_are_named_as_the_plan_names_its_targets(case):
    _, _, _, plan = case
    for s in plan["ephemeris"]["bright"]["stars"]:
        # the display name, unless it names another star (HIP 89962 and 84012 are both "Sabik")
        assert s["target"] in (display_name(s["hip"]), f"HIP {s['hip']}")
        assert resolve_hip(s["target"]) == s["hip"]  # the server finds the star by that name
    names = {s["target"] for s in plan["stars"]}
    assert all(s["target"] == display_name(s["hip"]) for s in plan["stars"]) and names


def test_the_table_changes_nothing_else_in_the_plan(case):
    site, start, opts, plan = case
    bare = plan_arc_length(site, start, ArcPlanOptions(**{**opts.__dict__, "bright_table": False}))
    assert "bright" not in bare["ephemeris"]
    assert bare["stars"] == plan["stars"] and bare["n_candidates"] == plan["n_candidates"]
    assert bare["ephemeris"]["targets"] == plan["ephemeris"]["targets"]


def test_targets_and_bright_tracks_come_from_one_erfa_call(monkeypatch):
    calls = []
    real = ephemeris.observed_places

    def counted(stars, utc, *a, **kw):
        calls.append(len(stars))
        return real(stars, utc, *a, **kw)

    monkeypatch.setattr(ephemeris, "observed_places", counted)
    site, start, opts = CASES["beijing-1h"]
    plan = plan_arc_length(site, start, opts)
    eph = plan["ephemeris"]
    expected = len(eph["targets"]) * eph["n_times"] + len(eph["bright"]["stars"]) * eph["bright"]["n_times"]
    assert calls == [expected]
