"""frontend/js/wrongstar.js in node: a reading made on a bright star that is not in the plan
(its place computed here by ERFA, refracted, through a circle oriented 30° off north) is named
as that star from the plan's bright-star table alone (nothing but the plan: offline)."""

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
from starcal.astro.spherical import arc_rad
from starcal.astro.stars import default_catalog
from starcal.planning import ArcPlanOptions, plan_arc_length
from starcal.planning.common import POLARIS_HIP

REPO = Path(__file__).resolve().parents[3]
MODULE = REPO / "frontend" / "js" / "wrongstar.js"
RUNNER = Path(__file__).with_name("wrongstar_runner.mjs")
SITE = Site(40.0, 116.3, 50.0)
START = Time("2026-12-14T13:00:00", scale="utc")
METEO = Meteo(pressure_hpa=1008.0, temperature_c=-5.0, relative_humidity=0.4, wavelength_um=0.55)
ORIENT_DEG = 30.0  # the circle's zero is 30° east of north
WRONG_DEG = 0.5


def run_js(payload: dict) -> list:
    node = shutil.which("node")
    if node is None:
        pytest.fail("node not found: the tablet's JS is tested with node (20+)")
    proc = subprocess.run([node, "--experimental-default-type=module", str(RUNNER)],
                          input=json.dumps({"module": str(MODULE), **payload}),
                          capture_output=True, text=True, timeout=120, check=False)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


def iso(t: Time) -> str:
    return t.utc.isot + "Z"


def readings(hips: list[int], t: Time) -> tuple[np.ndarray, np.ndarray]:
    """Encoder readings (deg) of the stars at ``t``: ERFA observed places, refracted, + orientation."""
    cat = default_catalog()
    stars = cat.take(np.array([cat.index_of_hip(h) for h in hips]))
    op = observed_places(stars, t + TimeDelta(np.zeros(len(hips)), format="sec"), SITE, meteo=METEO)
    return (op.azimuth_deg + ORIENT_DEG) % 360.0, op.elevation_deg


def test_a_reading_on_a_bright_unplanned_star_is_named_as_that_star():
    plan = plan_arc_length(SITE, START, ArcPlanOptions(n_stars=8))
    eph = plan["ephemeris"]
    table = eph["bright"]["stars"]
    t_pol, t_star = START + TimeDelta(1700.0, format="sec"), START + TimeDelta(1800.0, format="sec")
    (paz,), (pel,) = readings([POLARIS_HIP], t_pol)
    polaris = {"target": "Polaris", "utc": iso(t_pol), "azimuth_deg": float(paz), "elevation_deg": float(pel)}
    typed = plan["stars"][0]["target"]
    # every bright and planned star's reading at t_star; the test uses the bright ones above 10°
    # with no other star of the table or the plan within 1° (else two stars fit)
    everyone = [s["hip"] for s in table] + [s["hip"] for s in plan["stars"]]
    az, el = readings(everyone, t_star)
    a, e = np.radians(az), np.radians(el)
    sep = np.degrees(arc_rad(a[:, None], e[:, None], a[None, :], e[None, :]))
    np.fill_diagonal(sep, 360.0)
    chosen = [i for i in range(len(table)) if el[i] > 10.0 and sep[i].min() > 1.0]
    assert len(chosen) > 30
    def case(target: str, az_deg: float, el_deg: float) -> dict:
        reading = {"azimuth_deg": float(az_deg), "elevation_deg": float(el_deg)}
        return {"polaris": polaris, "sighting": {"target": target, "utc": iso(t_star), **reading}}

    cases = [case(typed, az[i], el[i]) for i in chosen]
    # and: the typed star's own reading, a reading far from every star, and a bright star typed
    j = len(table)  # plan["stars"][0], the typed one
    cases.append(case(typed, az[j], el[j]))
    far_az, far_el = float((az[chosen[0]] + 7.0) % 360.0), float(el[chosen[0]] + 3.0)
    far_ok = np.degrees(arc_rad(np.radians(far_az), np.radians(far_el), a, e)).min() > 1.0
    cases.append(case(typed, far_az, far_el))
    k, m = chosen[0], chosen[1]
    cases.append(case(table[k]["target"], az[m], el[m]))
    meteo = {"pressure_hpa": METEO.pressure_hpa, "temperature_c": METEO.temperature_c,
             "relative_humidity": METEO.relative_humidity}
    out = run_js({"ephemeris": eph, "meteo": meteo, "cases": cases})
    named = out[:len(chosen)]
    for i, r in zip(chosen, named, strict=True):
        assert r is not None and r["offDeg"] > WRONG_DEG
        assert r["fits"]["target"] == table[i]["target"] and r["fits"]["hip"] == table[i]["hip"]
        assert r["fits"]["bright"] is True
        # the coarse track, refracted on the tablet, lands within 10" of ERFA's refracted place
        assert r["fits"]["offDeg"] * 3600.0 < 10.0
    own, far, typed_bright = out[len(chosen):]
    assert own is None  # the reading fits the typed star: no question
    assert far_ok and far is not None and far["fits"] is None  # questioned, nothing fits
    assert typed_bright["fits"]["target"] == table[m]["target"]  # a bright target is checked too
