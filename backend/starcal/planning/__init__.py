"""Observing plans: which stars to sight, where and when (pure core, no I/O).

Two planners, both vectorized (one astropy/ERFA call for all stars × instants of a
time grid, never a loop over stars):

* :func:`plan_arc_length` — the star arc-length method (docs/design.md §1a): stars inside a usable
  elevation band for the whole window, spread in azimuth, each with its *untimed* (classic
  mode) tolerance against Polaris: the largest |Δt| between the Polaris and the star
  sighting for which the sky rotation changes the arc by less than 1" (and 0.5"), from
  cos d(Δt) = sin δ0 sin δ1 + cos δ0 cos δ1 cos(α1 − α0 − ω Δt) on apparent places of date
  (ω: :data:`~starcal.astro.spherical.EARTH_ROTATION_RAD_S`).
  Optionally only stars more than 90° from Polaris (the paper's preference).
* :func:`plan_equal_altitude` — the multi-star equal-altitude method (docs/design.md §1d): 12–16
  stars that cross a chosen altitude (as read, refracted) within the hour, balanced over
  the four azimuth quadrants and spaced in time, with crossing instant and azimuth.
  Crossings are found on a coarse grid and refined by Newton steps (two more vectorized
  calls), to well under a second.

Each planned star carries its catalog place (``ra_deg``, ``dec_deg``: ICRS at the catalog
epoch, J1991.25 for Hipparcos-2), so the tablet keeps the catalog subset of its night; the
arc-length plan adds the apparent place of date used for the tolerances and an
:func:`arc_ephemeris` for the compensated mode.

Modules: :mod:`.common` (site check, time grid, observed places on the grid),
:mod:`.arc_length`, :mod:`.ephemeris`, :mod:`.equal_altitude`.
"""

from __future__ import annotations

from .arc_length import (
    MAX_TOLERANCE_S,
    PAPER_TOLERANCE_05AS_S,
    PAPER_TOLERANCE_1AS_S,
    ArcPlanOptions,
    plan_arc_length,
    untimed_tolerance_s,
)
from .common import POLARIS_HIP
from .ephemeris import EPHEMERIS_DECIMALS, EPHEMERIS_MARGIN_S, EPHEMERIS_STEP_S, arc_ephemeris
from .equal_altitude import QUADRANTS, EqualAltitudePlanOptions, plan_equal_altitude

__all__ = [
    "EPHEMERIS_DECIMALS",
    "EPHEMERIS_MARGIN_S",
    "EPHEMERIS_STEP_S",
    "MAX_TOLERANCE_S",
    "PAPER_TOLERANCE_05AS_S",
    "PAPER_TOLERANCE_1AS_S",
    "POLARIS_HIP",
    "QUADRANTS",
    "ArcPlanOptions",
    "EqualAltitudePlanOptions",
    "arc_ephemeris",
    "plan_arc_length",
    "plan_equal_altitude",
    "untimed_tolerance_s",
]
