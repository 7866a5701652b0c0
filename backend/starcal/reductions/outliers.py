"""Iterated robust rejection against a linear residual model (the equal-altitude rule, general).

Values y (n), a design matrix A (n × u), k. Start: x from a least-absolute-deviations fit
(iteratively reweighted least squares), which one blunder cannot drag the way it drags least
squares (a 7,000" pair pulls a fitted index-error slope far enough to hide itself); the rows
beyond k·s of it (s its robust scale, below) are set aside. Then, iterated until the kept set
no longer changes: x = least squares on the kept rows, residuals v = y − A·x of *every* row,
s = max(1.4826·median|v − median v| over all rows (:func:`.least_squares.robust_sigma`),
m0 of the kept rows, ``min_scale``), kept = the rows with |v| ≤ k·s. The median part is over
all rows, rejected ones included, as in :mod:`.equal_altitude`: a few blunders can neither
inflate it (and hide) nor, once rejected, shrink it and start a cascade. The m0 part (of the
kept rows only, so no blunder inflates it) stops the cascade that the median's own scatter
starts with few rows: over 12 pairs 1.4826·MAD falls below 0.4 σ in about 2 % of clean
nights. A row set aside by the start comes back when the least-squares model explains it. At
least max(``min_kept``, u + 2) rows (those with the smallest |v|) are always kept.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import least_squares

_MAX_ITERATIONS = 30


@dataclass
class Rejection:
    row: int
    residual: float  # v of the row at the final solution
    scale: float  # s at the final solution
    order: int  # 1, 2, … by decreasing |v|


@dataclass
class RobustFit:
    kept: np.ndarray  # bool per row
    residual: np.ndarray  # v per row at the final solution
    model: np.ndarray  # A·x per row at the final solution
    scale: float
    rejections: list[Rejection] = field(default_factory=list)


def reject_iteratively(y, design, k: float, *, min_kept: int = 3, min_scale: float = 0.0) -> RobustFit:
    """The rule of the module docstring; ``k`` ≤ 0 rejects nothing (the fit is still returned)."""
    y = np.asarray(y, dtype=float)
    a = np.asarray(design, dtype=float).reshape(y.size, -1)
    finite = np.isfinite(y)
    kept = finite.copy()
    if not kept.any():
        return RobustFit(kept, y.copy(), np.zeros_like(y), float(min_scale))
    x = _l1(a[kept], y[kept]) if k > 0 else least_squares.solve(a[kept], y[kept]).dx
    floor = max(min_kept, a.shape[1] + 2)
    start = True
    for _ in range(_MAX_ITERATIONS if k > 0 else 0):
        v = np.where(finite, y - a @ x, np.nan)
        scale = _scale(v, finite, kept, a.shape[1], min_scale, start)
        start = False
        new = finite & (np.abs(np.nan_to_num(v, nan=np.inf)) <= k * scale)
        if new.sum() < floor:
            new = np.zeros_like(finite)
            new[np.argsort(np.abs(np.nan_to_num(v, nan=np.inf)))[:min(floor, int(finite.sum()))]] = True
        if np.array_equal(new, kept):
            break
        kept = new
        x = least_squares.solve(a[kept], y[kept]).dx
    model = a @ x
    v = y - model
    scale = _scale(v, finite, kept, a.shape[1], min_scale, k <= 0)
    out = np.flatnonzero(finite & ~kept)
    out = out[np.argsort(-np.abs(v[out]))]
    rejections = [Rejection(int(r), float(v[r]), float(scale), i + 1) for i, r in enumerate(out)]
    return RobustFit(kept, v, model, float(scale), rejections)


def _scale(v, finite, kept, n_unknowns: int, min_scale: float, start: bool) -> float:
    m0 = 0.0 if start else least_squares.unit_weight_rms(v[kept], n_unknowns)
    return max(least_squares.robust_sigma(v[finite]), m0 if np.isfinite(m0) else 0.0, min_scale)


def _l1(a: np.ndarray, y: np.ndarray, iterations: int = 50) -> np.ndarray:
    """x minimising Σ|y − A·x| (IRLS, weights 1/max(|v|, 1e-9·max|y|)), until x settles."""
    x = np.linalg.lstsq(a, y, rcond=None)[0]
    floor = 1e-9 * max(float(np.max(np.abs(y))), 1e-300)
    for _ in range(iterations):
        w = 1.0 / np.sqrt(np.maximum(np.abs(y - a @ x), floor))
        step = np.linalg.lstsq(a * w[:, None], y * w, rcond=None)[0]
        done = np.allclose(step, x, rtol=1e-10, atol=1e-12 * max(float(np.max(np.abs(y))), 1.0))
        x = step
        if done:
            break
    return x
