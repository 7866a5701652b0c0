"""Which coordinates a site's latitude and longitude are: astronomical, or geodetic converted.

Star observations refer to the plumb line: the time-angle residuals and the equal-altitude
base-point comparison need astronomical (Φ, Λ). A GNSS position is geodetic (φ, λ, on the
ellipsoid normal); the two differ by the deflection of the vertical (ξ, η):

    Φ = φ + ξ        Λ = λ + η sec φ

ξ the north–south component, positive when the astronomical zenith lies north of the
geodetic one; η the east–west component, positive when it lies east (Heiskanen & Moritz,
*Physical Geodesy*, 1967; the sign of the NOAA/NGS DEFLEC models). These relations
define ξ and η; turning the zenith rigidly by the same angles differs at second order
(a few mas for 30″ deflections). With η = 5″ at φ = 40° the longitude moves
6.53″ = 0.435 s. A document without
``site.deflection_xi_arcsec`` / ``deflection_eta_arcsec`` is taken as astronomical, as
given, and every report says which it used.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import InputError
from ..exchange import SiteIn

CONVENTION = ("Φ = φ + ξ, Λ = λ + η sec φ (ξ north, η east positive; Heiskanen & Moritz 1967, "
              "the sign of NOAA/NGS DEFLEC)")


def astronomical_from_geodetic(
    latitude_deg: float, longitude_deg: float, xi_arcsec: float, eta_arcsec: float
) -> tuple[float, float]:
    """(Φ, Λ) [deg] of the geodetic (φ, λ) [deg] with the deflection (ξ, η) [arcsec]."""
    lat = latitude_deg + xi_arcsec / 3600.0
    lon = longitude_deg + eta_arcsec / 3600.0 / math.cos(math.radians(latitude_deg))
    return lat, lon


@dataclass(frozen=True)
class SiteCoordinates:
    """The kind of a document's site coordinates and, if geodetic, the deflection."""

    xi_arcsec: float | None = None
    eta_arcsec: float | None = None

    @property
    def geodetic(self) -> bool:
        return self.xi_arcsec is not None and self.eta_arcsec is not None

    def astronomical(self, latitude_deg: float, longitude_deg: float) -> tuple[float, float]:
        """Astronomical (Φ, Λ) [deg] of a coordinate pair of this site."""
        if self.xi_arcsec is None or self.eta_arcsec is None:
            return latitude_deg, longitude_deg
        return astronomical_from_geodetic(latitude_deg, longitude_deg, self.xi_arcsec, self.eta_arcsec)

    def describe(self, what: str) -> dict:
        """The report's ``coordinates`` block; ``what`` names the coordinates concerned."""
        if not self.geodetic:
            return {
                "kind": "astronomical",
                "converted": False,
                "text": f"{what} used as astronomical coordinates, as given (no site.deflection_xi_arcsec "
                        "/ deflection_eta_arcsec): a GNSS (geodetic) position differs by the deflection "
                        "of the vertical (η = 5\" is 0.435 s of longitude at 40°)",
            }
        return {
            "kind": "geodetic",
            "converted": True,
            "deflection_xi_arcsec": self.xi_arcsec,
            "deflection_eta_arcsec": self.eta_arcsec,
            "convention": CONVENTION,
            "text": f"{what} given as geodetic (GNSS) coordinates, converted to astronomical with "
                    f"ξ = {self.xi_arcsec:g}\", η = {self.eta_arcsec:g}\"",
        }


def site_coordinates(site: SiteIn | None) -> SiteCoordinates:
    """The deflection a document's site states; one component without the other is refused."""
    if site is None:
        return SiteCoordinates()
    xi, eta = site.deflection_xi_arcsec, site.deflection_eta_arcsec
    if (xi is None) != (eta is None):
        missing = "site.deflection_eta_arcsec" if eta is None else "site.deflection_xi_arcsec"
        raise InputError("give both components of the deflection of the vertical (ξ north, η east, "
                         "arcsec) to convert geodetic coordinates to astronomical, or neither for "
                         "astronomical coordinates", missing)
    return SiteCoordinates(xi, eta)
