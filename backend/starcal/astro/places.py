"""Apparent and observed places of N (star, instant) pairs in one vectorized call.

Route: catalog → ``erfa.pmsafe`` (space motion to each instant) → astropy ICRS →
``AltAz`` (IAU 2006/2000A, with diurnal aberration and polar motion) using astropy's
``ErfaAstromInterpolator`` so that thousands of distinct instants cost one ERFA call
per 5-minute support point, not one per sighting (error < 1 µas). Refraction is then
applied here, and only here, with the reduction's model (:mod:`.refraction_model`: ERFA's
two-term formula by default, or the ray trace). Earth orientation comes from
:mod:`.eop` and is carried into the result.
"""

from __future__ import annotations

from dataclasses import dataclass

import astropy.units as u
import numpy as np
from astropy.coordinates import ICRS, TETE, AltAz, EarthLocation
from astropy.coordinates.erfa_astrom import ErfaAstrom, ErfaAstromInterpolator, erfa_astrom
from astropy.time import Time

from . import eop as eop_mod
from .catalog import Catalog, propagate
from .refraction import Meteo, unrefract_rad
from .refraction_model import RefractionModel

#: Interpolation step of the ERFA astrometry parameters (astropy's documented default).
INTERPOLATION_STEP = 300 * u.s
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


def _icrs_at(stars: Catalog, utc: Time) -> ICRS:
    tt = utc.tt
    ra, dec, px = propagate(stars, tt.jd1, tt.jd2)
    dist_pc = np.where(px > 0, 1.0 / np.where(px > 0, px, 1.0), _FAR_PC)
    return ICRS(ra=ra * u.rad, dec=dec * u.rad, distance=dist_pc * u.pc)


def _astrom(n: int):
    return ErfaAstromInterpolator(INTERPOLATION_STEP) if n >= _INTERPOLATE_FROM_N else ErfaAstrom()


def _resolve_eop(utc, eo, override, eop_dir) -> eop_mod.EarthOrientation:
    return eo if eo is not None else eop_mod.earth_orientation(utc, override, eop_dir)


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

    Without ``meteo`` the elevation is topocentric and unrefracted; with it, refracted by
    ``refraction`` (default: ERFA's two-term model).
    """
    utc = Time(utc, scale="utc")
    eo = _resolve_eop(utc, eo, override, eop_dir)
    coords = _icrs_at(stars, utc)
    with eop_mod.applied(eo, utc) as t, erfa_astrom.set(_astrom(t.size)):
        frame = AltAz(obstime=t, location=site.location(), pressure=0 * u.hPa)
        aa = coords.transform_to(frame)
    az = np.asarray(aa.az.to_value(u.rad))
    el_true = np.asarray(aa.alt.to_value(u.rad))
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
    """Geocentric apparent places of date (true equator and equinox, astropy TETE).

    Returns (ra_rad, dec_rad, eop). Aberration, light deflection, precession-nutation
    IAU 2006/2000A; no diurnal terms (those need a site: see :func:`observed_places`).
    """
    utc = Time(utc, scale="utc")
    eo = _resolve_eop(utc, eo, override, eop_dir)
    coords = _icrs_at(stars, utc)
    with eop_mod.applied(eo, utc) as t:
        app = coords.transform_to(TETE(obstime=t))
    return (
        np.asarray(app.ra.to_value(u.rad)),
        np.asarray(app.dec.to_value(u.rad)),
        eo,
    )


def gast_rad(utc: Time, eo: eop_mod.EarthOrientation) -> np.ndarray:
    """Greenwich apparent sidereal time (IAU 2006/2000A, erfa.gst06a) from UTC + (UT1−UTC)."""
    with eop_mod.applied(eo, Time(utc, scale="utc")) as t:
        return np.asarray(t.sidereal_time("apparent", "greenwich", model="IAU2006A").to_value(u.rad))


def unrefract_readings(
    elevation_obs_rad: np.ndarray, meteo: Meteo
) -> tuple[np.ndarray, np.ndarray]:
    """Observed reading → unrefracted elevation and the refraction removed [rad]."""
    el_true = unrefract_rad(elevation_obs_rad, meteo)
    return el_true, np.asarray(elevation_obs_rad) - el_true
