"""Formal errors of a pointing model fitted to a time-angle night read in frame bursts:
burst-wise (each burst one point, StarCal's reduction) against frame-wise (the same frames,
burst labels removed: every frame an independent point, the earlier treatment).

Each night (tests/generators/burst_truth.py ``make_time_angle_bursts``: pyerfa atco13 per
frame, a known TPOINT model, 20 bursts × 15 frames, 0.5″ frame noise, 2″ pointing error per
burst shared by its frames) is fitted both ways. Printed per term: the pull
(fitted − true) / formal error, its standard deviation over the nights (honest errors: 1),
the mean formal error and the actual scatter of the fitted values; then the time per fit.

    .venv/bin/python bench/time_angle_bursts_montecarlo.py [N_NIGHTS]
"""

from __future__ import annotations

import copy
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from generators.burst_truth import make_time_angle_bursts  # noqa: E402
from starcal.exchange import parse_document  # noqa: E402
from starcal.reductions import ReductionContext  # noqa: E402
from starcal.reductions import pointing_session as ps  # noqa: E402

CTX = ReductionContext()
MODEL = {"IA": -300.0, "IE": 40.0, "CA": 15.0, "NPAE": -8.0, "AN": 12.0, "AW": -20.0}


def frame_wise(doc: dict) -> dict:
    out = copy.deepcopy(doc)
    for s in out["sightings"]:
        s.pop("burst")
    return out


def fit(doc: dict) -> tuple[dict, float]:
    parsed = parse_document(doc)
    t0 = time.perf_counter()
    rep = ps.fit_document(parsed, CTX, list(MODEL))
    return rep, time.perf_counter() - t0


def main(n_nights: int) -> None:
    names = list(MODEL)
    out: dict[str, dict[str, list]] = {w: {"value": [], "error": [], "t": []} for w in ("burst", "frame")}
    for seed in range(n_nights):
        night = make_time_angle_bursts(1000 + seed, MODEL)
        for way, doc in (("burst", night.doc), ("frame", frame_wise(night.doc))):
            rep, dt = fit(doc)
            out[way]["value"].append([rep["terms"][k] for k in names])
            out[way]["error"].append([rep["errors"][k] for k in names])
            out[way]["t"].append(dt)
    truth = np.array([MODEL[k] for k in names])
    print(f"{n_nights} nights, 20 bursts x 15 frames, 0.5\" frame noise, 2\" pointing error per burst")
    print(f"{'term':6s} {'pull std burst':>15s} {'pull std frame':>15s} {'formal burst':>13s} "
          f"{'formal frame':>13s} {'actual scatter':>15s}")
    stats = {}
    for way in out:
        v, e = np.array(out[way]["value"]), np.array(out[way]["error"])
        stats[way] = (np.std((v - truth) / e, axis=0, ddof=1), e.mean(axis=0), np.std(v, axis=0, ddof=1))
    for j, k in enumerate(names):
        b, f = stats["burst"], stats["frame"]
        print(f"{k:6s} {b[0][j]:15.2f} {f[0][j]:15.2f} {b[1][j]:12.2f}\" {f[1][j]:12.2f}\" {b[2][j]:14.2f}\"")
    for way in out:
        print(f"{way}-wise: mean pull std {np.mean(stats[way][0]):.2f}, "
              f"{1000 * np.median(out[way]['t']):.0f} ms per reduction + fit")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 200)
