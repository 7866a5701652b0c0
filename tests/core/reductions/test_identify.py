"""The one candidate search of both wrong-star identifications (reductions/identify.py).

Truth: ERFA's seps over the whole catalog, computed here independently of the module.
"""

from __future__ import annotations

from dataclasses import replace

import erfa
import numpy as np
from starcal.astro.stars import default_catalog
from starcal.reductions.identify import describe, near

CAT = default_catalog()
VEGA, DENEB = 91262, 102098


def _within(cat, i, radius_rad):
    sep = erfa.seps(cat.ra_rad[i], cat.dec_rad[i], cat.ra_rad, cat.dec_rad)
    return set(np.flatnonzero(sep <= radius_rad).tolist())


def test_near_leaves_out_the_entered_star_and_keeps_every_neighbour():
    radius = np.radians(6.0)
    idx = [CAT.index_of_hip(VEGA), CAT.index_of_hip(DENEB)]
    reading, star = near(CAT, CAT.ra_rad[idx], CAT.dec_rad[idx], radius, CAT.hip[idx])
    for k, i in enumerate(idx):
        got = set(star[reading == k].tolist())
        assert got == _within(CAT, i, radius) - {i} and len(got) > 5


def test_near_without_hip_numbers_keeps_the_other_unnumbered_stars():
    """A user catalog without HIP numbers: only the entered row itself is left out (by place),
    not every other row that has no number either."""
    cat = replace(CAT, hip=np.zeros_like(CAT.hip))
    i = CAT.index_of_hip(VEGA)
    reading, star = near(cat, cat.ra_rad[[i]], cat.dec_rad[[i]], np.radians(6.0), cat.hip[[i]])
    assert set(star.tolist()) == _within(cat, i, np.radians(6.0)) - {i}
    assert describe(cat, int(star[0])) == {"hip": None, "name": str(cat.label[star[0]])}


def test_describe_uses_the_crew_name():
    assert describe(CAT, CAT.index_of_hip(VEGA)) == {"hip": VEGA, "name": "Vega"}
