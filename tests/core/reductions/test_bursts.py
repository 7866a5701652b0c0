"""Frame bursts: per-frame instants, the outlying frame rejected within its burst, per-burst
mean against the star's place (pyerfa atco13) at the burst's mean instant, scatter against
np.polyfit per burst, and refusals by name."""

from __future__ import annotations

import numpy as np
import pytest
from generators.arc_truth import iso, observe
from generators.pointing_truth import EOP, METEO, SITE
from starcal.astro.stars import default_catalog
from starcal.errors import InputError
from starcal.exchange import parse_document
from starcal.reductions import ReductionContext, reduce_document
from starcal.reductions.bursts import screen

AS = 180 * 3600 / np.pi
N_FRAMES, STEP_S, NOISE = 20, 0.02, 0.3


@pytest.fixture(scope="module")
def night():
    """Six stars, a 20-frame burst each at 50 Hz, 0.3″ noise; frame 7 of every burst 25″ off."""
    rng = np.random.default_rng(9)
    cat = default_catalog()
    lat, lon, h = SITE["latitude_deg"], SITE["longitude_deg"], SITE["height_m"]
    mjd0 = 60370.15
    bright = np.flatnonzero(cat.mag < 3.0)
    az0, el0 = observe(cat, bright, np.full(bright.size, mjd0), lat, lon, h, EOP, METEO)
    stars = bright[(np.degrees(el0) > 25) & (np.degrees(el0) < 75)][:6]
    idx = np.repeat(stars, N_FRAMES)
    mjd = mjd0 + (np.repeat(np.arange(6) * 60.0, N_FRAMES) + np.tile(np.arange(N_FRAMES) * STEP_S, 6)) / 86400
    az, el = observe(cat, idx, mjd, lat, lon, h, EOP, METEO)
    read_az = az + rng.normal(0, NOISE / AS, az.size) / np.cos(el)
    read_el = el + rng.normal(0, NOISE / AS, el.size)
    blunders = np.arange(6) * N_FRAMES + 7
    read_el[blunders] += 25 / AS
    utc = iso(mjd)
    doc = {"format": "starcal-observations/1", "method": "time_angle", "site": SITE,
           "eop": {"dut1_s": EOP[0], "xp_arcsec": EOP[1], "yp_arcsec": EOP[2]},
           "sightings": [{"target": f"HIP {int(cat.hip[k])}", "utc": utc[i], "burst": f"b{i // N_FRAMES}",
                          "azimuth_deg": float(np.degrees(read_az[i])),
                          "elevation_deg": float(np.degrees(read_el[i])),
                          "pressure_hpa": METEO[0], "temperature_c": METEO[1], "relative_humidity": METEO[2],
                          "wavelength_um": METEO[3]} for i, k in enumerate(idx)]}
    mid = mjd0 + (np.arange(6) * 60.0 + np.mean(np.arange(N_FRAMES) * STEP_S)) / 86400
    return doc, blunders, observe(cat, stars, mid, lat, lon, h, EOP, METEO)


def test_outlying_frames_are_rejected_within_their_bursts(night):
    doc, blunders, (mid_az, mid_el) = night
    rep = reduce_document(parse_document(doc), ReductionContext())
    block = rep["provenance"]["bursts"]
    assert block["frames_rejected"] == 6
    assert [r["sighting"] for b in block["bursts"] for r in b["rejected"]] == list(blunders)
    # every other frame is reduced, each at its own instant; a burst is one time-angle reading
    assert len(rep["sightings"]) == 6
    used = {f for r in rep["sightings"] for f in r["frames"]}
    assert used.isdisjoint(blunders) and len(used) == 6 * N_FRAMES - 6
    res = np.array([[r["daz_cos_el_arcsec"], r["del_arcsec"]] for r in rep["sightings"]])
    assert np.abs(res).max() < 5 * NOISE
    for j, b in enumerate(block["bursts"]):
        assert (b["burst"], b["n_frames"], b["n_used"], b["screened"]) == (f"b{j}", 20, 19, True)
        # the mean frame is the star's place at the burst's mean instant (atco13), within noise
        # (the mean instant of the 19 kept frames differs from the 20-frame one by < 0.01 s)
        tol = 4 * NOISE / np.sqrt(19) + 0.2
        daz = ((b["mean_azimuth_deg"] - np.degrees(mid_az[j]) + 180) % 360 - 180) * 3600 * np.cos(mid_el[j])
        assert abs(daz) < tol and abs(b["mean_elevation_deg"] * 3600 - np.degrees(mid_el[j]) * 3600) < tol
        assert b["scatter_arcsec"] == pytest.approx(NOISE, rel=0.45)


def test_vectorized_lines_against_polyfit():
    rng = np.random.default_rng(2)
    n = [7, 12, 5, 30]
    labels = [f"g{j}" for j, m in enumerate(n) for _ in range(m)]
    t = np.concatenate([np.sort(rng.uniform(0, 2, m)) for m in n])
    az = np.concatenate([100 + 10 * j + 0.004 * t[sum(n[:j]):sum(n[:j + 1])] for j in range(4)])
    el = np.concatenate([40 + 3 * j - 0.002 * t[sum(n[:j]):sum(n[:j + 1])] for j in range(4)])
    az = az + rng.normal(0, 0.5 / 3600, az.size)
    el = el + rng.normal(0, 0.5 / 3600, el.size)
    keep, out = screen(labels, ["Vega"] * len(labels), az, el, t, list(range(len(labels))))
    assert keep.all()
    for j, m in enumerate(n):
        s = slice(sum(n[:j]), sum(n[:j + 1]))
        x = (az[s] - az[s][0]) * np.cos(np.radians(el[s])) * 3600
        y = (el[s] - el[s][0]) * 3600
        rx = x - np.polyval(np.polyfit(t[s], x, 1), t[s])
        ry = y - np.polyval(np.polyfit(t[s], y, 1), t[s])
        expected = np.sqrt(np.sum(rx ** 2 + ry ** 2) / (2 * (m - 2)))
        assert out[j]["scatter_arcsec"] == pytest.approx(expected, rel=1e-9)
        assert out[j]["mean_elevation_deg"] == pytest.approx(np.mean(el[s]), abs=1e-12)


def test_small_bursts_are_not_screened_and_a_burst_is_one_star(night):
    doc = {**night[0], "sightings": [dict(s) for s in night[0]["sightings"][:4]]}
    doc["sightings"][2]["elevation_deg"] += 0.01
    rep = reduce_document(parse_document(doc), ReductionContext())
    b = rep["provenance"]["bursts"]["bursts"][0]
    assert (b["n_frames"], b["n_used"], b["screened"], b["rejected"]) == (4, 4, False, [])
    mixed = {**night[0], "sightings": [dict(s) for s in night[0]["sightings"][18:22]]}
    mixed["sightings"][3]["burst"] = "b0"
    with pytest.raises(InputError) as exc:
        reduce_document(parse_document(mixed), ReductionContext())
    assert exc.value.field == "sightings[3].burst" and "mixes" in exc.value.problems[0].message
