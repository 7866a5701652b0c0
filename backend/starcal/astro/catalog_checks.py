"""Plausibility of one imported star's astrometry (catalog CSV and OS-BSC imports).

No star is known to exceed these limits by much, so a value beyond them is a unit or
column mix-up (arcsec for mas, a parallax in arcsec, a velocity in m/s, an epoch as a
year where a Julian date belongs), which would propagate silently into every place:

- total proper motion ``|pm| <=`` :data:`MAX_PM_MASYR` (11″/yr: Barnard's star, the fastest
  known, moves 10.4″/yr; an arcsec/mas mix-up is a factor 1,000);
- parallax in [:data:`MIN_PARALLAX_MAS`, :data:`MAX_PARALLAX_MAS`] (−1 … 800 mas);
- ``|radial velocity| <=`` :data:`MAX_RV_KMS` (1,000 km/s);
- epoch between :data:`MIN_EPOCH_YEAR` and :data:`MAX_EPOCH_YEAR` (Julian years, TT).

The OS-BSC file carries Hipparcos-2 astrometry as published, where a negative parallax is a
measurement (11 bright stars, down to −52.8 mas for HIP 26220): its import passes
``min_parallax_mas=None`` and keeps every other limit.
"""

from __future__ import annotations

import math

from ..messages import message_of

MAX_PM_MASYR = 11_000.0
MIN_PARALLAX_MAS = -1.0
MAX_PARALLAX_MAS = 800.0
MAX_RV_KMS = 1_000.0
MIN_EPOCH_YEAR = 1850.0
MAX_EPOCH_YEAR = 2150.0
_J2000_JD = 2451545.0


def astrometry_problems(pmra_cosdec_masyr: float, pmdec_masyr: float, parallax_mas: float,
                        rv_kms: float, epoch_jd_tt: float,
                        min_parallax_mas: float | None = MIN_PARALLAX_MAS) -> list[tuple[str, dict]]:
    """(column, message of :mod:`starcal.messages`) for each implausible value of one star (empty:
    plausible)."""
    out = []
    pm = math.hypot(pmra_cosdec_masyr, pmdec_masyr)
    if pm > MAX_PM_MASYR:
        out.append(("pmra_cosdec_masyr", message_of("catalog.proper_motion", pm=pm, max_pm=MAX_PM_MASYR)))
    low = -math.inf if min_parallax_mas is None else min_parallax_mas
    if not low <= parallax_mas <= MAX_PARALLAX_MAS:
        out.append(("parallax_mas", message_of("catalog.parallax", parallax=parallax_mas, low=low,
                                               high=MAX_PARALLAX_MAS)))
    if abs(rv_kms) > MAX_RV_KMS:
        out.append(("rv_kms", message_of("catalog.radial_velocity", rv=rv_kms, max_rv=MAX_RV_KMS)))
    year = 2000.0 + (epoch_jd_tt - _J2000_JD) / 365.25
    if not MIN_EPOCH_YEAR <= year <= MAX_EPOCH_YEAR:
        out.append(("epoch_jd_tt", message_of("catalog.epoch", epoch=epoch_jd_tt, year=year,
                                              min_year=MIN_EPOCH_YEAR, max_year=MAX_EPOCH_YEAR)))
    return out
