"""Readings corrected by the tracker's miss distance: the one place every method reads them.

:func:`corrected_readings_deg` gives each sighting's direction to the star: the encoder
reading offset by its miss distance on the sphere (:mod:`starcal.astro.miss_distance`), or
the reading itself when it carries none. Refraction is removed afterwards, as for any
reading. Checked: the document's ``camera`` block is given, pixels come with a plate scale,
offsets lie within the declared field of view; each problem names its field.
"""

from __future__ import annotations

import numpy as np

from ..astro.miss_distance import ARCSEC_PER_RAD, camera_to_horizontal, star_direction
from ..errors import InputError, Problem
from ..exchange import CameraIn, Document, SightingIn


def _camera(doc: Document, index: np.ndarray, has: np.ndarray) -> CameraIn:
    """The document's camera block, which readings with a miss distance need."""
    if doc.camera is None:
        first = int(index[np.flatnonzero(has)[0]])
        raise InputError(f"sightings[{first}] and {int(has.sum()) - 1} others carry a miss distance: give "
                         "the instrument's camera block (camera.rotation_deg, and "
                         "camera.plate_scale_arcsec_per_px for pixels)", "camera")
    return doc.camera


def _offsets_arcsec(cam: CameraIn, rows: list[SightingIn], index: np.ndarray,
                    has: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Camera-frame offsets (arcsec) of the rows with a miss distance; InputError naming fields."""
    problems: list[Problem] = []
    x = np.zeros(len(rows))
    y = np.zeros(len(rows))
    for k, (i, s) in enumerate(zip(index, rows, strict=True)):
        if s.miss_x_px is not None and s.miss_y_px is not None:  # given together (exchange)
            if cam.plate_scale_arcsec_per_px is None:
                problems.append(Problem(f"sightings[{i}].miss_x_px", "a miss distance in pixels needs "
                                        "camera.plate_scale_arcsec_per_px (or give miss_x_arcsec)"))
                continue
            x[k], y[k], unit = (s.miss_x_px * cam.plate_scale_arcsec_per_px,
                                s.miss_y_px * cam.plate_scale_arcsec_per_px, "px")
        elif s.miss_x_arcsec is not None and s.miss_y_arcsec is not None:
            x[k], y[k], unit = s.miss_x_arcsec, s.miss_y_arcsec, "arcsec"
        else:
            continue
        for axis, v in (("x", x[k]), ("y", y[k])):
            fov = getattr(cam, f"field_of_view_{axis}_arcsec")
            if fov is not None and abs(v) > fov / 2:
                problems.append(Problem(
                    f"sightings[{i}].miss_{axis}_{unit}",
                    f"{v:g}″ is beyond the field of view (±{fov / 2:g}″, camera.field_of_view_{axis}_arcsec "
                    f"{fov:g}″): not an image in this camera; check the offset's unit, or exclude the frame"))
    if problems:
        raise InputError.collect(problems)
    return x[has], y[has]


def corrected_readings_deg(doc: Document, rows: list[SightingIn],
                           index: np.ndarray) -> tuple[np.ndarray, np.ndarray, dict | None]:
    """(azimuth, elevation as read, degrees, each reading offset by its miss distance; the
    ``miss_distance`` block for the report, None when no reading has one)."""
    az = np.array([s.azimuth_deg for s in rows], dtype=float)
    el = np.array([s.elevation_deg for s in rows], dtype=float)
    has = np.array([s.miss_x_arcsec is not None or s.miss_x_px is not None for s in rows], dtype=bool)
    if not has.any():
        return az, el, None
    cam = _camera(doc, index, has)
    x_as, y_as = _offsets_arcsec(cam, rows, index, has)
    face_r = np.array([s.face == "R" for s in rows], dtype=bool)[has]
    xi, eta = camera_to_horizontal(x_as / ARCSEC_PER_RAD, y_as / ARCSEC_PER_RAD,
                                   np.radians(cam.rotation_deg), face_r)
    # face right reads about A + 180° on the circle: offset the boresight it points at
    bore_az = np.radians(az[has]) - np.where(face_r, np.pi, 0.0)
    star_az, star_el = star_direction(bore_az, np.radians(el[has]), xi, eta)
    new_az = np.degrees(star_az + np.where(face_r, np.pi, 0.0))
    out_az = az.copy()
    out_az[has] = az[has] + (new_az - az[has] + 180.0) % 360.0 - 180.0  # keep the reading's turn
    out_el = el.copy()
    out_el[has] = np.degrees(star_el)
    block = {
        "applied": int(has.sum()),
        "sightings": [int(i) for i in index[has]],
        "camera_rotation_deg": cam.rotation_deg,
        "plate_scale_arcsec_per_px": cam.plate_scale_arcsec_per_px,
        "largest_offset_arcsec": float(np.hypot(x_as, y_as).max()),
        "method": "the encoder direction offset on the sphere by the camera's miss distance (inverse "
                  "gnomonic projection at the boresight, ERFA tpsts; face right: the image turned by "
                  "180°), before refraction is removed",
    }
    return out_az, out_el, block
