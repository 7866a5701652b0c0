"""A mixed set of exchange documents for the concurrency checks (issue 11 §1), from the
independent atco13 generators: every method, Earth orientation from different overrides and
from the bundled table, different dates, and every places path (observed, apparent of date,
sidereal time for a site estimate)."""

from __future__ import annotations

from datetime import UTC, datetime

from . import equal_altitude_truth as gen
from .arc_truth import make_night

#: (UT1−UTC [s], xp ["], yp ["]) overrides far apart: the polar motions differ by 0.6″ and 0.45″
OVERRIDES = ((0.21, 0.30, 0.10), (-0.35, -0.30, 0.55))


def mixed_documents(n_stars: int = 10, per_star: int = 6, n_pairs: int = 8) -> list[dict]:
    """Nine documents: four equal-altitude groups (two dates × :data:`OVERRIDES`), one from the
    bundled table on a third date; arc length compensated, classic (apparent places) and without
    a site (estimated from GAST); time angle."""
    docs = []
    for k, start in enumerate((datetime(2024, 3, 10, 12, 30, tzinfo=UTC),
                               datetime(2019, 9, 2, 15, 0, tzinfo=UTC))):
        for dut1_s, xp_arcsec, yp_arcsec in OVERRIDES:
            truth = gen.with_truth(gen.Truth(), dut1_s=dut1_s, xp_arcsec=xp_arcsec, yp_arcsec=yp_arcsec)
            docs.append(gen.make_document(truth, [start], seed=11 + k, n_stars=n_stars, per_star=per_star))
    docs.append(gen.make_document(gen.Truth(), [datetime(2021, 6, 1, 14, 0, tzinfo=UTC)], seed=3,
                                  n_stars=n_stars, per_star=per_star, eop_override=False))
    docs.append(make_night(5, n_pairs=n_pairs, give_eop=True).doc)
    classic = make_night(6, n_pairs=n_pairs, give_eop=True).doc
    docs.append({**classic, "options": {"mode": "classic"}})
    docs.append(make_night(7, n_pairs=n_pairs, give_site=False, give_eop=True).doc)
    docs.append(make_night(8, n_pairs=n_pairs, method="time_angle", site_error_deg=0.0, give_eop=True).doc)
    return docs
