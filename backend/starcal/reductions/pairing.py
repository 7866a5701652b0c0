"""Pairing star sightings with reference-star (Polaris) sightings.

Rules, in the order ``pairing="auto"`` applies them to each star unit:

- ``explicit``: units carrying a ``pair`` label pair with the Polaris unit(s) of the same
  label (two Polaris units of one label bracket the star);
- ``bracketed``: Polaris units both before and after the star (in time order), no more than
  ``bracket_max_s`` apart: Polaris is interpolated linearly to the star's instant;
- ``preceding``: the Polaris unit before the star (the paper's sequence P S P S …);
- ``following``: the Polaris unit after the star, when none precedes it.

``pairing="preceding"`` forbids bracketing, ``"explicit"`` requires labels on every star.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError, Problem
from .faces import Units

PAIRINGS = ("auto", "preceding", "bracketed", "explicit")


@dataclass
class Pairs:
    star: np.ndarray  # unit index of the star
    ref_before: np.ndarray  # unit index of the (first) Polaris
    ref_after: np.ndarray  # second Polaris when bracketed, else = ref_before
    weight: np.ndarray  # interpolation weight of ref_after (0 when not bracketed)
    kind: list[str]

    def __len__(self) -> int:
        return int(self.star.size)


def _weight(units: Units, b: int, a: int, s: int) -> float:
    if a == b:
        return 0.0
    tb, ta, ts = units.t_s[b], units.t_s[a], units.t_s[s]
    if np.isnan(tb) or np.isnan(ta) or ta == tb:
        return 0.5
    return float((ts - tb) / (ta - tb))


def pair_units(units: Units, pairing: str, bracket_max_s: float, doc_field) -> Pairs:
    """Pairs of (star unit, Polaris unit[s]); ``doc_field(unit)`` names a unit's sighting."""
    if pairing not in PAIRINGS:
        raise InputError(f"unknown pairing {pairing!r}: use one of {', '.join(PAIRINGS)}",
                         "options.pairing")
    n = len(units)
    refs = np.flatnonzero(units.is_ref)
    stars = np.flatnonzero(~units.is_ref)
    if refs.size == 0 or stars.size == 0:
        what = "Polaris" if refs.size == 0 else "star (other than Polaris)"
        raise InputError(
            f"no Polaris–star pair: the sightings contain no {what}; the arc method needs "
            "Polaris and at least one other star read one after the other", "sightings")
    by_label: dict[str, list[int]] = {}
    for r in refs:
        ref_label = units.pair_label[r]
        if ref_label is not None:
            by_label.setdefault(ref_label, []).append(int(r))
    prev_ref = np.full(n, -1)
    next_ref = np.full(n, -1)
    last = -1
    for u in range(n):
        prev_ref[u] = last
        if units.is_ref[u]:
            last = u
    last = -1
    for u in range(n - 1, -1, -1):
        next_ref[u] = last
        if units.is_ref[u]:
            last = u
    out_s: list[int] = []
    out_b: list[int] = []
    out_a: list[int] = []
    out_k: list[str] = []
    problems: list[Problem] = []
    for s in stars:
        label = units.pair_label[s]
        if label is not None and pairing in ("auto", "explicit"):
            mates = by_label.get(label, [])
            if not mates or len(mates) > 2:
                problems.append(Problem(
                    f"{doc_field(s)}.pair",
                    f"pair label {label!r} matches {len(mates)} Polaris sightings: give the label "
                    "to one Polaris sighting (or to the two that bracket the star)"))
                continue
            b, a = mates[0], mates[-1]
            out_s.append(int(s))
            out_b.append(b)
            out_a.append(a)
            out_k.append("explicit" if a == b else "explicit_bracketed")
            continue
        if pairing == "explicit":
            problems.append(Problem(f"{doc_field(s)}.pair",
                                    "pairing 'explicit' needs a pair label on every star sighting"))
            continue
        b, a = int(prev_ref[s]), int(next_ref[s])
        span = units.t_s[a] - units.t_s[b] if a >= 0 and b >= 0 else np.inf
        if b >= 0 and a >= 0 and pairing != "preceding" and not span > bracket_max_s:
            chosen = (b, a, "bracketed")
        elif b >= 0:
            chosen = (b, b, "preceding")
        else:
            chosen = (a, a, "following")
        out_s.append(int(s))
        out_b.append(chosen[0])
        out_a.append(chosen[1])
        out_k.append(chosen[2])
    if problems:
        raise InputError.collect(problems)
    star = np.array(out_s, dtype=int)
    before = np.array(out_b, dtype=int)
    after = np.array(out_a, dtype=int)
    weight = np.array([_weight(units, b, a, s) for b, a, s in zip(before, after, star, strict=True)])
    return Pairs(star, before, after, weight, out_k)
