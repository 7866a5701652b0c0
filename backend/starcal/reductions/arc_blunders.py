"""Wrong-star blunders in an arc-length night: found, their pairs rejected, the star named.

Two tests, both on by default (``options.reject_outliers``):

1. Direction (compensated mode, at least 4 distinct targets): all units (face-combined
   readings) are oriented on the theory by one rigid rotation (:mod:`.orientation`: azimuth
   zero, approximate site and clock are rigid); a unit left more than
   :data:`ORIENT_LIMIT_DEG` off is a wrong sighting. Every pair it belongs to is rejected:
   a star spoils its own pair, a Polaris unit every pair interpolated from it.
2. Arc (both modes): the d − K of the remaining pairs against the model Δ + IE·∂(d − K)/∂IE
   (the vertical index error reaches each arc through its geometry, :func:`.arc_pointing.design_matrix`;
   the arc method's analogue of the equal-altitude altitude term), rejected by the iterated
   robust rule of :mod:`.outliers` at k = ``options.reject_sigma``. A Polaris unit all of whose
   (two or more) pairs fall is the wrong sighting; otherwise the star of a fallen pair is.

Identification (compensated mode): the catalog stars near the named one (within the reading's
offset + :data:`SEARCH_MARGIN_DEG`) are placed at the unit's instants in one
:func:`.identify.candidate_places` call; a candidate explains the reading when its compensated
arc from Polaris (the other end as the pair has it) minus K minus the model is within
max(k·s, :data:`MATCH_FLOOR_ARCSEC`) for every pair of the unit, and its oriented direction
(elevation and azimuth at that instant at the approximate site, after the rotation) is
within :data:`ORIENT_LIMIT_DEG` of the reading. The best (smallest |residual|) is named.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..astro.spherical import ARCSEC_PER_RAD, arc_rad, unit_vector
from .arc_pointing import design_matrix
from .faces import Units, mean_direction
from .identify import candidate_places, describe, near
from .orientation import Orientation, angle_rad, orient
from .outliers import RobustFit, reject_iteratively
from .pairing import Pairs

#: a unit further than this from its named star after orientation is a wrong sighting
ORIENT_LIMIT_DEG = 0.25
#: default k of the arc rule
REJECT_SIGMA = 8.0
#: the robust scale is never taken below this (noise-free data would otherwise reject all)
MIN_SCALE_ARCSEC = 0.2
#: a candidate's arc must match to max(k·s, this)
MATCH_FLOOR_ARCSEC = 10.0
#: candidates are searched within the reading's offset from the named star plus this
SEARCH_MARGIN_DEG = 0.5
#: fewer pairs than this: the arc rule has no robust scale and rejects nothing
MIN_PAIRS = 4


@dataclass
class Screening:
    kept: np.ndarray  # bool per pair
    entries: list[dict] = field(default_factory=list)  # the report's ``rejected``
    rule: str = ""
    fit: RobustFit | None = None


def subset(pairs: Pairs, mask: np.ndarray) -> Pairs:
    idx = np.flatnonzero(mask)
    return Pairs(pairs.star[idx], pairs.ref_before[idx], pairs.ref_after[idx], pairs.weight[idx],
                 [pairs.kind[i] for i in idx])


def _uses(pairs: Pairs, units: int | np.ndarray) -> np.ndarray:
    """Pairs whose arc depends on ``units`` (as the star or as a Polaris end with weight > 0)."""
    u = np.asarray(units)[..., None]  # one unit → (pairs,); M units → (M, pairs)
    return ((pairs.star == u) | ((pairs.ref_before == u) & (pairs.weight < 1.0))
            | ((pairs.ref_after == u) & (pairs.weight > 0.0)))


def rule_text(k: float) -> str:
    return (f"a unit more than {ORIENT_LIMIT_DEG:g}° from its named star after orienting all readings "
            "by one rotation (compensated mode, 4 or more targets) rejects every pair it belongs to; "
            f"then, iterated, the pair with the largest |v| is rejected while |v| > {k:g}·s, v = d − K − "
            "(Δ + IE share), s = max(1.4826·median|v − median v| over all remaining pairs, "
            f"{MIN_SCALE_ARCSEC:g}\"), keeping at least 3 pairs; a Polaris unit whose pairs all fall "
            "is the wrong sighting")


def screen(night, units: Units, pairs: Pairs, ev: dict, mode: str, k: float, factors: dict, catalog,
           site, eop_override, eop_dir) -> Screening:
    """The two tests of the module docstring; ``k`` ≤ 0 switches both off."""
    n = len(pairs)
    if k <= 0:
        return Screening(np.ones(n, dtype=bool), [], "none (options.reject_outliers is false)")
    meas = units.combine(night.az, night.el)
    ori = None
    if mode == "compensated":
        theo_az, theo_el = units.combine(night.theory_az, night.theory_el)
        ori = orient(meas[0], meas[1], theo_az, theo_el, units.key, np.radians(ORIENT_LIMIT_DEG))
    bad_dir = list(ori.flagged) if ori is not None else []
    spoiled = np.zeros(n, dtype=bool)
    for u in bad_dir:
        spoiled |= _uses(pairs, u)
    y = np.where(spoiled, np.nan, ev["diff"] - ev["rotation_arcsec"])
    design = np.ones((n, 1))
    ie = design_matrix(["IE"], *ev["ends"], **factors)
    if np.all(np.isfinite(ie)) and np.sqrt(np.mean(ie ** 2)) > 1e-3 and (~spoiled).sum() >= 6:
        design = np.column_stack([design, ie])
    fit = reject_iteratively(y, design, k if (~spoiled).sum() >= MIN_PAIRS else 0.0,
                             min_kept=3, min_scale=MIN_SCALE_ARCSEC)
    fallen = ~spoiled & ~fit.kept
    kept = ~spoiled & fit.kept
    bad_units: list[tuple[int, str]] = [(u, "direction") for u in bad_dir]
    blamed = np.zeros(n, dtype=bool)
    refs = np.flatnonzero(units.is_ref)
    mine = _uses(pairs, refs) & ~spoiled  # (Polaris units × pairs)
    guilty = (mine.sum(axis=1) >= 2) & np.all(fallen | ~mine, axis=1)
    for q in np.flatnonzero(guilty):
        bad_units.append((int(refs[q]), "arc"))
        blamed |= mine[q]
    for j in np.flatnonzero(fallen & ~blamed):
        bad_units.append((int(pairs.star[j]), "arc"))
    delta = float(np.mean(ev["diff"][kept])) if kept.any() else float("nan")
    entries = _entries(night, units, pairs, ev, bad_units, ori, fit, k, delta, catalog, site,
                       eop_override, eop_dir, mode)
    return Screening(kept, entries, rule_text(k), fit)


def _entries(night, units, pairs, ev, bad_units, ori: Orientation | None, fit: RobustFit, k, delta,
             catalog, site, eop_override, eop_dir, mode) -> list[dict]:
    if not bad_units:
        return []
    tol = max(k * fit.scale, MATCH_FLOOR_ARCSEC)
    ids = _identify(night, units, pairs, ev, [u for u, _ in bad_units], ori, fit, tol, catalog, site,
                    eop_override, eop_dir) if ori is not None and mode == "compensated" else {}
    out = []
    for u, why in bad_units:
        mine = np.flatnonzero(_uses(pairs, u))
        res = ev["diff"][mine] - delta
        worst = float(res[int(np.argmax(np.abs(res)))]) if mine.size else float("nan")
        members = night.frames([units.first[u], units.second[u]])  # a burst: all its frames
        target = str(night.r.targets[units.first[u]])
        is_ref = bool(units.is_ref[u])
        ident = ids.get(u)
        reason = _reason(target, is_ref, why, u, ori, set(mine.tolist()), fit, k, ident, mode,
                         [int(night.doc_index[units.first[pairs.star[j]]]) for j in mine])
        burst = night.doc.sightings[int(night.r.index[units.first[u]])].burst
        if burst is not None and len(members) > 1:
            reason = f"burst {burst!r} ({len(members)} frames, rejected as one): {reason}"
        for m in members:
            out.append({"index": m, "target": target, "residual_arcsec": worst, "reason": reason,
                        "identified_as": ident})
    return sorted(out, key=lambda e: e["index"])


def _reason(target, is_ref, why, u, ori, rows, fit, k, ident, mode, star_indices) -> str:
    if why == "direction":
        head = (f"this reading lies {np.degrees(ori.residual_rad[u]):.2f}° from where {target} was at "
                "that instant (all readings oriented by one rotation on the others): another star was "
                "probably sighted")
    else:
        v = max((abs(x.residual) for x in fit.rejections if x.row in rows), default=float("nan"))
        head = (f"the pair's arc is {v:.1f}\" off the night's model (Δ and the index error's share), "
                f"more than {k:g}·s = {k * fit.scale:.1f}\": a misreading or another star")
    if is_ref:
        head += ("; a wrong Polaris spoils every pair interpolated from it: the pairs of sightings "
                 f"{', '.join(map(str, star_indices))} were rejected")
    if ident is not None:
        name = ident["name"]
        if name != f"HIP {ident['hip']}":
            name += f" (HIP {ident['hip']})"
        tail = (f"; the reading fits {name} to {ident['residual_arcsec']:+.1f}\" in arc: "
                f"correct the target to it or re-observe {target}")
    elif mode != "compensated":
        tail = (f"; classic mode has no places to put another star in its place (give UTC, compensated "
                f"mode, to name it): re-observe {target} or exclude it")
    elif ori is None:
        tail = f"; too few stars to orient the readings and name the star sighted: re-observe {target}"
    else:
        tail = f"; no catalog star fits the reading: re-observe {target} or exclude it"
    return head + tail


def _identify(night, units: Units, pairs: Pairs, ev, bad_units: list[int], ori: Orientation, fit: RobustFit,
              tol, catalog, site, eop_override, eop_dir) -> dict[int, dict]:
    """unit → identified_as (the candidate that explains every pair of the unit), vectorized."""
    bad = np.array(sorted(set(bad_units)), dtype=int)
    r = night.r
    first, second = units.first[bad], units.second[bad]
    offset = ori.residual_rad[bad]
    reading, star = near(catalog, r.stars.ra_rad[first], r.stars.dec_rad[first],
                         offset + np.radians(SEARCH_MARGIN_DEG), r.stars.hip[first])
    utc = night.utc[np.stack([first, second], axis=1)]  # a burst at its mean instant
    cand = candidate_places(catalog, reading, star, utc, site, eop_override, eop_dir)
    if not len(cand):
        return {}
    c_az, c_el = mean_direction(cand.azimuth_rad[:, 0], cand.elevation_rad[:, 0],
                                cand.azimuth_rad[:, 1], cand.elevation_rad[:, 1])
    meas_az, meas_el = units.combine(night.az, night.el)
    oriented = unit_vector(meas_az[bad], meas_el[bad]) @ ori.rotation
    off = angle_rad(oriented[reading], unit_vector(c_az, c_el))
    th_az, th_el = units.combine(night.theory_az, night.theory_el)
    uses = _uses(pairs, bad)  # (suspect units × pairs)
    row, j = np.nonzero(uses[cand.reading])  # every (candidate row, pair of its unit)
    u = bad[cand.reading[row]]
    b, a, w, s = pairs.ref_before[j], pairs.ref_after[j], pairs.weight[j], pairs.star[j]

    def end(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The theory direction of units ``x``, the candidate's in place of the suspect unit."""
        mine = x == u
        return np.where(mine, c_az[row], th_az[x]), np.where(mine, c_el[row], th_el[x])

    (b_az, b_el), (a_az, a_el), (s_az, s_el) = end(b), end(a), end(s)
    pa, pe = mean_direction(b_az, b_el, a_az, a_el, w)
    res = (arc_rad(pa, pe, s_az, s_el) - ev["k_rad"][j]) * ARCSEC_PER_RAD - fit.model[j]
    worst_abs = np.zeros(len(cand))
    np.maximum.at(worst_abs, row, np.abs(res))
    worst = np.zeros(len(cand))
    at_max = np.abs(res) == worst_abs[row]
    worst[row[at_max]] = res[at_max]
    ok = (np.abs(worst) <= tol) & (off <= np.radians(ORIENT_LIMIT_DEG))
    out: dict[int, dict] = {}
    for i, u in enumerate(bad):
        rows = np.flatnonzero(ok & (cand.reading == i))
        if rows.size:
            best = rows[int(np.argmin(np.abs(worst[rows])))]
            out[int(u)] = {**describe(catalog, int(cand.star[best])), "residual_arcsec": float(worst[best])}
    return out
