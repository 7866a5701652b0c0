"""Apparent and observed places of N (star, instant) pairs in one vectorized call.

Route: catalog → ``erfa.pmsafe`` (space motion to each instant) → ERFA astrometry context
(:mod:`.astrom`: ``erfa.apco``, IAU 2006/2000A, diurnal aberration and polar motion; Earth
ephemeris and CIP interpolated between 5-minute support points from 64 instants on, error
< 1 µas) → ``atciqz`` → ``erfa.atioq``: the chain of astropy's ``AltAz``, with UT1−UTC and
polar motion passed per call from the caller's :class:`~.eop.EarthOrientation`, never
through astropy's process-global IERS table, so concurrent reductions cannot disturb each
other. Refraction is then applied here, and only here (:func:`observed_places`), with the
reduction's model (:mod:`.refraction_model`: ERFA's two-term formula by default, or the ray
trace). Earth orientation is carried into the result.
"""

from __future__ import annotations

from dataclasses import dataclass

import astropy.units as u
import erfa
import numpy as np
from astropy.coordinates import EarthLocation
from astropy.time import Time

from . import astrom as astrom_mod
from . import eop as eop_mod
from .catalog import Catalog, propagate
from .refraction import Meteo
from .refraction_model import RefractionModel
from .spherical import ARCSEC_PER_RAD

#: Interpolation step of the ERFA astrometry parameters [s] (astropy's documented default).
INTERPOLATION_STEP_S = 300.0
#: Below this many instants, compute the astrometry at every instant.
_INTERPOLATE_FROM_N = 64
#: Stars without a usable parallax are put this far away (pc): direction unchanged.
_FAR_PC = 1e12


@dataclass(frozen=True)
class Site:
    """A station: geodetic latitude / longitude (east positive) on WGS84, height in metres."""

    latitude_deg: float
    longitude_deg: float
    height_m: float = 0.0

    def location(self) -> EarthLocation:
        return EarthLocation.from_geodetic(
            self.longitude_deg * u.deg, self.latitude_deg * u.deg, self.height_m * u.m
        )


@dataclass
class ObservedPlaces:
    """Topocentric places, azimuth from north through east."""

    azimuth_rad: np.ndarray
    elevation_rad: np.ndarray  # observed: refracted when meteo was given, else = unrefracted
    elevation_unrefracted_rad: np.ndarray
    refraction_rad: np.ndarray
    eop: eop_mod.EarthOrientation

    @property
    def azimuth_deg(self) -> np.ndarray:
        return np.degrees(self.azimuth_rad)

    @property
    def elevation_deg(self) -> np.ndarray:
        return np.degrees(self.elevation_rad)


def _bcrs_at(stars: Catalog, tt: tuple[np.ndarray, np.ndarray]):
    """ICRS place of each star at its instant (pmsafe) and its distance [au]."""
    ra, dec, px = propagate(stars, *tt)
    dist_pc = np.where(px > 0, 1.0 / np.where(px > 0, px, 1.0), _FAR_PC)
    return ra, dec, dist_pc * astrom_mod.AU_PER_PC


def _resolve_eop(utc, eo, override, eop_dir) -> eop_mod.EarthOrientation:
    return eo if eo is not None else eop_mod.earth_orientation(utc, override, eop_dir)


def _per_instant(values: np.ndarray, shape: tuple) -> np.ndarray:
    return np.broadcast_to(np.asarray(values, dtype=float), shape)


def observed_places(
    stars: Catalog,
    utc: Time,
    site: Site,
    meteo: Meteo | None = None,
    eo: eop_mod.EarthOrientation | None = None,
    override: eop_mod.EopOverride | None = None,
    eop_dir=None,
    refraction: RefractionModel | None = None,
) -> ObservedPlaces:
    """Observed Az/El of ``stars[i]`` at ``utc[i]`` seen from ``site`` (one call for all N).

    UT1−UTC, xp, yp are ``eo``'s (one value or one per instant), passed to ERFA with the call.
    Without ``meteo`` the elevation is topocentric and unrefracted; with it, refracted by
    ``refraction`` (default: ERFA's two-term model).
    """
    utc = Time(utc, scale="utc")
    eo = _resolve_eop(utc, eo, override, eop_dir)
    shape = np.shape(utc.jd1)
    t = astrom_mod.instants(utc, _per_instant(eo.dut1_s, shape))
    ra, dec, dist_au = _bcrs_at(stars, t.tt)
    astrom = astrom_mod.observer_astrom(
        t, np.radians(site.longitude_deg), np.radians(site.latitude_deg), site.height_m,
        _per_instant(eo.xp_arcsec, shape) / ARCSEC_PER_RAD,
        _per_instant(eo.yp_arcsec, shape) / ARCSEC_PER_RAD,
        INTERPOLATION_STEP_S if utc.size >= _INTERPOLATE_FROM_N else None,
    )
    ri, di = astrom_mod.bcrs_to_cirs(ra, dec, dist_au, astrom)
    az, el_true = astrom_mod.cirs_to_observed(ri, di, astrom)
    # refraction: applied here only, on the unrefracted elevation
    if meteo is None:
        el_obs = el_true
    else:
        el_obs = (refraction or RefractionModel()).refract_rad(el_true, meteo)
    return ObservedPlaces(az, el_obs, el_true, el_obs - el_true, eo)


def apparent_places(
    stars: Catalog,
    utc: Time,
    eo: eop_mod.EarthOrientation | None = None,
    override: eop_mod.EopOverride | None = None,
    eop_dir=None,
) -> tuple[np.ndarray, np.ndarray, eop_mod.EarthOrientation]:
    """Geocentric apparent places of date (true equator and equinox, as astropy's TETE).

    Returns (ra_rad, dec_rad, eop). GCRS place by ``erfa.apcs`` (aberration, light deflection),
    rotated by the IAU 2006/2000A bias-precession-nutation matrix ``erfa.pnm06a``; no diurnal
    terms (those need a site: see :func:`observed_places`). A geocentric place does not depend
    on Earth orientation; ``eop`` is returned for the report's provenance.
    """
    utc = Time(utc, scale="utc")
    eo = _resolve_eop(utc, eo, override, eop_dir)
    t = astrom_mod.instants(utc, _per_instant(eo.dut1_s, np.shape(utc.jd1)))
    ra, dec, dist_au = _bcrs_at(stars, t.tt)
    gra, gdec = astrom_mod.bcrs_to_cirs(ra, dec, dist_au, astrom_mod.geocentric_astrom(t))
    ra_app, dec_app = erfa.c2s(erfa.rxp(erfa.pnm06a(*t.tt), erfa.s2c(gra, gdec)))
    return np.asarray(erfa.anp(ra_app)), np.asarray(dec_app), eo


def gast_rad(utc: Time, eo: eop_mod.EarthOrientation) -> np.ndarray:
    """Greenwich apparent sidereal time in [0, 2π) (IAU 2006/2000A, ``erfa.gst06a``) from UTC and
    ``eo``'s UT1−UTC."""
    utc = Time(utc, scale="utc")
    t = astrom_mod.instants(utc, _per_instant(eo.dut1_s, np.shape(utc.jd1)))
    return np.asarray(erfa.anp(erfa.gst06a(*t.ut1, *t.tt)))
