"""Frame bursts: the frames of one star that share a ``burst`` label, screened as a group.

Each frame keeps its own UTC and is reduced at its own instant; the burst only judges
whether a frame belongs. Within a burst the star moves with the sky, so each coordinate
is fitted by a straight line in time (least squares; a constant without UTC):

    x_i = a + b (t_i − t̄),   x = ΔA cos E, ΔE  (arcsec from the burst's first frame)

A frame is rejected when its offset from the line, ρ = √(r_A² + r_E²), exceeds
max(3.5 σ̂, 0.1″), σ̂ = median(ρ) / √(2 ln 2) (ρ of a 2-D Gaussian is Rayleigh: median
σ √(2 ln 2); P(ρ > 3.5 σ) = e^(−3.5²/2) = 0.2 %); bursts of fewer than 5 frames are not
screened. The kept frames give the burst's mean (at its mean instant), its scatter per
coordinate √(Σ (r_A² + r_E²) / (2 (n − 2))) about the refitted line (n − 1 without UTC),
and its count. All bursts at once (numpy).
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..exchange import Document, SightingIn

MIN_FRAMES = 5
K_SIGMA = 3.5
FLOOR_ARCSEC = 0.1
_RAYLEIGH_MEDIAN = np.sqrt(2.0 * np.log(2.0))


def _line_residuals(g: np.ndarray, t: np.ndarray, x: np.ndarray, w: np.ndarray,
                    n_groups: int) -> tuple[np.ndarray, np.ndarray]:
    """Residuals of x about each group's least-squares line in t (weights w ∈ {0, 1}), and
    the group means of x."""
    n = np.bincount(g, w, n_groups)
    t_mean = np.bincount(g, w * t, n_groups) / n
    x_mean = np.bincount(g, w * x, n_groups) / n
    dt = t - t_mean[g]
    stt = np.bincount(g, w * dt * dt, n_groups)
    stx = np.bincount(g, w * dt * (x - x_mean[g]), n_groups)
    slope = np.divide(stx, stt, out=np.zeros(n_groups), where=stt > 0)
    return x - x_mean[g] - slope[g] * dt, x_mean


def _group_median(g: np.ndarray, v: np.ndarray, n_groups: int) -> np.ndarray:
    order = np.lexsort((v, g))
    counts = np.bincount(g, minlength=n_groups)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    lo = order[starts + (counts - 1) // 2]
    hi = order[starts + counts // 2]
    return 0.5 * (v[lo] + v[hi])


def screen(labels: list[str], targets: list[str], az_deg: np.ndarray, el_deg: np.ndarray,
           t_s: np.ndarray | None, sightings: list[int],
           faces: list[str] | None = None) -> tuple[np.ndarray, list[dict]]:
    """(keep mask, one summary per burst) for frames all carrying a burst label; a burst is
    one star on one face (``faces``, default all L)."""
    names, g = np.unique(np.array(labels, dtype=object), return_inverse=True)
    k = len(names)
    first = np.zeros(k, dtype=int)
    first[g[::-1]] = np.arange(len(g))[::-1]
    for i in range(len(g)):
        if targets[i] != targets[first[g[i]]]:
            raise InputError(f"burst {names[g[i]]!r} mixes {targets[first[g[i]]]!r} and {targets[i]!r}: "
                             "a burst is the frames of one star", f"sightings[{sightings[i]}].burst")
        if faces is not None and faces[i] != faces[first[g[i]]]:
            raise InputError(f"burst {names[g[i]]!r} mixes face {faces[first[g[i]]]} and face {faces[i]}: "
                             "a burst is the frames of one star on one face (give each face its own "
                             "burst label)", f"sightings[{sightings[i]}].face")
    daz = (az_deg - az_deg[first][g] + 180.0) % 360.0 - 180.0
    de = el_deg - el_deg[first][g]
    x, y = daz * np.cos(np.radians(el_deg)) * 3600.0, de * 3600.0
    t = np.zeros(len(g)) if t_s is None else np.asarray(t_s, dtype=float)
    ones = np.ones(len(g))
    rx, _ = _line_residuals(g, t, x, ones, k)
    ry, _ = _line_residuals(g, t, y, ones, k)
    rho = np.hypot(rx, ry)
    sigma = _group_median(g, rho, k) / _RAYLEIGH_MEDIAN
    counts = np.bincount(g, minlength=k)
    limit = np.maximum(K_SIGMA * sigma, FLOOR_ARCSEC)
    keep = ~((rho > limit[g]) & (counts[g] >= MIN_FRAMES))
    w = keep.astype(float)
    rx, _ = _line_residuals(g, t, x, w, k)
    ry, _ = _line_residuals(g, t, y, w, k)
    n_used = np.bincount(g, w, k)
    ss = np.bincount(g, w * (rx * rx + ry * ry), k)
    dof = n_used - (2 if t_s is not None else 1)
    scatter = np.sqrt(np.divide(ss, 2 * dof, out=np.full(k, np.nan), where=dof > 0))
    mean_daz = np.bincount(g, w * daz, k) / n_used
    mean_de = np.bincount(g, w * de, k) / n_used
    mean_t = np.bincount(g, w * t, k) / n_used
    out = []
    for j in range(k):
        rows = np.flatnonzero(g == j)
        out.append({
            "burst": str(names[j]), "target": targets[first[j]], "n_frames": int(counts[j]),
            "n_used": int(n_used[j]),
            "mean_azimuth_deg": float((az_deg[first[j]] + mean_daz[j]) % 360.0),
            "mean_elevation_deg": float(el_deg[first[j]] + mean_de[j]),
            "mean_time_s": None if t_s is None else float(mean_t[j]),
            "scatter_arcsec": None if not np.isfinite(scatter[j]) else float(scatter[j]),
            "screened": bool(counts[j] >= MIN_FRAMES),
            "rejected": [{"sighting": int(sightings[i]), "offset_arcsec": float(rho[i])}
                         for i in rows if not keep[i]],
        })
    return keep, out


def screen_document(doc: Document, rows: list[SightingIn], index: np.ndarray,
                    az_deg: np.ndarray, el_deg: np.ndarray) -> tuple[np.ndarray, dict | None]:
    """(keep mask over ``rows``, the report's ``bursts`` block or None without bursts).
    Frames without a label are kept; az/el are the readings as corrected (miss distance)."""
    has = np.array([s.burst is not None for s in rows], dtype=bool)
    if not has.any():
        return np.ones(len(rows), dtype=bool), None
    sel = np.flatnonzero(has)
    sub = [rows[i] for i in sel]
    t_s = None
    instants = [s.utc for s in sub if s.utc is not None]
    t0 = min(instants) if len(instants) == len(sub) else None
    if t0 is not None:
        t_s = np.array([(t - t0).total_seconds() for t in instants])
    labels = [str(s.burst) for s in sub]
    keep_sub, summary = screen(labels, [s.target for s in sub], az_deg[sel],
                               el_deg[sel], t_s, [int(index[i]) for i in sel],
                               [s.face or "L" for s in sub])
    keep = np.ones(len(rows), dtype=bool)
    keep[sel] = keep_sub
    block = {"bursts": summary, "frames_rejected": int((~keep).sum()),
             "rule": f"offset from the burst's straight line in time beyond max({K_SIGMA:g} σ, "
                     f"{FLOOR_ARCSEC:g}″), σ = median offset / √(2 ln 2); bursts of ≥ {MIN_FRAMES} frames; "
                     "rejected frames are left out of the reduction",
             "time_origin_utc": None if t0 is None else t0.isoformat()}
    return keep, block


#: a burst is one pointing: its frames within this of each other (a tracker's burst lasts seconds)
MAX_SPAN_S = 120.0


def check_span(label: str, t_s: np.ndarray, doc_index: np.ndarray) -> None:
    """Refuse a burst whose frames (instants ``t_s``, document indices ``doc_index``) span more
    than :data:`MAX_SPAN_S`, naming its latest frame's ``burst`` field."""
    span = float(np.ptp(t_s)) if len(t_s) else 0.0
    if span > MAX_SPAN_S:
        last = int(doc_index[int(np.argmax(t_s))])
        raise InputError(f"burst {label!r} spans {span:.0f} s, more than {MAX_SPAN_S:g} s: a "
                         "burst is the frames of one pointing; give each pointing its own label",
                         f"sightings[{last}].burst")


def mean_direction(lon_rad: np.ndarray, lat_rad: np.ndarray) -> tuple[float, float]:
    """The normalised mean of unit vectors (no azimuth wrap, exact at the zenith too)."""
    c = np.cos(lat_rad)
    x, y, z = np.mean(c * np.cos(lon_rad)), np.mean(c * np.sin(lon_rad)), np.mean(np.sin(lat_rad))
    return float(np.arctan2(y, x) % (2 * np.pi)), float(np.arctan2(z, np.hypot(x, y)))


def groups(labels: list[str | None]) -> dict[str, np.ndarray]:
    """Positions of each burst label's frames (first appearance order); unlabelled frames left out."""
    out: dict[str, list[int]] = {}
    for position, label in enumerate(labels):
        if label is not None:
            out.setdefault(label, []).append(position)
    return {k: np.array(v, dtype=int) for k, v in out.items()}
