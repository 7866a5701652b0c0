"""Wrong-star blunders in equal altitude: recovery rates of the robust start against the 3σ rule alone.

Nights from tests/generators/equal_altitude_truth.wrong_star_night: random site, date,
altitude (30–60°) and stars, 12 stars × 10 sightings, 1–2" noise; one planned star's
sightings are atco13 readings of a catalog neighbour 1–4° away, entered under the planned
name. Each night is reduced three ways: as StarCal does (robust start, then the 3σ rule),
the naive way (the 3σ rule alone: option reject_stars = false), and without that star
(the reference). Printed: the share of nights whose personal equation lies within 0.5σ of
the reference, with all of that star's sightings rejected, with at most 3 others rejected,
with the neighbour named, with the group kept whenever the reference keeps it; the worst
error in σ; clean-night false star rejections; the time.

    .venv/bin/python bench/equal_altitude_blunders.py [N_NIGHTS]   (default 50)
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from generators import equal_altitude_truth as gen  # noqa: E402
from starcal.exchange import parse_document  # noqa: E402
from starcal.reductions.common import ReductionContext  # noqa: E402
from starcal.reductions.equal_altitude import reduce  # noqa: E402


def score(rep: dict, ref: dict, wrong: gen.WrongStar) -> dict:
    """One night's outcome against the reference (the night without the wrong star)."""
    rejected = {r["index"]: r for r in rep["rejected"]}
    ident = [rejected[i]["identified_as"] for i in wrong.indices if i in rejected]
    return {
        "err_sigma": abs(rep["personal_equation_s"] - ref["personal_equation_s"])
        / ref["sigma_personal_equation_s"],
        "all_rejected": set(wrong.indices) <= set(rejected),
        "others": len(set(rejected) - set(wrong.indices)),
        "named": bool(ident) and all(x is not None and x["hip"] == wrong.sighted_hip for x in ident),
        "group_kept": rep["groups"][0]["rejected_group"] <= ref["groups"][0]["rejected_group"],
    }


def summary(name: str, rows: list[dict], seconds: float) -> None:
    n = len(rows)
    err = np.array([r["err_sigma"] for r in rows])
    print(f"{name:<22} within 0.5σ {np.mean(err < 0.5):6.1%}"
          f"  star rejected {np.mean([r['all_rejected'] for r in rows]):6.1%}"
          f"  ≤3 others {np.mean([r['others'] <= 3 for r in rows]):6.1%}"
          f"  named {np.mean([r['named'] for r in rows]):6.1%}"
          f"  group kept {np.mean([r['group_kept'] for r in rows]):6.1%}"
          f"  worst {err.max():9.2f}σ  {seconds / n * 1000:6.1f} ms/night")


def main() -> None:
    n_nights = int(sys.argv[1]) if len(sys.argv) > 1 else 50
    ctx = ReductionContext()
    robust, naive, t_robust, t_naive, clean_star_rejections, seps = [], [], 0.0, 0.0, 0, []
    reduce(parse_document(gen.wrong_star_night(0)[0]), ctx)  # warm: catalog, EOP tables
    for seed in range(n_nights):
        doc, wrong, _truth = gen.wrong_star_night(seed)
        seps.append(wrong.separation_deg)
        ref = reduce(parse_document(gen.without(doc, wrong.indices)), ctx)
        clean_star_rejections += ref["groups"][0]["n_stars_rejected"]
        t0 = time.perf_counter()
        rep = reduce(parse_document(doc), ctx)
        t_robust += time.perf_counter() - t0
        t0 = time.perf_counter()
        rep_naive = reduce(parse_document({**doc, "options": {"reject_stars": False}}), ctx)
        t_naive += time.perf_counter() - t0
        robust.append(score(rep, ref, wrong))
        naive.append(score(rep_naive, ref, wrong))
    print(f"{n_nights} random nights, one wrong star each ({min(seps):.1f}–{max(seps):.1f}° from the "
          "planned one), 12 stars × 10 sightings")
    summary("robust start + 3σ", robust, t_robust)
    summary("3σ rule alone (naive)", naive, t_naive)
    fail_naive = sum(r["err_sigma"] >= 0.5 for r in naive)
    fail_robust = sum(r["err_sigma"] >= 0.5 for r in robust)
    print(f"nights off by ≥ 0.5σ: naive {fail_naive}, robust {fail_robust}; "
          f"time ratio robust / naive = {t_robust / t_naive:.2f}")
    print(f"false star rejections on the {n_nights} clean reference nights: {clean_star_rejections}")


if __name__ == "__main__":
    main()
