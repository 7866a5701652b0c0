"""Face left / face right: the reading convention StarCal accepts, and combining the two faces.

Convention (documented in the exchange format): a face-right (``"R"``) reading gives

- ``azimuth_deg`` as read on the horizontal circle, i.e. about the face-left reading + 180°
  (the telescope is transited and the alidade turned half round); StarCal subtracts 180°;
- ``elevation_deg`` as the elevation angle the telescope points at (the vertical circle
  reading already reduced, e.g. 180° − circle reading on an instrument whose circle runs
  past 90°); it must lie in 5°..90° like any reading.

Readings without ``face`` are taken as face left. The standard combination of a face-left
and a face-right reading of one target taken close together is the mean of the two
(reduced) directions at the mean instant: collimation (± c sec E) and the vertical index
error (± i) change sign between the faces and cancel. In compensated mode the theoretical
directions of the two instants are combined the same way, so the star's motion between the
two readings cancels exactly instead of leaving a curvature term.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..astro.spherical import wrap_pi
from ..errors import InputError, Problem

#: A face-right azimuth further than this from its face-left partner (after removing 180°)
#: means the reading does not follow the convention above.
MAX_FACE_DISAGREEMENT_RAD = np.radians(10.0)


def reduced_azimuth_rad(azimuth_rad: np.ndarray, faces: list[str | None]) -> np.ndarray:
    """Azimuth in the face-left sense: face-right readings less 180°."""
    is_r = np.array([f == "R" for f in faces], dtype=bool)
    return np.mod(np.asarray(azimuth_rad) - np.where(is_r, np.pi, 0.0), 2 * np.pi)


def mean_direction(az1, el1, az2, el2, w=0.5):
    """Weighted mean of two nearby directions (az wrapped), w the weight of the second."""
    return np.mod(az1 + w * wrap_pi(az2 - az1), 2 * np.pi), el1 + w * (el2 - el1)


@dataclass
class Units:
    """Observations after face combining: each unit is one reading or an L+R pair."""

    first: np.ndarray  # reading position (into the Readings arrays) of the first member
    second: np.ndarray  # second member; = first for a single reading
    key: np.ndarray  # target identity (object array)
    is_ref: np.ndarray  # bool: the reference star (Polaris)
    t_s: np.ndarray  # mean instant, s since the first reading (NaN without times)
    face: list[str]  # "L", "R" or "L+R"
    pair_label: list[str | None]

    def __len__(self) -> int:
        return int(self.first.size)

    def combine(self, az_rad: np.ndarray, el_rad: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Per-reading directions → per-unit directions (the face mean)."""
        return mean_direction(az_rad[self.first], el_rad[self.first],
                              az_rad[self.second], el_rad[self.second])


def build_units(
    order: np.ndarray,
    key: np.ndarray,
    is_ref: np.ndarray,
    t_s: np.ndarray,
    faces: list[str],
    labels: list[str | None],
    az_rad: np.ndarray,
    doc_index: np.ndarray,
    *,
    combine: bool,
    window_s: float,
    only_face: str | None = None,
) -> Units:
    """Walk the readings in time ``order``; join consecutive L/R readings of one target.

    ``only_face`` keeps the readings of one face and combines nothing (the single-face
    results of the report).
    """
    seq = [int(i) for i in order if only_face is None or faces[i] == only_face]
    first: list[int] = []
    second: list[int] = []
    problems: list[Problem] = []
    k = 0
    while k < len(seq):
        i = seq[k]
        j = seq[k + 1] if k + 1 < len(seq) else None
        if (
            combine and j is not None and key[i] == key[j] and {faces[i], faces[j]} == {"L", "R"}
            and labels[i] == labels[j]
            and (np.isnan(t_s[i]) or abs(t_s[j] - t_s[i]) <= window_s)
        ):
            if abs(wrap_pi(az_rad[j] - az_rad[i])) > MAX_FACE_DISAGREEMENT_RAD:
                r = i if faces[i] == "R" else j
                problems.append(Problem.of("faces.face_right_azimuth_off",
                                           f"sightings[{int(doc_index[r])}].azimuth_deg",
                                           wrap_pi=np.degrees(abs(wrap_pi(az_rad[j] - az_rad[i])))))
            first.append(i)
            second.append(j)
            k += 2
        else:
            first.append(i)
            second.append(i)
            k += 1
    if problems:
        raise InputError.collect(problems)
    f = np.array(first, dtype=int)
    s = np.array(second, dtype=int)
    return Units(
        first=f,
        second=s,
        key=key[f],
        is_ref=is_ref[f],
        t_s=0.5 * (t_s[f] + t_s[s]),
        face=["L+R" if a != b else faces[a] for a, b in zip(first, second, strict=True)],
        pair_label=[labels[a] for a in first],
    )
