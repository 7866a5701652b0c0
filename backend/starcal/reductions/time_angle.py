"""Time-angle (hour-angle) pointing calibration (seed 000 eq. 1; docs/design.md §1b).

Needs exact UTC (≤ 1 ms) and the station's surveyed coordinates: each reading is compared
with the star's computed observed place — topocentric, refracted with the reading's own
meteo (one :func:`~starcal.astro.places.observed_places` call for all sightings):

    ΔA cos E = wrap(A_read − A_calc) · cos E_calc        ΔE = E_read − E_calc

(measured minus computed, the paper's sign). Face-right azimuths are reduced by 180°
(convention of :mod:`.faces`). The summary gives the means, the sample standard deviations
(n − 1) and n, over all sightings and per face when both faces were read. A missing or
approximate site is refused: an error of 0.5° in the site is 1800" in these residuals.
The station's coordinates must be astronomical (the instrument is levelled to the plumb
line); geodetic (GNSS) ones are converted with the site's deflection of the vertical
(:mod:`.deflection`), and the report says which it used.

Frame bursts (:mod:`.bursts`; outlying frames already rejected within their burst) are one
reading each, as in the arc-length method: the mean direction of the kept frames (unit
vectors) at their mean instant against the mean of the computed places at each frame's own
instant, so the star's motion during the burst is in both and ΔA cos E, ΔE are exact to
first order. The frames of one pointing share its pointing error; counted one by one they
would make n, σ of the mean and a pointing model's formal errors √(frames) too optimistic.
"""

from __future__ import annotations

import numpy as np
from astropy.time import TimeDelta

from ..astro.places import Site, observed_places
from ..astro.spherical import ARCSEC_PER_RAD, wrap_pi
from ..errors import InputError
from ..exchange import Document, SiteIn
from . import bursts as frame_bursts
from . import low_elevation
from .common import ReductionContext, provenance
from .deflection import SiteCoordinates, site_coordinates
from .faces import reduced_azimuth_rad
from .skipping import prepare_skipping

OPTIONS = ("skip_bad_sightings", *low_elevation.OPTIONS)


def _stats(daz: np.ndarray, de: np.ndarray) -> dict:
    n = int(daz.size)
    return {
        "mean_daz_cos_el_arcsec": float(np.mean(daz)),
        "mean_del_arcsec": float(np.mean(de)),
        "sigma_daz_cos_el_arcsec": float(np.std(daz, ddof=1)) if n > 1 else None,
        "sigma_del_arcsec": float(np.std(de, ddof=1)) if n > 1 else None,
        "n": n,
    }


def _site(doc: Document) -> tuple[Site, SiteCoordinates, SiteIn]:
    if doc.site is None:
        raise InputError("the time-angle method needs the station's surveyed coordinates: give "
                         "site.latitude_deg, site.longitude_deg and site.height_m (or use the arc-length "
                         "method, which needs no site)", "site")
    if doc.site.approximate:
        raise InputError("the site is marked approximate: the time-angle method needs surveyed "
                         "coordinates (an error of 0.5° is 1800\" in the residuals); give them with "
                         "approximate=false, or use the arc-length method", "site.approximate")
    s = doc.site
    coords = site_coordinates(s)
    lat, lon = coords.astronomical(s.latitude_deg, s.longitude_deg)
    return Site(lat, lon, s.height_m), coords, s


def reduce(doc: Document, ctx: ReductionContext) -> dict:
    """Time-angle report of ``doc`` (JSON-ready); :class:`InputError` names bad input."""
    site, coords, given = _site(doc)
    warnings = [f"option {k!r} is not a time_angle option and was ignored"
                for k in doc.options if k not in OPTIONS]
    doc, r, skipped = prepare_skipping(doc, ctx, need_utc=True)
    r_utc, r_eo = r.timed()
    places = observed_places(r.stars, r_utc, site, meteo=r.meteo, eo=r_eo, refraction=r.refraction_model)
    faces = [doc.sightings[i].face or "L" for i in r.index]
    az_read = reduced_azimuth_rad(r.azimuth_rad, faces)
    el_read = r.elevation_obs_rad
    calc_az, calc_el, refr = places.azimuth_rad, places.elevation_rad, places.refraction_rad
    positions = np.arange(len(r.index))
    members: dict[int, np.ndarray] = {}
    by_burst = frame_bursts.groups([doc.sightings[i].burst for i in r.index])
    if by_burst:
        az_read, el_read, calc_az, calc_el, refr, r_utc, positions, members = _collapse(
            doc, r.index, by_burst, r_utc, az_read, el_read, calc_az, calc_el, refr)
    calc_az_deg, calc_el_deg = ((np.degrees(calc_az), np.degrees(calc_el)) if by_burst
                                else (places.azimuth_deg, places.elevation_deg))
    daz = wrap_pi(az_read - calc_az) * np.cos(calc_el) * ARCSEC_PER_RAD
    de = (el_read - calc_el) * ARCSEC_PER_RAD
    utc = [s + "Z" for s in r_utc.isot]
    rows = []
    for k in positions:
        row = {
            "sighting": doc.source_index(int(r.index[k])),
            "target": str(r.stars.label[k] or r.targets[k]),
            "utc": utc[k],
            "face": faces[k],
            "azimuth_deg": float(np.degrees(az_read[k])),
            "elevation_deg": float(np.degrees(el_read[k])),
            "computed_azimuth_deg": float(calc_az_deg[k]),
            "computed_elevation_deg": float(calc_el_deg[k]),
            "refraction_arcsec": float(refr[k] * ARCSEC_PER_RAD),
            "daz_cos_el_arcsec": float(daz[k]),
            "del_arcsec": float(de[k]),
        }
        if int(k) in members:
            row["burst"] = str(doc.sightings[int(r.index[k])].burst)
            row["frames"] = [doc.source_index(int(r.index[q])) for q in members[int(k)]]
            row["n_frames"] = len(row["frames"])
        rows.append(row)
    daz, de = daz[positions], de[positions]
    faces = [faces[k] for k in positions]
    by_face = None
    if set(faces) == {"L", "R"}:
        is_r = np.array([f == "R" for f in faces])
        by_face = {"L": _stats(daz[~is_r], de[~is_r]), "R": _stats(daz[is_r], de[is_r])}
    warnings.extend(r_eo.warnings)
    warnings.extend(r.notes)
    report = {
        "method": "time_angle",
        **_stats(daz, de),
        "sightings": rows,
        "faces": by_face,
        "site": {"latitude_deg": site.latitude_deg, "longitude_deg": site.longitude_deg,
                 "height_m": site.height_m, "approximate": False},
        "coordinates": {**coords.describe("the site's latitude and longitude"),
                        **({"given": {"latitude_deg": given.latitude_deg,
                                      "longitude_deg": given.longitude_deg}} if coords.geodetic else {})},
        "warnings": warnings,
        "provenance": provenance(
            ctx, r, site_approximate=False,
            refraction_mode="added to each computed place with the reading's meteo (vacuum -> observed "
                            "elevation; the ray trace inverted by fixed-point iteration)",
            theory="observed places: ERFA apco/atioq as astropy AltAz (IAU 2006/2000A, diurnal "
                   "aberration, polar motion), refracted with each reading's meteo",
        ),
    }
    if skipped:
        report["skipped"] = skipped
    if by_burst and isinstance(report["provenance"].get("bursts"), dict):
        report["provenance"]["bursts"]["reading"] = BURST_READING
    return report


BURST_READING = ("each burst is one reading: the mean direction (unit vectors) of its kept frames at "
                 "their mean instant against the mean of the computed places at each frame's own "
                 "instant; residuals, n, σ and a pointing-model fit count bursts, not frames")


def _collapse(doc: Document, index: np.ndarray, by_burst: dict[str, np.ndarray], r_utc, az_read, el_read,
              calc_az, calc_el, refr):
    """Each burst's frames → one reading at its first frame's position (:data:`BURST_READING`);
    a burst spanning more than :data:`.bursts.MAX_SPAN_S` is refused naming its field.
    Returns the arrays with the means written in, the positions of the readings (time order
    of the document as reduced) and {position: the burst's frame positions}."""
    az_read, el_read = np.array(az_read, dtype=float), np.array(el_read, dtype=float)
    calc_az, calc_el, refr = (np.array(x, dtype=float) for x in (calc_az, calc_el, refr))
    t_s = (r_utc - r_utc[0]).sec
    rep_t = np.array(t_s, dtype=float)
    drop = np.zeros(len(index), dtype=bool)
    members: dict[int, np.ndarray] = {}
    for label, pos in by_burst.items():
        frame_bursts.check_span(label, t_s[pos], np.array([doc.source_index(int(index[q])) for q in pos]))
        rep = int(pos[0])
        az_read[rep], el_read[rep] = frame_bursts.mean_direction(az_read[pos], el_read[pos])
        calc_az[rep], calc_el[rep] = frame_bursts.mean_direction(calc_az[pos], calc_el[pos])
        refr[rep] = float(np.mean(refr[pos]))
        rep_t[rep] = float(np.mean(t_s[pos]))
        members[rep] = pos
        drop[pos[1:]] = True
    utc = r_utc.copy()
    reps = list(members)
    utc[reps] = r_utc[0] + TimeDelta(rep_t[reps], format="sec")
    return az_read, el_read, calc_az, calc_el, refr, utc, np.flatnonzero(~drop), members
