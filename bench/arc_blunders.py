"""Wrong-star blunders in arc-length nights: rates of the protected reduction, and its cost.

Each random night (site, date, EOP, index errors, 1" noise, approximate site ±0.5°) is made
by the independent atco13 generator (tests/generators/arc_truth.py) three times: done right,
with one star sighting that reads a catalog neighbour 1–4° from the planned star, and with one
Polaris sighting that reads a neighbour of Polaris, both entered under the planned name.
Printed: how often the bad sighting is rejected alone and named correctly, the worst change of
Δ against the clean night over the pairs not using it, what Δ does unprotected
(options.reject_outliers = false), and the time of both reductions.

    .venv/bin/python bench/arc_blunders.py [N_NIGHTS]
"""

from __future__ import annotations

import copy
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from generators.arc_truth import make_night  # noqa: E402
from starcal.exchange import parse_document  # noqa: E402
from starcal.reductions import arc_length  # noqa: E402
from starcal.reductions.common import ReductionContext  # noqa: E402

CTX = ReductionContext()


def reduce(doc: dict, **options) -> tuple[dict, float]:
    doc = copy.deepcopy(doc)
    doc["options"] = {**doc.get("options", {}), **options}
    parsed = parse_document(doc)
    t0 = time.perf_counter()
    rep = arc_length.reduce(parsed, CTX)
    return rep, time.perf_counter() - t0


def main(n_nights: int) -> None:
    stats = {k: {"rejected": 0, "named": 0, "worst_ddelta": 0.0, "unprotected": []}
             for k in ("star", "polaris")}
    t_on, t_off, false_alarms = [], [], 0
    reduce(make_night(0).doc)  # warm the catalog and astropy caches
    for seed in range(n_nights):
        night = make_night(10_000 + seed, blunders=("star", "polaris"))
        clean, _ = reduce(night.doc)
        false_alarms += bool(clean["rejected"])
        for kind, b in night.blunders.items():
            bad, dt_on = reduce(b.doc)
            off, dt_off = reduce(b.doc, reject_outliers=False)
            t_on.append(dt_on), t_off.append(dt_off)
            keep = [p for p in clean["pairs"] if b.index not in p["star_sightings"] + p["polaris_sightings"]]
            ref = float(np.mean([p["d_minus_k_arcsec"] for p in keep]))
            s = stats[kind]
            s["rejected"] += {e["index"] for e in bad["rejected"]} == {b.index}
            s["named"] += {(e["identified_as"] or {}).get("hip") for e in bad["rejected"]} == {b.hip}
            s["worst_ddelta"] = max(s["worst_ddelta"], abs(bad["pointing_error_arcsec"] - ref))
            s["unprotected"].append(off["pointing_error_arcsec"] - clean["pointing_error_arcsec"])
    print(f"{n_nights} random nights (12 pairs each), neighbour 1–4° away, entered under the planned name")
    print(f"clean nights with any rejection (false alarms): {false_alarms} of {n_nights}")
    for kind, s in stats.items():
        u = np.abs(s["unprotected"])
        print(f"wrong {kind:7s}: rejected alone {100 * s['rejected'] / n_nights:5.1f} %, named "
              f"{100 * s['named'] / n_nights:5.1f} %, worst |Δ − clean| {s['worst_ddelta']:.2e}\"; "
              f"unprotected |Δ error| median {np.median(u):.0f}\", max {np.max(u):.0f}\"")
    on, off = np.median(t_on), np.median(t_off)
    print(f"reduce, protected: median {1e3 * on:.1f} ms; unprotected: {1e3 * off:.1f} ms; "
          f"ratio {on / off:.2f}x")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 100)
