"""``starcal observe``: the observed place of one star at one instant and site."""

from __future__ import annotations

import argparse

import numpy as np

from ..ranges import (
    HEIGHT_M_RANGE,
    LATITUDE_DEG_RANGE,
    LONGITUDE_DEG_RANGE,
    PRESSURE_HPA_RANGE,
    RELATIVE_HUMIDITY_RANGE,
    TEMPERATURE_C_RANGE,
    WAVELENGTH_UM_RANGE,
    Range,
)
from ._args import number, utc_instant


def _in(accepted: Range, unit: str = ""):
    """An argparse type: a finite number within ``accepted`` (:mod:`starcal.ranges`)."""
    return number(accepted.min, accepted.max, unit)


def register(sub) -> None:
    p = sub.add_parser(
        "observe", help="observed azimuth/elevation of a star",
        description="Topocentric observed place (azimuth from north through east), refracted when "
        "--pressure is given. Wavelength defaults to 0.55 µm (visual).",
    )
    p.add_argument("--target", required=True, help="HIP number or name: 'HIP 11767', 'Polaris', 'α UMi'")
    p.add_argument("--utc", required=True, type=utc_instant, help="instant, ISO 8601 UTC")
    p.add_argument("--lat", required=True, type=_in(LATITUDE_DEG_RANGE, "°"), help="latitude, degrees")
    p.add_argument("--lon", required=True, type=_in(LONGITUDE_DEG_RANGE, "°"), help="longitude east, degrees")
    p.add_argument("--height", type=_in(HEIGHT_M_RANGE, " m"), default=0.0, help="height, m")
    p.add_argument("--pressure", type=_in(PRESSURE_HPA_RANGE, " hPa"),
                   help="pressure, hPa (0 = no refraction)")
    p.add_argument("--temperature", type=_in(TEMPERATURE_C_RANGE, " °C"), default=10.0, help="°C")
    p.add_argument("--humidity", type=_in(RELATIVE_HUMIDITY_RANGE), default=0.5,
                   help="relative humidity 0..1")
    p.add_argument("--wavelength", type=_in(WAVELENGTH_UM_RANGE, " µm"), default=0.55, help="µm")
    p.add_argument("--dut1", type=number(-1, 1, " s"), help="override UT1-UTC, s")
    p.add_argument("--xp", type=number(-2, 2, '"'), help="override polar motion x, arcsec")
    p.add_argument("--yp", type=number(-2, 2, '"'), help="override polar motion y, arcsec")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from astropy.time import Time

    from ..astro import eop, places
    from ..astro.refraction import Meteo
    from ..astro.spherical import ARCSEC_PER_RAD
    from ..astro.stars import resolve_targets
    from ..config import get_settings
    from . import emit

    stars = resolve_targets([args.target], field="--target")
    utc = Time([args.utc.replace(tzinfo=None)], scale="utc", precision=6)
    eo = eop.earth_orientation(utc, eop.EopOverride(args.dut1, args.xp, args.yp), get_settings().eop_dir)
    site = places.Site(args.lat, args.lon, args.height)
    meteo = None
    if args.pressure:
        meteo = Meteo(args.pressure, args.temperature, args.humidity, args.wavelength)
    obs = places.observed_places(stars, utc, site, meteo, eo)
    ra, dec, _ = places.apparent_places(stars, utc, eo)
    out = {
        "target": args.target,
        "hip": int(stars.hip[0]),
        "name": str(stars.label[0]),
        "utc": args.utc.strftime("%Y-%m-%dT%H:%M:%S.%fZ"),
        "azimuth_deg": float(np.degrees(obs.azimuth_rad[0])),
        "elevation_deg": float(np.degrees(obs.elevation_rad[0])),
        "elevation_unrefracted_deg": float(np.degrees(obs.elevation_unrefracted_rad[0])),
        "refraction_arcsec": float(obs.refraction_rad[0] * ARCSEC_PER_RAD),
        "apparent_ra_deg": float(np.degrees(ra[0]) % 360.0),
        "apparent_dec_deg": float(np.degrees(dec[0])),
        "site": {"latitude_deg": args.lat, "longitude_deg": args.lon, "height_m": args.height},
        "meteo": None if meteo is None else {
            "pressure_hpa": args.pressure, "temperature_c": args.temperature,
            "relative_humidity": args.humidity, "wavelength_um": args.wavelength,
        },
        "eop": {
            "dut1_s": float(eo.dut1_s[0]), "xp_arcsec": float(eo.xp_arcsec[0]),
            "yp_arcsec": float(eo.yp_arcsec[0]), "source": eo.source, "sources": eo.sources,
            "predicted": bool(eo.predicted[0]), "out_of_range": bool(eo.out_of_range[0]),
        },
        "warnings": eo.warnings,
    }
    text = (
        f"{out['name']} (HIP {out['hip']}) at {out['utc']}\n"
        f"  azimuth   {out['azimuth_deg']:12.7f}°\n"
        f"  elevation {out['elevation_deg']:12.7f}°  (refraction {out['refraction_arcsec']:.2f}\")\n"
        f"  EOP: DUT1 {out['eop']['dut1_s']:+.5f} s, xp {out['eop']['xp_arcsec']:.5f}\", "
        f"yp {out['eop']['yp_arcsec']:.5f}\" from {eo.source}"
        + (" (predicted)" if out["eop"]["predicted"] else "")
        + "".join(f"\n  warning: {w}" for w in eo.warnings)
    )
    emit(out, args.json, text)
    return 0
