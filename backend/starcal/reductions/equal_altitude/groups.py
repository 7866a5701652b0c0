"""Sightings into groups: star keys, group labels and the input rules of a group."""

from __future__ import annotations

import numpy as np

from ...errors import InputError, Problem
from ...exchange import Document
from ..common import Readings
from .fit import MIN_STARS
from .options import Options


def star_keys(readings: Readings) -> np.ndarray:
    """One key per sighting naming its star: "HIP n", or the target for a star without HIP."""
    hip = readings.stars.hip
    return np.array(
        [f"HIP {h}" if h else t for h, t in zip(hip, readings.targets, strict=True)], dtype=object
    )


def group_labels(doc: Document, rows: np.ndarray, source: np.ndarray) -> tuple[np.ndarray, list[str]]:
    """Each sighting's group label (one group '1' when none is named) and the notes."""
    labels = [doc.sightings[i].group for i in rows]
    notes = []
    if all(g is None for g in labels):
        notes.append("no sighting names a group: all sightings were reduced as one group '1'")
        labels = ["1"] * len(labels)
    missing = [int(i) for i, g in zip(source, labels, strict=True) if g is None]
    if missing:
        raise InputError.collect([
            Problem.of("equal_altitude.group_missing", f"sightings[{i}].group") for i in missing
        ])
    return np.array(labels, dtype=object), notes


def validate_groups(labels, keys, mjd: np.ndarray, readings: Readings, opts: Options, n_unknowns: int):
    """Refuse groups that cannot be solved or are not one session, every problem named."""
    problems = []
    for g in ordered_unique(labels):
        sel = labels == g
        first = int(readings.index[np.flatnonzero(sel)[0]])
        n_stars = np.unique(keys[sel]).size
        if n_stars < MIN_STARS:
            problems.append(Problem.of("equal_altitude.group_too_few_stars",
                                       f"sightings[{first}].group",
                                       g=g,
                                       n_stars=n_stars,
                                       min_stars=MIN_STARS))
        if sel.sum() <= n_unknowns + 1:
            problems.append(Problem.of("equal_altitude.group_too_few_sightings",
                                       f"sightings[{first}].group",
                                       g=g,
                                       sum=int(sel.sum()),
                                       value=n_unknowns + 1))
        span_h = (mjd[sel].max() - mjd[sel].min()) * 24.0
        if span_h > opts.max_group_span_h:
            problems.append(Problem.of("equal_altitude.group_span",
                                       f"sightings[{first}].group",
                                       g=g,
                                       value=span_h / 24.0,
                                       max_group_span_h=opts.max_group_span_h))
    if problems:
        raise InputError.collect(problems)


def ordered_unique(labels) -> list[str]:
    """The distinct labels in order of first appearance."""
    seen: dict[str, None] = {}
    for g in labels:
        seen.setdefault(g, None)
    return list(seen)


