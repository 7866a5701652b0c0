"""Write examples/: observation files made from known truth by the test generators.

Every file comes from ``tests/generators`` (pyerfa ``atco13`` directly, not StarCal's own
astronomy), and ``examples/truth.json`` records what was hidden in it, so a reduction of an
example can be checked against the truth (tests/ops/test_examples.py does). Run from the
repository root:

    PYTHONPATH=backend:tests python scripts/make_examples.py
"""

from __future__ import annotations

import json
import math
import sys
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
from generators import equal_altitude_truth as ea
from generators.arc_truth import make_night
from generators.pointing_truth import make_session, raw_from_model

ROOT = Path(__file__).resolve().parents[1]
#: the TPOINT terms hidden in the time-angle run and the TPOINT file (arcsec)
TIME_ANGLE_MODEL = {"IA": 45.0, "IE": -12.0, "CA": 8.0, "NPAE": 4.0, "AN": 6.0, "AW": -5.0}
TPOINT_MODEL = {"IA": -30.0, "IE": 15.0, "CA": -6.0, "NPAE": 3.0, "AN": -4.0, "AW": 7.0}
#: personal delay τ of the observer at the pre- and post-campaign calibrations (s)
PE_TAU_S = {"pre": 0.080, "post": 0.110}
SIDEREAL = 1.00273781191135448  # a delay τ of the recorded times moves λ by τ·SIDEREAL seconds


def arc_night() -> tuple[dict, dict]:
    night = make_night(2024, n_pairs=12, noise_arcsec=1.0, ia_arcsec=120.0, ie_arcsec=-8.0)
    truth = {"pointing_error_arcsec": night.truth_delta_arcsec, "sigma_arcsec": night.truth_sigma_arcsec,
             "n_pairs": int(night.truth_diff_arcsec.size), "ia_arcsec": night.ia_arcsec,
             "ie_arcsec": night.ie_arcsec, "latitude_deg": night.latitude_deg,
             "longitude_deg": night.longitude_deg}
    return night.doc, truth


def time_angle() -> tuple[dict, dict]:
    doc, _, _ = make_session(TIME_ANGLE_MODEL, n=40, noise_arcsec=0.5, seed=7)
    return doc, {"terms_arcsec": TIME_ANGLE_MODEL, "noise_arcsec": 0.5, "n": len(doc["sightings"])}


def campaign(which: str, start: datetime) -> tuple[dict, dict]:
    truth = ea.with_truth(ea.Truth(), tau_s=PE_TAU_S[which], noise_arcsec=1.0)
    doc = ea.make_document(truth, [start], seed=11 if which == "pre" else 12, n_stars=12, per_star=10,
                           options={"observer": "Li Wei", "instrument": "TS60 #0421", "grade": 1})
    return doc, {"tau_s": truth.tau_s, "personal_equation_s": truth.tau_s * SIDEREAL,
                 "latitude_deg": truth.latitude_deg, "longitude_deg": truth.longitude_deg}


def tpoint_file() -> tuple[str, dict]:
    rng = np.random.default_rng(5)
    n = 60
    az = rng.uniform(0.0, 2 * math.pi, n)
    el = np.radians(rng.uniform(15.0, 85.0, n))
    raw_az, raw_el = raw_from_model(az, el, TPOINT_MODEL)
    noise = 0.8 / 206264.80624709636
    raw_az = raw_az + rng.normal(0, noise, n) / np.cos(el)
    raw_el = raw_el + rng.normal(0, noise, n)

    def south(a):  # TPOINT's azimuth: south = 0, east = 90
        return np.mod(180.0 - np.degrees(a), 360.0)  # A' = 180° − A

    lines = ["! StarCal example pointing run (synthetic, from scripts/make_examples.py)",
             "! observed AZ/EL, then raw (encoder) AZ/EL, decimal degrees",
             "! azimuths in tpoint convention (South = 0, East = 90)",
             "StarCal example ALTAZ run", ": ALTAZ",
             "+31 41 19.6 2024 3 5 13.0 741 2600.0 0.30"]
    for i in range(n):
        lines.append(f"{south(az[i]):.6f} {math.degrees(el[i]):.6f} "
                     f"{south(raw_az[i]):.6f} {math.degrees(raw_el[i]):.6f}")
    lines.append("END")
    return "\n".join(lines) + "\n", {"terms_arcsec": TPOINT_MODEL, "noise_arcsec": 0.8, "n": n}


def build() -> dict[str, str]:
    """{file name: text} of every example, truth.json included."""
    files, truth = {}, {}
    for name, (doc, t) in {
        "arc-night.json": arc_night(),
        "time-angle.json": time_angle(),
        "pe-pre.json": campaign("pre", datetime(2024, 3, 10, 12, 30, tzinfo=UTC)),
        "pe-post.json": campaign("post", datetime(2024, 10, 2, 11, 0, tzinfo=UTC)),
    }.items():
        files[name] = json.dumps(doc, indent=1, ensure_ascii=False) + "\n"
        truth[name] = t
    files["tpoint.dat"], truth["tpoint.dat"] = tpoint_file()
    files["truth.json"] = json.dumps(truth, indent=2) + "\n"
    return files


def main(out: Path) -> None:
    out.mkdir(exist_ok=True)
    for name, text in build().items():
        (out / name).write_text(text, encoding="utf-8")
        print(f"wrote {out / name}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "examples")
