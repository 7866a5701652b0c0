"""Robust statistical-control limits of a session against the instrument's other sessions.

Pure functions, no I/O. The centre is the median of the reference values and the scale
σ̂ = 1.4826 · MAD (the median absolute deviation, scaled to σ for normal data), so one
blunder among the reference sessions moves neither. A session is judged against the
reference *without itself* (leave-one-out); below ``min_reference`` values the verdict is
``"not_enough_history"``. Verdicts: ``"in"`` (|x − median| ≤ 2σ̂), ``"warning"`` (≤ 3σ̂),
``"out"`` (beyond 3σ̂).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

#: MAD → σ for normally distributed values (1 / Φ⁻¹(3/4))
MAD_TO_SIGMA = 1.482602218505602
#: fewest reference sessions that give a verdict
DEFAULT_MIN_REFERENCE = 8
NOT_ENOUGH = "not_enough_history"


@dataclass(frozen=True)
class RobustLimits:
    """Median and MAD-based σ̂ of ``n`` reference values, with ±2σ̂ / ±3σ̂ limits."""

    n: int
    median: float | None
    sigma: float | None
    enough: bool

    def bound(self, k: float) -> tuple[float | None, float | None]:
        if self.median is None or self.sigma is None:
            return None, None
        return self.median - k * self.sigma, self.median + k * self.sigma

    def to_dict(self) -> dict:
        lo2, hi2 = self.bound(2)
        lo3, hi3 = self.bound(3)
        return {"method": "median_mad", "n": self.n, "median": self.median, "sigma": self.sigma,
                "enough": self.enough, "lower_2sigma": lo2, "upper_2sigma": hi2,
                "lower_3sigma": lo3, "upper_3sigma": hi3}


def _finite(values: Iterable[float | None]) -> np.ndarray:
    xs = np.array([float(v) for v in values if v is not None], float)
    return xs[np.isfinite(xs)]


def robust_limits(values: Iterable[float | None], min_reference: int = DEFAULT_MIN_REFERENCE) -> RobustLimits:
    """Median and 1.4826·MAD of the finite ``values`` (None/NaN ignored)."""
    xs = _finite(values)
    if xs.size == 0:
        return RobustLimits(0, None, None, False)
    med = float(np.median(xs))
    sigma = MAD_TO_SIGMA * float(np.median(np.abs(xs - med)))
    return RobustLimits(int(xs.size), med, sigma, int(xs.size) >= min_reference)


def classify(value: float | None, limits: RobustLimits) -> str:
    """``in`` / ``warning`` / ``out`` against ``limits``; ``not_enough_history`` below the minimum.

    A zero scale (identical reference values) puts every different value out.
    """
    if value is None or not math.isfinite(value):
        return "unknown"
    if not limits.enough or limits.median is None or limits.sigma is None:
        return NOT_ENOUGH
    dev = abs(value - limits.median)
    if dev > 3 * limits.sigma:
        return "out"
    if dev > 2 * limits.sigma:
        return "warning"
    return "in"


def z_score(value: float | None, limits: RobustLimits) -> float | None:
    """(value − median) / σ̂, None without a scale."""
    if value is None or not limits.sigma or limits.median is None:
        return None
    return (value - limits.median) / limits.sigma


def leave_one_out(values: Sequence[float], in_reference: Sequence[bool],
                  min_reference: int = DEFAULT_MIN_REFERENCE) -> list[RobustLimits]:
    """Limits for each value from the reference values other than itself.

    ``in_reference[i]`` says whether value i belongs to the reference (e.g. an approved
    session); a value outside it is judged against the whole reference.
    """
    if len(values) != len(in_reference):
        raise ValueError("values and in_reference differ in length")
    ref_idx = [i for i, (v, r) in enumerate(zip(values, in_reference, strict=True))
               if r and v is not None and math.isfinite(v)]
    ref = np.array([values[i] for i in ref_idx], float)
    whole = robust_limits(ref, min_reference)
    out: list[RobustLimits] = [whole] * len(values)
    n = ref.size
    if n == 0:
        return out
    order = np.argsort(ref, kind="stable")
    srt = ref[order]
    if n == 1:
        for i in ref_idx:
            out[i] = RobustLimits(0, None, None, False)
        return out
    m = n - 1
    enough = m >= min_reference
    cols = np.arange(m)
    for start in range(0, n, 256):  # the (chunk × n−1) matrices of "all but one", sorted rows
        ks = np.arange(start, min(n, start + 256))
        take = cols[None, :] + (cols[None, :] >= ks[:, None])
        rows = srt[take]
        med = 0.5 * (rows[:, (m - 1) // 2] + rows[:, m // 2])
        sig = MAD_TO_SIGMA * np.median(np.abs(rows - med[:, None]), axis=1)
        for k, md, sg in zip(ks, med, sig, strict=True):
            out[ref_idx[order[k]]] = RobustLimits(m, float(md), float(sg), enough)
    return out
