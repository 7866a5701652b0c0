"""TPOINT-style alt-az pointing model: terms, least-squares fit, diagnostics, correction.

Terms and signs are Wallace's (TPOINT manual, "The pointing terms"; docs/design.md §1c), written in
TPOINT's azimuth convention A' = 180° − A (south = 0, east = 90°; ΔA' > 0 moves the
telescope to the left as seen from the telescope) so that coefficients are the numbers
TPOINT prints:

    IA    ΔA' = −IA                       azimuth index (encoder zero point)
    IE    ΔE  = +IE                       elevation index
    CA    ΔA' = −CA sec E                 collimation: pointing axis not ⟂ elevation axis
    NPAE  ΔA' = −NPAE tan E               azimuth / elevation axes non-perpendicular
    AN    ΔA' = −AN sin A' tan E,  ΔE = −AN cos A'    azimuth axis tilted north–south
    AW    ΔA' = −AW cos A' tan E,  ΔE = +AW sin A'    azimuth axis tilted east–west
    TF    ΔE  = −TF cos E                 tube flexure (Hooke's law)
    TX    ΔE  = −TX cot E                 tube flexure (tan Z law)
    HECE  ΔE  = +HECE cos E               harmonic: elevation, cosine of E

Δ is the **correction of a raw reading**: ``ideal = raw + Δ`` (the telescope position
corrected by the model is where it really points; TPOINT's "corrected minus uncorrected
telescope position"). This is pytelpoint's (MMT) sense too, and it reproduces the TPOINT
coefficients MMT quotes for tests/data/pytelpoint/k_and_e.dat (IA = +1209.26″,
IE = −2.99″, …, pytelpoint notebooks/dev.ipynb) to 0.004″. Δ is evaluated at the ideal
place; :func:`correct_readings` inverts ``ideal = raw + Δ(ideal)`` exactly.

The fit is linear least squares on the sky: per point the two equations for ΔA·cos E and
ΔE (arcsec), unit weights. Outside this module azimuths follow StarCal's convention (north
through east), residuals too: ``daz_cos_el_arcsec`` is (reading − ideal azimuth, north-based)
× cos E and ``del_arcsec`` reading − ideal elevation — the readings as entered before the fit,
the readings corrected by the model after it (the time-angle report's sign). Sky RMS and
population SD are TPOINT's (pytelpoint.stats): RMS = sqrt(mean(ΔS² + ΔE²)),
PSD = RMS·sqrt(n / (n − m)).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..astro.spherical import ARCSEC_PER_RAD, wrap_pi
from ..errors import InputError

TERMS: dict[str, str] = {
    "IA": "ΔA = −IA (azimuth index error)",
    "IE": "ΔE = +IE (elevation index error)",
    "CA": "ΔA = −CA sec E (collimation: pointing axis not perpendicular to the elevation axis)",
    "NPAE": "ΔA = −NPAE tan E (azimuth and elevation axes not perpendicular)",
    "AN": "ΔA = −AN sin A tan E, ΔE = −AN cos A (azimuth axis tilted north–south)",
    "AW": "ΔA = −AW cos A tan E, ΔE = +AW sin A (azimuth axis tilted east–west)",
    "TF": "ΔE = −TF cos E (tube flexure)",
    "TX": "ΔE = −TX cot E (tube flexure, tan Z law)",
    "HECE": "ΔE = +HECE cos E (harmonic, elevation, cos E)",
}
BASIC_TERMS: tuple[str, ...] = ("IA", "IE", "CA", "NPAE", "AN", "AW")
#: pairs of terms with the same function: fitting both is singular by construction
IDENTICAL = {frozenset(("TF", "HECE")): "TF and HECE are the same function of elevation (ΔE ∝ cos E, "
             "opposite signs): fit one of them"}
CONVENTION = {
    "terms": "TPOINT (Wallace): ideal = raw + Δ (Δ corrects the reading), azimuth A in TPOINT's "
             "south = 0°, east = 90° convention in the formulas; arcsec",
    "residuals": "reading − ideal on the sky (before the fit: as entered; after: corrected by the "
                 "model): daz_cos_el_arcsec = ΔA·cos E with azimuth north through east, del_arcsec = "
                 "ΔE; azimuth_deg / elevation_deg are the ideal (observed) place",
}


def check_terms(terms: Iterable[str]) -> tuple[str, ...]:
    """Upper-cased, de-duplicated, validated term names (InputError on ``terms``)."""
    names: list[str] = []
    for t in terms:
        name = str(t).strip().upper()
        if not name:
            continue
        if name not in TERMS:
            raise InputError(f"unknown term {t!r}; StarCal fits {', '.join(TERMS)}", "terms")
        if name not in names:
            names.append(name)
    if not names:
        raise InputError(f"no terms to fit; choose among {', '.join(TERMS)}", "terms")
    for pair, why in IDENTICAL.items():
        if pair <= set(names):
            raise InputError(why, "terms")
    return tuple(names)


def term_offsets(name: str, azimuth_rad, elevation_rad) -> tuple[np.ndarray, np.ndarray]:
    """(ΔA, ΔE) = ideal − raw of one term with unit coefficient; azimuth and ΔA north-based.

    The formulas are TPOINT's in A' = π − A; ΔA = −ΔA' because A' turns the other way.
    """
    a_tp = np.pi - np.asarray(azimuth_rad, dtype=float)
    e = np.asarray(elevation_rad, dtype=float)
    zero = np.zeros(np.broadcast(a_tp, e).shape)
    if name == "IA":
        da_tp, de = zero - 1.0, zero
    elif name == "IE":
        da_tp, de = zero, zero + 1.0
    elif name == "CA":
        da_tp, de = -1.0 / np.cos(e) + zero, zero
    elif name == "NPAE":
        da_tp, de = -np.tan(e) + zero, zero
    elif name == "AN":
        da_tp, de = -np.sin(a_tp) * np.tan(e), -np.cos(a_tp) + zero
    elif name == "AW":
        da_tp, de = -np.cos(a_tp) * np.tan(e), np.sin(a_tp) + zero
    elif name == "TF":
        da_tp, de = zero, -np.cos(e) + zero
    elif name == "TX":
        da_tp, de = zero, -1.0 / np.tan(e) + zero
    elif name == "HECE":
        da_tp, de = zero, np.cos(e) + zero
    else:
        raise InputError(f"unknown term {name!r}; StarCal fits {', '.join(TERMS)}", "terms")
    return -da_tp, de


def design_matrix(terms: Sequence[str], azimuth_rad, elevation_rad) -> np.ndarray:
    """(2N, m) matrix of the residuals raw − ideal = −Δ per unit coefficient: rows 0..N−1 the
    sky azimuth equations (ΔA·cos E), rows N..2N−1 the elevation equations."""
    e = np.asarray(elevation_rad, dtype=float)
    cols = []
    for name in terms:
        da, de = term_offsets(name, azimuth_rad, e)
        cols.append(-np.concatenate([da * np.cos(e), de]))
    return np.stack(cols, axis=1)


def model_offsets_rad(terms: Mapping[str, float], azimuth_rad, elevation_rad):
    """(ΔA, ΔE) in radians, ideal − raw, of ``terms`` {name: arcsec} at the ideal place."""
    az = np.asarray(azimuth_rad, dtype=float)
    el = np.asarray(elevation_rad, dtype=float)
    da = np.zeros(np.broadcast(az, el).shape)
    de = np.zeros_like(da)
    for name, value in terms.items():
        fa, fe = term_offsets(str(name).upper(), az, el)
        da = da + fa * (float(value) / ARCSEC_PER_RAD)
        de = de + fe * (float(value) / ARCSEC_PER_RAD)
    return da, de


def predict_raw(azimuth_rad, elevation_rad, terms: Mapping[str, float]):
    """Where a mount with ``terms`` reads when pointing at the ideal place (az, el): ideal − Δ."""
    da, de = model_offsets_rad(terms, azimuth_rad, elevation_rad)
    return np.mod(np.asarray(azimuth_rad) - da, 2 * np.pi), np.asarray(elevation_rad) - de


def correct_readings(azimuth_rad, elevation_rad, terms: Mapping[str, float], iterations: int = 4):
    """Readings corrected by a stored model: the ideal place x with x = raw + Δ(x).

    Arrays in (radians, azimuth north through east) → corrected arrays out. Solved by
    fixed-point iteration x ← raw + Δ(x); Δ varies by ~|Δ|·tan E per radian, so each step
    shrinks the error by ~1e-3 for arcminute-sized models: four steps reach rounding.
    """
    if terms:
        check_terms(terms.keys())
    raw_az = np.asarray(azimuth_rad, dtype=float)
    raw_el = np.asarray(elevation_rad, dtype=float)
    az, el = raw_az.copy(), raw_el.copy()
    for _ in range(max(1, iterations)):
        da, de = model_offsets_rad(terms, az, el)
        az, el = raw_az + da, raw_el + de
    return np.mod(az, 2 * np.pi), el


@dataclass
class PointingData:
    """Pairs of ideal (observed place) and raw (encoder) Az/El, radians, azimuth north-based."""

    observed_azimuth_rad: np.ndarray
    observed_elevation_rad: np.ndarray
    raw_azimuth_rad: np.ndarray
    raw_elevation_rad: np.ndarray
    labels: list[str] = field(default_factory=list)  # default: "point i"

    def __post_init__(self) -> None:
        arrs = [np.atleast_1d(np.asarray(a, dtype=float)) for a in (
            self.observed_azimuth_rad, self.observed_elevation_rad, self.raw_azimuth_rad,
            self.raw_elevation_rad)]
        if len({a.shape for a in arrs}) != 1 or arrs[0].ndim != 1:
            raise InputError("observed and raw azimuth/elevation arrays must have one equal length",
                             "points")
        (self.observed_azimuth_rad, self.observed_elevation_rad, self.raw_azimuth_rad,
         self.raw_elevation_rad) = arrs
        if not self.labels:
            self.labels = [f"point {i}" for i in range(arrs[0].size)]

    @property
    def n(self) -> int:
        return int(self.observed_azimuth_rad.size)

    def residuals_arcsec(self) -> tuple[np.ndarray, np.ndarray]:
        """Raw − ideal on the sky: (ΔA·cos E, ΔE), arcsec, before any model."""
        da = wrap_pi(self.raw_azimuth_rad - self.observed_azimuth_rad)
        return (da * np.cos(self.observed_elevation_rad) * ARCSEC_PER_RAD,
                (self.raw_elevation_rad - self.observed_elevation_rad) * ARCSEC_PER_RAD)


@dataclass
class Exclusion:
    index: int
    reason: str


@dataclass
class PointingFit:
    """A fitted model with TPOINT's diagnostics."""

    terms: tuple[str, ...]
    values_arcsec: np.ndarray
    errors_arcsec: np.ndarray  # NaN for terms the data cannot determine
    correlation: np.ndarray  # NaN rows/columns for undetermined terms
    sky_rms_arcsec: float
    population_sd_arcsec: float
    sigma_arcsec: float  # unit-weight SD per coordinate, sqrt(RSS / (2n − m))
    used: np.ndarray  # indices of the points in the fit
    excluded: list[Exclusion]
    outlier_candidates: list[int]
    residual_s_arcsec: np.ndarray  # after the fit, all points (excluded ones too)
    residual_e_arcsec: np.ndarray
    before_s_arcsec: np.ndarray
    before_e_arcsec: np.ndarray
    data: PointingData
    clip_sigma: float
    correlation_limit: float
    undetermined: list[list[str]] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    fixed: dict[str, float] = field(default_factory=dict)

    @property
    def model(self) -> dict[str, float]:
        """The whole model, fitted and fixed terms: what :func:`correct_readings` takes."""
        return {**{t: float(v) for t, v in zip(self.terms, self.values_arcsec, strict=True)}, **self.fixed}

    @property
    def n(self) -> int:
        return int(self.used.size)

    def _point(self, i: int, s: float, e: float) -> dict:
        d = self.data
        return {
            "index": int(i),
            "label": d.labels[i],
            "azimuth_deg": float(np.degrees(d.observed_azimuth_rad[i]) % 360.0),
            "elevation_deg": float(np.degrees(d.observed_elevation_rad[i])),
            "daz_cos_el_arcsec": float(s),
            "del_arcsec": float(e),
        }

    def to_dict(self) -> dict:
        """The JSON report (``starcal pointing fit --json``, the API, the review page)."""
        def num(x: float) -> float | None:
            return None if not np.isfinite(x) else float(x)

        used = [int(i) for i in self.used]
        before_rms = float(np.sqrt(np.mean(self.before_s_arcsec[self.used] ** 2
                                           + self.before_e_arcsec[self.used] ** 2)))
        return {
            "terms": self.model,
            "errors": {**{t: num(e) for t, e in zip(self.terms, self.errors_arcsec, strict=True)},
                       **{t: None for t in self.fixed}},
            "fixed": sorted(self.fixed),
            "correlations": {
                a: {b: num(self.correlation[i, j]) for j, b in enumerate(self.terms) if j != i}
                for i, a in enumerate(self.terms)
            },
            "sky_rms_arcsec": self.sky_rms_arcsec,
            "sky_rms_before_arcsec": before_rms,
            "population_sd_arcsec": num(self.population_sd_arcsec),
            "sigma_arcsec": num(self.sigma_arcsec),
            "n": self.n,
            "n_total": self.data.n,
            "excluded": [{**self._point(x.index, self.residual_s_arcsec[x.index],
                                        self.residual_e_arcsec[x.index]), "reason": x.reason}
                         for x in self.excluded],
            "outlier_candidates": [self._point(i, self.residual_s_arcsec[i], self.residual_e_arcsec[i])
                                   for i in self.outlier_candidates],
            "residuals": [self._point(i, self.residual_s_arcsec[i], self.residual_e_arcsec[i])
                          for i in used],
            "residuals_before": [self._point(i, self.before_s_arcsec[i], self.before_e_arcsec[i])
                                 for i in used],
            "undetermined": [list(g) for g in self.undetermined],
            "warnings": list(self.warnings),
            "settings": {"clip_sigma": self.clip_sigma, "correlation_limit": self.correlation_limit},
            "definitions": {t: TERMS[t] for t in (*self.terms, *self.fixed)},
            "conventions": dict(CONVENTION),
        }


def solve(a: np.ndarray, y: np.ndarray, terms: Sequence[str]):
    """Least squares by SVD of the column-scaled matrix; rank-deficient directions reported.

    Returns (x, unit covariance (AᵀA)⁻¹ on the determined directions, per-term flag "in an
    undetermined direction", groups [(names, n_directions)], rank). Shared with
    :mod:`.arc_pointing`.
    """
    scale = np.linalg.norm(a, axis=0)
    scale[scale == 0] = 1.0
    u, s, vt = np.linalg.svd(a / scale, full_matrices=False)
    tol = s.max() * max(a.shape) * 1e-12 if s.size else 0.0
    keep = s > max(tol, s.max() * 1e-9)
    x = (vt[keep].T @ ((u[:, keep].T @ y) / s[keep])) / scale
    cov_unit = (vt[keep].T / s[keep] ** 2) @ vt[keep] / np.outer(scale, scale)
    # terms sharing an undetermined direction, merged into groups: [(names, n_directions)]
    merged: list[tuple[set[int], int]] = []
    bad = np.zeros(len(terms), dtype=bool)
    for v in vt[~keep]:
        members = set(np.flatnonzero(np.abs(v) > 1e-6).tolist())
        bad[list(members)] = True
        overlap = [g for g in merged if g[0] & members]
        merged = [g for g in merged if not g[0] & members]
        merged.append((members.union(*(g[0] for g in overlap)), 1 + sum(g[1] for g in overlap)))
    groups = [([terms[i] for i in sorted(g)], k) for g, k in merged]
    return x, cov_unit, bad, groups, int(keep.sum())


def undetermined_warnings(groups) -> list[str]:
    """One warning per group of terms sharing undetermined directions (from :func:`solve`)."""
    return [f"{', '.join(g)} cannot be told apart with these points ({k} combination"
            f"{'s' if k > 1 else ''} of them undetermined: their effects are linearly "
            "dependent here, e.g. all points at one elevation); their values are not "
            "determined: add points spread in elevation and azimuth, or fit fewer terms"
            for g, k in groups]


def correlation_warnings(names: Sequence[str], corr: np.ndarray, limit: float) -> list[str]:
    """A warning for each pair of terms correlated beyond ``limit`` (absolute value)."""
    out: list[str] = []
    for i in range(len(names)):
        for j in range(i + 1, len(names)):
            r = corr[i, j]
            if np.isfinite(r) and abs(r) > limit:
                out.append(f"{names[i]} and {names[j]} are {r:+.3f} correlated: the data hardly tell "
                           "them apart; spread the points in elevation and azimuth, or fix one of them")
    return out


def _fit_once(data: PointingData, terms: tuple[str, ...], used: np.ndarray, fixed: Mapping[str, float]):
    s_all, e_all = data.residuals_arcsec()
    if fixed:  # the fixed terms' share of the residuals is known: fit what is left
        names = tuple(fixed)
        known = design_matrix(names, data.observed_azimuth_rad, data.observed_elevation_rad) @ np.array(
            [fixed[k] for k in names])
        s_all, e_all = s_all - known[:data.n], e_all - known[data.n:]
    a = design_matrix(terms, data.observed_azimuth_rad[used], data.observed_elevation_rad[used])
    y = np.concatenate([s_all[used], e_all[used]])
    x, cov_unit, bad, groups, rank = solve(a, y, terms)
    a_all = design_matrix(terms, data.observed_azimuth_rad, data.observed_elevation_rad)
    pred = a_all @ x
    n_all = data.n
    rs, re = s_all - pred[:n_all], e_all - pred[n_all:]
    return x, cov_unit, bad, groups, rank, rs, re


def fit(
    data: PointingData,
    terms: Iterable[str] = BASIC_TERMS,
    *,
    excluded: Iterable[int] | Mapping[int, str] = (),
    iterate: bool = False,
    clip_sigma: float = 3.0,
    correlation_limit: float = 0.95,
    max_excluded_fraction: float = 0.2,
    fixed: Mapping[str, float] | None = None,
) -> PointingFit:
    """Fit ``terms`` to the readings (ideal = raw + Δ); TPOINT's statistics, correlations, outliers.

    ``excluded``: points left out by the user (indices, or {index: reason}); they stay out.
    ``iterate``: then drop the worst point beyond ``clip_sigma`` × σ (σ the unit-weight SD
    per coordinate), refit, and repeat until none is left or ``max_excluded_fraction``
    of the points is out. Outlier candidates are the used points beyond ``clip_sigma`` × σ.
    ``fixed`` {term: arcsec}: terms held at a value (TPOINT's FIX), e.g. to part IA, CA, NPAE.
    """
    names = check_terms(terms)
    held: dict[str, float] = {}
    for given, v in (fixed or {}).items():
        (key,) = check_terms([given])
        if key in names:
            raise InputError(f"{key} is both fitted and fixed: list it in one place only", f"fixed.{given}")
        if isinstance(v, bool) or not isinstance(v, int | float) or not np.isfinite(v):
            raise InputError("a fixed term needs a finite value in arcseconds", f"fixed.{given}")
        held[key] = float(v)
    if held:
        check_terms([*names, *held])  # TF with HECE is singular even when one of them is fixed
    m = len(names)
    if not clip_sigma > 0:
        raise InputError("clip_sigma must be positive (e.g. 3)", "clip_sigma")
    if not 0 < correlation_limit < 1:
        raise InputError("correlation_limit must be between 0 and 1 (e.g. 0.95)", "correlation_limit")
    reasons: dict[int, str] = {}
    items = excluded.items() if isinstance(excluded, Mapping) else ((i, "excluded by the user")
                                                                    for i in excluded)
    for i, why in items:
        k = int(i)
        if not 0 <= k < data.n:
            raise InputError(f"point {k} does not exist: there are {data.n} points (0..{data.n - 1})",
                             "excluded")
        reasons[k] = str(why)
    exclusions = [Exclusion(k, r) for k, r in sorted(reasons.items())]
    mask = np.ones(data.n, dtype=bool)
    mask[list(reasons)] = False
    max_out = int(np.floor(max_excluded_fraction * data.n))
    while True:
        used = np.flatnonzero(mask)
        dof = 2 * used.size - m
        if dof < 1:
            raise InputError(
                f"{used.size} points give {2 * used.size} equations: too few for {m} terms; "
                "need at least one more equation than terms (restore points or fit fewer terms)",
                "points")
        x, cov_unit, bad, groups, rank, rs, re = _fit_once(data, names, used, held)
        rss = float(np.sum(rs[used] ** 2 + re[used] ** 2))
        sigma = float(np.sqrt(rss / max(2 * used.size - rank, 1)))
        worst = np.maximum(np.abs(rs), np.abs(re))
        beyond = [int(i) for i in used[np.argsort(-worst[used])] if worst[i] > clip_sigma * sigma]
        n_auto = len(exclusions) - len(reasons)
        if not (iterate and beyond and n_auto < max_out):
            break
        k = beyond[0]
        mask[k] = False
        exclusions.append(Exclusion(k, f"outlier: {worst[k] / sigma:.1f}σ (σ = {sigma:.2f}″) "
                                       f"when {used.size} points were fitted"))
    cov = cov_unit * sigma ** 2
    err = np.sqrt(np.clip(np.diag(cov), 0, None))
    err[bad] = np.nan
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(err, err)
    corr[bad, :] = np.nan
    corr[:, bad] = np.nan
    np.fill_diagonal(corr, 1.0)
    n = used.size
    sky_rms = float(np.sqrt(np.mean(rs[used] ** 2 + re[used] ** 2)))
    psd = float(sky_rms * np.sqrt(n / (n - m))) if n > m else float("nan")
    warnings = undetermined_warnings(groups) + correlation_warnings(names, corr, correlation_limit)
    if iterate and beyond and len(exclusions) - len(reasons) >= max_out:
        warnings.append(f"iterative exclusion stopped after {max_out} points "
                        f"({max_excluded_fraction:.0%} of the run); {len(beyond)} more beyond "
                        f"{clip_sigma:g}σ remain: look for a missing term or a bad run")
    return PointingFit(
        terms=names, values_arcsec=x, errors_arcsec=err, correlation=corr, sky_rms_arcsec=sky_rms,
        population_sd_arcsec=psd, sigma_arcsec=sigma, used=used, excluded=exclusions,
        outlier_candidates=beyond, residual_s_arcsec=rs, residual_e_arcsec=re,
        before_s_arcsec=data.residuals_arcsec()[0], before_e_arcsec=data.residuals_arcsec()[1],
        data=data, clip_sigma=clip_sigma, correlation_limit=correlation_limit,
        undetermined=[g for g, _ in groups], warnings=warnings, fixed=held,
    )


def refit(previous: PointingFit, terms: Iterable[str] | None = None, *, exclude: Iterable[int] = (),
          restore: Iterable[int] = (), iterate: bool = False) -> PointingFit:
    """Fit again keeping every earlier exclusion except those in ``restore``."""
    kept = {x.index: x.reason for x in previous.excluded}
    for i in restore:
        if int(i) not in kept:
            raise InputError(f"point {int(i)} is not excluded: nothing to restore", "restore")
        kept.pop(int(i))
    for i in exclude:
        kept.setdefault(int(i), "excluded by the user")
    return fit(previous.data, previous.terms if terms is None else terms, excluded=kept, iterate=iterate,
               clip_sigma=previous.clip_sigma, correlation_limit=previous.correlation_limit,
               fixed=previous.fixed)
