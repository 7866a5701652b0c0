"""Multi-star approximate equal altitude: latitude, longitude and an altitude term per group.

Paper 001 eq. 1 (docs/design.md §1d): sin h = sin φ sin δ + cos φ cos δ cos t, t = S − α + λ.
StarCal evaluates the same model with the full observed-place machinery:

1. ONE vectorized :func:`~starcal.astro.places.observed_places` call for every sighting
   at the approximate site (apparent place of date, Earth rotation from UTC + UT1−UTC,
   polar motion of the date — i.e. referred to the conventional pole —, diurnal
   aberration; unrefracted). Each direction is turned into an ITRS unit vector and the
   approximate site's diurnal aberration is removed: what remains depends on the
   instant only, not on the site.
2. Robust start (:mod:`.robust_start`): each star is tested against the solution of the
   other stars (leave one star out); a star whose sightings' median |v| there exceeds
   k·m0' is rejected as a star (a wrong star: a neighbour sighted under the planned
   name), and :func:`.robust_start.name_wrong_stars` names the catalog neighbour whose
   elevations at those instants match the readings (the candidate search of
   :mod:`..identify`, one observed-places call for all candidates).
3. Gauss–Newton on (φ, λ, c [, s]) per group: at a trial site the model elevation is the
   ITRS direction (plus that site's diurnal aberration) seen in the site's local frame —
   pure numpy, no further astropy call. Observation equation, readings unrefracted with
   each sighting's own T/P/RH/λ (ERFA model):

       h_read − h_model(φ, λ) = c + s·R      ∂h/∂φ = cos A,  ∂h/∂λ = cos φ sin A

   c is the altitude term (vertical index error + refraction residual), s the optional
   refraction scale (option ``refraction_scale``), R the refraction removed.
4. Outlier rule (stated in every report): after convergence the sighting with the largest
   |v| is rejected if |v| > k·m0' (k = option ``reject_sigma``, default 3), the group is
   solved again, and so on while at least 3 stars and more sightings than unknowns remain.
   m0' is the robust unit-weight error 1.4826·median|v − median v| over the group's
   sightings (single rejected ones included, rejected stars' left out) at the current
   solution: on clean data it equals m0, a quarter of blunders can neither inflate it and
   mask themselves (as they inflate m0) nor, once rejected, shrink it and start a rejection
   cascade. Every rejection is listed with its residual; more than 1/5 rejected flags the
   group.

A recorded time that is late by τ (personal equation) moves λ west by 1.0027·τ seconds of
time: the Earth turns 1.00273781191135448 × 15″ per second of UT1 relative to the stars
(the rate of the Earth rotation angle, IERS Conventions 2010 eq. 5.15), and 1 s of
longitude is 15″. dλ = λ_known − λ (eq. 2), λ_known astronomical (:mod:`..deflection`).

The azimuth readings are not used (a total station need not be oriented); quadrants come
from the model azimuths. With xp = yp = 0 the solution would be referred to the CIP; the
report states the polar-motion reduction applied (:func:`polar_motion_shift`).

Modules: :mod:`.model` (geometry), :mod:`.fit` (Gauss–Newton), :mod:`.robust_start`,
:mod:`.solver` (one group), :mod:`.options`, :mod:`.groups`,
:mod:`.group_report`, :mod:`.point`, :mod:`.reduction` (the report).
"""

from __future__ import annotations

from .fit import MIN_STARS, GroupData, gauss_newton
from .model import (
    SECONDS_OF_TIME_PER_RAD,
    SPEED_OF_LIGHT_M_S,
    diurnal_aberration_beta,
    itrs_directions,
    local_frame,
    model_altaz,
    polar_motion_shift,
)
from .options import OPTIONS
from .reduction import reduce
from .robust_start import StarRejection, reject_wrong_stars
from .solver import GroupSolution, solve_group

__all__ = [
    "MIN_STARS",
    "OPTIONS",
    "SECONDS_OF_TIME_PER_RAD",
    "SPEED_OF_LIGHT_M_S",
    "GroupData",
    "GroupSolution",
    "StarRejection",
    "diurnal_aberration_beta",
    "gauss_newton",
    "itrs_directions",
    "local_frame",
    "model_altaz",
    "polar_motion_shift",
    "reduce",
    "reject_wrong_stars",
    "solve_group",
]
