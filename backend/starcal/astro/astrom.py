"""ERFA astrometry from the caller's own Earth orientation: no process-global state.

astropy's ``AltAz`` and ``TETE`` transforms read polar motion from the process-global IERS
table (``iers.earth_orientation_table``) and the astrometry provider from the global
``erfa_astrom`` state, so two threads reducing with different Earth orientation corrupt each
other. This module is the same chain written out on pyerfa with UT1−UTC, xp and yp as
arguments of every call (one vectorized call per step for all N instants):

* :func:`observer_astrom` — ``erfa.apco`` (IAU 2006/2000A: ``pnm06a`` → CIP X, Y, ``s06``;
  ``sp00``; ``era00`` on UT1; ``epv00`` on TDB), as astropy's ``ErfaAstrom.apco``; optionally
  interpolated linearly between support points every ``step_s`` of UTC, as astropy's
  ``ErfaAstromInterpolator`` (Earth ephemeris and CIP only: ERA, s′ and polar motion stay exact
  at every instant).
* :func:`geocentric_astrom` — ``erfa.apcs`` for a geocentric observer (GCRS), as astropy's
  ``ErfaAstrom.apcs``.
* :func:`bcrs_to_cirs` — astropy's ``atciqz``: parallax from the observer's barycentric
  position, light deflection by the Sun with the star's own distance (``erfa.ld``),
  aberration (``erfa.ab``), bias-precession-nutation.
* :func:`cirs_to_observed` — ``erfa.atioq``.
"""

from __future__ import annotations

from dataclasses import dataclass

import astropy.units as u
import erfa
import numpy as np
from astropy.time import Time

#: 1 pc in au (IAU 2015 B2: 648000/π au)
AU_PER_PC = (1.0 * u.pc).to_value(u.au)


@dataclass(frozen=True)
class Instants:
    """N instants on the time scales ERFA needs; UT1 from the caller's UT1−UTC."""

    utc: Time
    mjd_utc: np.ndarray
    tt: tuple[np.ndarray, np.ndarray]
    ut1: tuple[np.ndarray, np.ndarray]

    def tdb(self) -> tuple[np.ndarray, np.ndarray]:
        """TDB (geocentric ``erfa.dtdb``, as astropy); costly, so only where the Earth ephemeris
        is evaluated at every instant."""
        tdb = self.utc.tdb
        return np.asarray(tdb.jd1, float), np.asarray(tdb.jd2, float)


def instants(utc: Time, dut1_s: np.ndarray | float) -> Instants:
    """Scales of ``utc``; UT1 = UTC + ``dut1_s`` by ``erfa.utcut1`` (astropy's own UTC → UT1)."""
    utc = Time(utc, scale="utc")
    jd1, jd2 = np.asarray(utc.jd1, float), np.asarray(utc.jd2, float)
    dut1 = np.broadcast_to(np.asarray(dut1_s, float), jd1.shape)
    tt = utc.tt
    return Instants(
        utc=utc,
        mjd_utc=np.asarray(utc.mjd, float),
        tt=(np.asarray(tt.jd1, float), np.asarray(tt.jd2, float)),
        ut1=erfa.utcut1(jd1, jd2, dut1),
    )


def _earth(tdb: tuple[np.ndarray, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Earth's barycentric pv [au, au/d] and heliocentric position [au] (``erfa.epv00``)."""
    helio, bary = erfa.epv00(*tdb)
    return bary, helio["p"]


def _cip(tt: tuple[np.ndarray, np.ndarray]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """CIP X, Y from the IAU 2006/2000A bias-precession-nutation matrix, and the CIO locator s."""
    x, y = erfa.bpn2xy(erfa.pnm06a(*tt))
    return x, y, erfa.s06(*tt, x, y)


def _support(mjd_utc: np.ndarray, step_s: float) -> np.ndarray:
    """Support MJDs (UTC): the ``step_s`` grid nodes either side of every instant."""
    step_d = step_s / 86400.0
    scaled = np.ravel(mjd_utc / step_d)
    return np.unique(np.concatenate([np.floor(scaled), np.ceil(scaled)])) * step_d


def observer_astrom(
    t: Instants,
    longitude_rad: float,
    latitude_rad: float,
    height_m: float,
    xp_rad: np.ndarray | float,
    yp_rad: np.ndarray | float,
    step_s: float | None = None,
) -> np.ndarray:
    """ERFA astrometry context (``eraASTROM``) of a terrestrial observer at each instant.

    ``erfa.apco`` with refraction constants zero (refraction is StarCal's own step). With
    ``step_s`` the Earth ephemeris and CIP X, Y, s are evaluated on support points ``step_s``
    apart and interpolated linearly (astropy's ``ErfaAstromInterpolator``: < 1 µas at 300 s).
    """
    shape = t.mjd_utc.shape
    if step_s is None:
        earth_pv, earth_helio = _earth(t.tdb())
        x, y, s = _cip(t.tt)
    else:
        mjd_s = _support(t.mjd_utc, step_s)
        sup = Time(mjd_s, format="mjd", scale="utc")
        tt_s, tdb_s = sup.tt, sup.tdb
        pv_s, helio_s = _earth((tdb_s.jd1, tdb_s.jd2))
        def interp(values):
            return np.interp(t.mjd_utc, mjd_s, values)
        earth_pv = np.empty(shape, dtype=erfa.dt_pv)
        earth_helio = np.empty(shape + (3,))
        for k in range(3):  # the three Cartesian components, each for all N at once
            earth_pv["p"][..., k] = interp(pv_s["p"][..., k])
            earth_pv["v"][..., k] = interp(pv_s["v"][..., k])
            earth_helio[..., k] = interp(helio_s[..., k])
        x, y, s = (interp(v) for v in _cip((tt_s.jd1, tt_s.jd2)))
    sp = erfa.sp00(*t.tt)
    era = erfa.era00(*t.ut1)
    xp = np.broadcast_to(np.asarray(xp_rad, float), shape)
    yp = np.broadcast_to(np.asarray(yp_rad, float), shape)
    return erfa.apco(*t.tt, earth_pv, earth_helio, x, y, s, era, longitude_rad, latitude_rad,
                     height_m, xp, yp, sp, 0.0, 0.0)


def geocentric_astrom(t: Instants) -> np.ndarray:
    """ERFA astrometry context of a geocentric observer (GCRS), ``erfa.apcs`` with pv = 0."""
    earth_pv, earth_helio = _earth(t.tdb())
    observer_pv = np.zeros(t.mjd_utc.shape, dtype=erfa.dt_pv)
    return erfa.apcs(*t.tt, observer_pv, earth_pv, earth_helio)


def bcrs_to_cirs(
    ra_rad: np.ndarray, dec_rad: np.ndarray, distance_au: np.ndarray, astrom: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """ICRS place and distance → (ra, dec) of the context's frame (CIRS, or GCRS for ``apcs``).

    Parallax: direction from the observer's barycentric position ``astrom['eb']``; then
    astropy's ``atciqz``: light deflection by the Sun (``erfa.ld``, Sun → star vector from the
    star's distance), aberration (``erfa.ab``), rotation by ``astrom['bpn']``.
    """
    p = erfa.s2p(ra_rad, dec_rad, distance_au) - astrom["eb"]
    dist_au, pco = erfa.pn(p)
    sun_to_star = astrom["em"][..., None] * astrom["eh"] + dist_au[..., None] * pco
    sundist, q = erfa.pn(sun_to_star)
    q = np.where(sundist[..., None] > 1.0e-10, q, pco)
    pnat = erfa.ld(1.0, pco, q, astrom["eh"], astrom["em"], 1e-6)
    ppr = erfa.ab(pnat, astrom["v"], astrom["em"], astrom["bm1"])
    ri, di = erfa.c2s(erfa.rxp(astrom["bpn"], ppr))
    return erfa.anp(ri), di


def cirs_to_observed(
    ri_rad: np.ndarray, di_rad: np.ndarray, astrom: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """CIRS → (azimuth N through E, elevation) [rad] by ``erfa.atioq`` (diurnal aberration in the
    context; refraction as in the context: zero from :func:`observer_astrom`)."""
    aob, zob, *_ = erfa.atioq(ri_rad, di_rad, astrom)
    return aob, np.pi / 2 - zob
