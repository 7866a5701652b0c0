"""Writer of TPOINT ALTAZ pointing-run files: a time-angle session's points for TPOINT.

The layout is the one :mod:`.tpoint_file` reads (caption, ``: ALTAZ``, the run-parameters
line, one record per star, ``END``). Each record is the star's computed observed place
(topocentric, refracted with the reading's meteo: what the instrument should have read)
then the reading as entered, in TPOINT's azimuth convention, south = 0°, east = 90°
(A_tpoint = 180° − A, stated in a comment so the reader and TPOINT agree), decimal degrees
to 1e-8° (0.04 mas). Face-right readings are left out (TPOINT's alt-az records have no
face; collimation, axis tilt and the index change sign between faces) and counted in a
comment, as the fit leaves them out by default.
"""

from __future__ import annotations

from collections.abc import Sequence
from datetime import date

import numpy as np

from ..exchange import Document
from .common import ReductionContext


def _dms(value_deg: float) -> str:
    """Latitude as ``±dd mm ss.ssss`` (the sign on the degrees, also for −0° 30′)."""
    sign = "-" if value_deg < 0 else "+"
    total = round(abs(value_deg) * 3600.0, 4)
    d, rest = divmod(total, 3600.0)
    m, s = divmod(rest, 60.0)
    return f"{sign}{int(d):02d} {int(m):02d} {s:07.4f}"


def _clean(text: str) -> str:
    """One line, no comment character (TPOINT would cut the line there)."""
    return " ".join(text.replace("!", "").split())


def write_tpoint(caption: str, latitude_deg: float, day: date,
                 observed_azimuth_deg: np.ndarray, observed_elevation_deg: np.ndarray,
                 raw_azimuth_deg: np.ndarray, raw_elevation_deg: np.ndarray,
                 labels: list[str], *, run: tuple[float | None, ...] = (),
                 comments: Sequence[str] = ()) -> str:
    """TPOINT ALTAZ text; azimuths given north through east. ``run`` = (temperature °C,
    pressure hPa, height m, relative humidity, wavelength µm), written up to the first None."""
    to_tp = lambda a: np.mod(180.0 - np.asarray(a, dtype=float), 360.0)  # noqa: E731
    cols = np.column_stack([to_tp(observed_azimuth_deg), observed_elevation_deg,
                            to_tp(raw_azimuth_deg), raw_elevation_deg])
    params = [_dms(latitude_deg), f"{day.year} {day.month:02d} {day.day:02d}"]
    for v in run:
        if v is None:
            break
        params.append(f"{v:.4f}")
    lines = [f"! {_clean(c)}" for c in comments]
    lines += ["! azimuths in TPOINT's convention: South = 0, East = 90",
              _clean(caption) or "StarCal pointing run", ": ALTAZ", " ".join(params)]
    lines += [f"{a:13.8f} {e:12.8f} {ra:13.8f} {re:12.8f}  ! {_clean(lab)}"
              for (a, e, ra, re), lab in zip(cols, labels, strict=True)]
    lines.append("END")
    return "\n".join(lines) + "\n"


def _mean(values: list[float | None]) -> float | None:
    vals = [v for v in values if v is not None]
    return float(np.mean(vals)) if len(vals) == len(values) and vals else None


def time_angle_tpoint(doc: Document, ctx: ReductionContext, caption: str) -> str:
    """A time-angle session's face-left points as a TPOINT ALTAZ file (observed = the
    computed observed places of :mod:`.time_angle`, raw = the readings as entered)."""
    from ..errors import InputError
    from .pointing_session import points_from_time_angle

    data, ta, face_r = points_from_time_angle(doc, ctx)
    rows = ta["sightings"]
    keep = np.array([k for k in range(len(rows)) if k not in face_r], dtype=int)
    if keep.size == 0:
        raise InputError("every reading is face right: TPOINT alt-az records are face left; "
                         "export a session with face-left readings", "sightings")
    position = {doc.source_index(j): j for j in range(len(doc.sightings))}
    sights = [doc.sightings[position[rows[k]["sighting"]]] for k in keep]
    t, p, rh, wl = (_mean([getattr(x, name) for x in sights])
                    for name in ("temperature_c", "pressure_hpa", "relative_humidity", "wavelength_um"))
    site = ta["site"]
    comments = [f"{ta['provenance'].get('software', 'StarCal')}: a time-angle session, {keep.size} points",
                "observed = computed observed places (topocentric, refracted with each reading's "
                "meteo); raw = the readings as entered",
                f"site latitude {site['latitude_deg']:.9f} longitude {site['longitude_deg']:.9f} "
                f"height {site['height_m']:.3f} m; run meteo = means of the readings'"]
    if face_r:
        comments.append(f"{len(face_r)} face-right readings left out")
    labels = [f"{data.labels[k]} {rows[k]['target']} {rows[k]['utc']}" for k in keep]
    return write_tpoint(
        caption, site["latitude_deg"], date.fromisoformat(rows[keep[0]]["utc"][:10]),
        np.degrees(data.observed_azimuth_rad[keep]), np.degrees(data.observed_elevation_rad[keep]),
        np.degrees(data.raw_azimuth_rad[keep]), np.degrees(data.raw_elevation_rad[keep]), labels,
        run=(t, p, site["height_m"], rh, wl), comments=comments)
