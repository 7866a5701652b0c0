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

MAX_PM_MASYR = 11_000.0
MIN_PARALLAX_MAS = -1.0
MAX_PARALLAX_MAS = 800.0
MAX_RV_KMS = 1_000.0
MIN_EPOCH_YEAR = 1850.0
MAX_EPOCH_YEAR = 2150.0
_J2000_JD = 2451545.0


def astrometry_problems(pmra_cosdec_masyr: float, pmdec_masyr: float, parallax_mas: float,
                        rv_kms: float, epoch_jd_tt: float,
                        min_parallax_mas: float | None = MIN_PARALLAX_MAS) -> list[tuple[str, str]]:
    """(column, what is wrong) for each implausible value of one star (empty: plausible)."""
    out = []
    pm = math.hypot(pmra_cosdec_masyr, pmdec_masyr)
    if pm > MAX_PM_MASYR:
        out.append(("pmra_cosdec_masyr", f"proper motion {pm:.0f} mas/yr is over {MAX_PM_MASYR:.0f} "
                                         "mas/yr (11\"/yr): proper motions are in mas/yr"))
    low = -math.inf if min_parallax_mas is None else min_parallax_mas
    if not low <= parallax_mas <= MAX_PARALLAX_MAS:
        out.append(("parallax_mas", f"parallax {parallax_mas:g} mas is outside "
                                    f"{low:g} ... {MAX_PARALLAX_MAS:g} mas"))
    if abs(rv_kms) > MAX_RV_KMS:
        out.append(("rv_kms", f"radial velocity {rv_kms:g} km/s is over {MAX_RV_KMS:,.0f} km/s "
                              "in magnitude: radial velocities are in km/s"))
    year = 2000.0 + (epoch_jd_tt - _J2000_JD) / 365.25
    if not MIN_EPOCH_YEAR <= year <= MAX_EPOCH_YEAR:
        out.append(("epoch_jd_tt", f"epoch {epoch_jd_tt:g} (year {year:.1f}) is outside "
                                   f"{MIN_EPOCH_YEAR:.0f}-{MAX_EPOCH_YEAR:.0f}: give a TT Julian "
                                   "date, e.g. 2448349.0625 for J1991.25"))
    return out
