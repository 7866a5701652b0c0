"""The astronomy core: catalogs, Earth orientation, apparent and observed places.

Pure functions on numpy arrays; importing this package switches astropy to offline
operation (no downloads, docs/design.md §3).
"""

from . import eop  # noqa: F401  (configures astropy's IERS for offline use)
from .catalog import Catalog, load_hipparcos, propagate, read_csv, read_os_bsc
from .eop import EarthOrientation, EopOverride, earth_orientation
from .names import display_name, resolve_hip
from .places import ObservedPlaces, Site, apparent_places, gast_rad, observed_places
from .refraction import DEFAULT_WAVELENGTH_UM, Meteo, standard_atmosphere

__all__ = [
    "Catalog", "load_hipparcos", "propagate", "read_csv", "read_os_bsc",
    "EarthOrientation", "EopOverride", "earth_orientation",
    "display_name", "resolve_hip",
    "ObservedPlaces", "Site", "apparent_places", "gast_rad", "observed_places",
    "DEFAULT_WAVELENGTH_UM", "Meteo", "standard_atmosphere",
]
