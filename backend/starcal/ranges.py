"""Constants and validated ranges shared by the exchange format, the API schemas and the
database: each declared once, units in the name (``*_DEG``, ``*_M``, ``*_ARCSEC``)."""

from __future__ import annotations

from dataclasses import dataclass

#: database ids (32-bit on every engine)
MAX_ID = 2_147_483_647


@dataclass(frozen=True)
class Range:
    """A closed interval of accepted values, in the unit its name ends with."""

    min: float
    max: float

    @property
    def bounds(self) -> dict[str, float]:
        """``ge``/``le`` keyword arguments of a pydantic ``Field`` or a FastAPI ``Query``."""
        return {"ge": self.min, "le": self.max}

    def __contains__(self, value: float) -> bool:
        return self.min <= value <= self.max


#: a site's or base point's latitude, north + (astronomical, or geodetic with ξ, η)
LATITUDE_DEG_RANGE = Range(-90, 90)
#: longitude, east +; 0…360 is accepted as well as −180…180
LONGITUDE_DEG_RANGE = Range(-180, 360)
#: height above the WGS84 ellipsoid (the Dead Sea shore to above the highest observatories)
HEIGHT_M_RANGE = Range(-500, 9000)
#: an elevation as read (refracted), and a declination
ELEVATION_DEG_RANGE = Range(-90, 90)
DECLINATION_DEG_RANGE = Range(-90, 90)
#: meteorological readings at the instrument
TEMPERATURE_C_RANGE = Range(-80, 60)
PRESSURE_HPA_RANGE = Range(0, 1200)
RELATIVE_HUMIDITY_RANGE = Range(0, 1)
WAVELENGTH_UM_RANGE = Range(0.3, 30)
