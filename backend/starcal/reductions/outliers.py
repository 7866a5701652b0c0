"""Iterated robust rejection against a linear residual model (the equal-altitude rule, general).

Given values y (n) and a design matrix A (n × u), solve y ≈ A·x on the kept rows, take the
residuals v = y − A·x of *every* row and their robust scale
s = max(1.4826·median|v − median v|, ``min_scale``) (:func:`.least_squares.robust_sigma`),
and reject the kept row with the largest |v| while |v| > k·s; repeat. The scale is taken over
all rows, rejected ones included, as in :mod:`.equal_altitude`: on clean data it equals the
standard deviation, a few blunders can neither inflate it (and hide) nor, once rejected,
shrink it and start a cascade. A rejection is refused when fewer than ``min_kept`` rows (and
no more than u + 1) would remain.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import least_squares


@dataclass
class Rejection:
    row: int
    residual: float  # v of the row when it was rejected
    scale: float  # s at that moment
    order: int  # 1, 2, … in the order rejected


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
    kept = np.isfinite(y)
    rejections: list[Rejection] = []
    while True:
        x = least_squares.solve(a[kept], y[kept]).dx if kept.any() else np.zeros(a.shape[1])
        model = a @ x
        v = y - model
        scale = max(least_squares.robust_sigma(v[np.isfinite(v)]), min_scale)
        if k <= 0:
            break
        cand = np.where(kept, np.abs(v), -1.0)
        worst = int(np.argmax(cand))
        if cand[worst] <= k * scale or kept.sum() - 1 < max(min_kept, a.shape[1] + 2):
            break
        rejections.append(Rejection(worst, float(v[worst]), float(scale), len(rejections) + 1))
        kept[worst] = False
    return RobustFit(kept, v, model, float(scale), rejections)
