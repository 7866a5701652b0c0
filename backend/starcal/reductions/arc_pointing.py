"""Research mode: TPOINT pointing terms fitted to arc-length residuals (docs/design.md §1c).

The arc method (:mod:`.arc_length`) needs no exact time or site, and its residuals
r = d − K (theoretical minus measured arc, arcsec) still carry the instrument's pointing
errors at both ends of each arc. With TPOINT's convention (:mod:`.pointing_model`)
ideal = raw + Δ, the readings are raw = ideal − Δ, so K = θ(ideal − Δ) and to first order

    d − K ≈ Σ_t c_t [θ_AP fA_t(P) + θ_EP fE_t(P) + θ_AS fA_t(S) + θ_ES fE_t(S)]

(fA_t, fE_t = :func:`.pointing_model.term_offsets`, north-based ΔA, ΔE per unit coefficient;
the minus of raw = ideal − Δ and the minus of d − K cancel: the form with −f is K − d).
The partials of the great-circle arc θ between (A1, E1) and (A2, E2) are, with ψ1 the
bearing at end 1 towards end 2 (from +E towards +A) and sin θ = hypot(x1, y1),

    x1 = cos E1 sin E2 − sin E1 cos E2 cos(A2 − A1),   y1 = cos E2 sin(A2 − A1)
    ∂θ/∂E1 = −cos ψ1 = −x1 / sin θ,                      ∂θ/∂A1 = −cos E1 sin ψ1 = −cos E1 y1 / sin θ

and the same with 1 and 2 exchanged (:func:`arc_partials`). Two refinements of the rows:
a face-right reading has CA, NPAE and IE reversed (:data:`.pointing_session.FACE_RIGHT_REVERSED`;
factor −1, and 0 for a face-left + face-right mean, where they cancel), and K is taken
between refraction-free elevations, so ΔE reaches the arc multiplied by ∂E_free/∂E_read
(1 + a few 10⁻³ low down; ``*_elevation_rate``).

What the arcs cannot see. Any rigid rotation of the sky leaves every arc unchanged: IA
(rotation about the vertical) and, to first order, AN and AW (a tilted azimuth axis is a
rotation about a horizontal axis) have design columns that vanish identically. Such
columns (≤ :data:`ZERO_COLUMN_TOL` per pair), and terms in a rank-deficient combination,
are reported ``unobservable`` and left out of the fit, never given a value. IE, CA, NPAE,
TF, TX, HECE change arcs through the difference of geometry at the two ends; how well they
separate is in the formal errors, the correlations and the condition number of the
column-scaled design matrix.

The solve, formal errors and warnings are :mod:`.pointing_model`'s (:func:`~.pointing_model.solve`):
unit weights, σ² = RSS / (n − m), errors σ·sqrt(diag (AᵀA)⁻¹).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from . import pointing_model as pm
from .pointing_session import FACE_RIGHT_REVERSED

#: a design column whose RMS per pair is below this (arcsec of arc per arcsec of term) is zero
ZERO_COLUMN_TOL = 1e-9
#: a term whose arcs change by less than this fraction of its own pointing offsets (RMS ratio,
#: :func:`leverage`) is unobservable: e.g. AN, AW, which reach the arcs only through the
#: slope of refraction (~10⁻³), with formal errors hundreds of times the term
MIN_LEVERAGE = 0.01
#: warn when the column-scaled design matrix is worse conditioned than this
CONDITION_LIMIT = 100.0
#: the reasons a column vanishes, by term
ROTATION_REASONS = {
    "IA": "IA turns every direction about the vertical by the same angle: no arc between two "
          "readings changes (the arc method is blind to the azimuth zero)",
    "AN": "AN tilts the azimuth axis north–south, a rotation of the whole sky about a horizontal "
          "axis: no arc changes to first order",
    "AW": "AW tilts the azimuth axis east–west, a rotation of the whole sky about a horizontal "
          "axis: no arc changes to first order",
}
CONVENTION = (
    "ideal = raw + Δ (TPOINT terms, pointing_model.py); residuals r = d − K (theoretical minus "
    "measured arc, the arc-length report's d_minus_k_arcsec) ≈ Σ c·∇θ·Δ at both ends; rms_after "
    "is of r minus the fitted model's share, i.e. of the arcs the corrected readings would give")


def arc_partials(az1_rad, el1_rad, az2_rad, el2_rad):
    """(∂θ/∂A1, ∂θ/∂E1, ∂θ/∂A2, ∂θ/∂E2) of the great-circle arc θ, closed forms (module doc).

    Undefined at θ = 0 or π (no bearing): those pairs give NaN.
    """
    a1, e1 = np.asarray(az1_rad, dtype=float), np.asarray(el1_rad, dtype=float)
    a2, e2 = np.asarray(az2_rad, dtype=float), np.asarray(el2_rad, dtype=float)
    s1, c1, s2, c2 = np.sin(e1), np.cos(e1), np.sin(e2), np.cos(e2)
    sd, cd = np.sin(a2 - a1), np.cos(a2 - a1)
    x1, y1 = c1 * s2 - s1 * c2 * cd, c2 * sd  # bearing at end 1 towards end 2
    x2, y2 = c2 * s1 - s2 * c1 * cd, -c1 * sd  # bearing at end 2 towards end 1
    with np.errstate(invalid="ignore", divide="ignore"):
        inv = 1.0 / np.hypot(x1, y1)
        inv = np.where(np.isfinite(inv), inv, np.nan)
    return -c1 * y1 * inv, -x1 * inv, -c2 * y2 * inv, -x2 * inv


def leverage(terms: Sequence[str], design: np.ndarray, polaris_az_rad, polaris_el_rad, star_az_rad,
             star_el_rad) -> np.ndarray:
    """Per term: RMS of its design column / RMS of its own sky offsets (ΔA cos E, ΔE) at the
    pairs' ends — the fraction of the pointing error the arcs see (0 for a rotation)."""
    out = []
    for j, name in enumerate(terms):
        sky = []
        for az, el in ((polaris_az_rad, polaris_el_rad), (star_az_rad, star_el_rad)):
            fa, fe = pm.term_offsets(name, az, el)
            sky.append((fa * np.cos(el)) ** 2 + fe ** 2)
        size = np.sqrt(np.mean(np.concatenate(sky)))
        out.append(np.sqrt(np.mean(design[:, j] ** 2)) / size if size > 0 else 0.0)
    return np.array(out)


def design_matrix(terms: Sequence[str], polaris_az_rad, polaris_el_rad, star_az_rad, star_el_rad, *,
                  polaris_face=1.0, star_face=1.0, polaris_elevation_rate=1.0,
                  star_elevation_rate=1.0) -> np.ndarray:
    """(n, m) matrix: ∂(d − K)/∂c_t per pair and term (arcsec of arc per arcsec of term).

    ``*_face``: +1 face left, −1 face right, 0 both faces averaged (scales CA, NPAE, IE);
    ``*_elevation_rate``: ∂(elevation the arc uses)/∂(reading's elevation).
    """
    pa, pe = np.asarray(polaris_az_rad, float), np.asarray(polaris_el_rad, float)
    sa, se = np.asarray(star_az_rad, float), np.asarray(star_el_rad, float)
    dap, dep, das, des = arc_partials(pa, pe, sa, se)
    dep, des = dep * polaris_elevation_rate, des * star_elevation_rate
    cols = []
    for name in terms:
        fap, fep = pm.term_offsets(name, pa, pe)
        fas, fes = pm.term_offsets(name, sa, se)
        wp, ws = (polaris_face, star_face) if name in FACE_RIGHT_REVERSED else (1.0, 1.0)
        cols.append(wp * (dap * fap + dep * fep) + ws * (das * fas + des * fes))
    return np.stack(cols, axis=1) if cols else np.zeros((pa.size, 0))


@dataclass
class ArcPointingFit:
    """Terms fitted to arc residuals, with what could not be fitted and why."""

    requested: tuple[str, ...]
    terms: tuple[str, ...]  # fitted
    values_arcsec: np.ndarray
    errors_arcsec: np.ndarray
    correlation: np.ndarray
    unobservable: dict[str, str]  # term → reason
    leverage: dict[str, float]  # term → fraction of its pointing offsets the arcs see
    residual_before_arcsec: np.ndarray
    residual_after_arcsec: np.ndarray
    sigma_arcsec: float | None
    condition_number: float | None
    outlier_candidates: list[int]
    clip_sigma: float
    correlation_limit: float
    warnings: list[str] = field(default_factory=list)

    @property
    def n(self) -> int:
        return int(self.residual_before_arcsec.size)

    @property
    def model(self) -> dict[str, float]:
        """{term: arcsec} of the fitted terms: what ``options.pointing_model`` takes."""
        return {t: float(v) for t, v in zip(self.terms, self.values_arcsec, strict=True)}

    def to_dict(self) -> dict:
        """The arc-length report's ``pointing_fit`` section."""
        def num(x) -> float | None:
            return None if x is None or not np.isfinite(x) else float(x)

        rb, ra = self.residual_before_arcsec, self.residual_after_arcsec
        return {
            "terms": self.model,
            "errors": {t: num(e) for t, e in zip(self.terms, self.errors_arcsec, strict=True)},
            "correlations": {a: {b: num(self.correlation[i, j]) for j, b in enumerate(self.terms) if j != i}
                             for i, a in enumerate(self.terms)},
            "unobservable": [t for t in self.requested if t in self.unobservable],
            "unobservable_reasons": dict(self.unobservable),
            "leverage": {t: num(v) for t, v in self.leverage.items()},
            "rms_before_arcsec": float(np.sqrt(np.mean(rb ** 2))),
            "rms_after_arcsec": float(np.sqrt(np.mean(ra ** 2))),
            "mean_before_arcsec": float(np.mean(rb)),
            "mean_after_arcsec": float(np.mean(ra)),
            "sigma_arcsec": num(self.sigma_arcsec),
            "condition_number": num(self.condition_number),
            "n_pairs": self.n,
            "outlier_candidates": [{"pair": int(i), "residual_arcsec": float(ra[i])}
                                   for i in self.outlier_candidates],
            "residuals_after_arcsec": [float(v) for v in ra],
            "warnings": list(self.warnings),
            "settings": {"clip_sigma": self.clip_sigma, "correlation_limit": self.correlation_limit,
                         "condition_limit": CONDITION_LIMIT, "zero_column_tol": ZERO_COLUMN_TOL,
                         "min_leverage": MIN_LEVERAGE},
            "definitions": {t: pm.TERMS[t] for t in self.requested},
            "convention": CONVENTION,
        }


def fit_arc_terms(
    polaris_az_rad, polaris_el_rad, star_az_rad, star_el_rad, residual_arcsec,
    terms: Iterable[str] = ("IE", "CA", "NPAE"),
    *,
    polaris_face=1.0, star_face=1.0, polaris_elevation_rate=1.0, star_elevation_rate=1.0,
    clip_sigma: float = 3.0, correlation_limit: float = 0.95,
) -> ArcPointingFit:
    """Fit ``terms`` to the arc residuals ``residual_arcsec`` = d − K of n pairs (arrays, radians:
    both ends' directions as the measured arc used them). Vectorized over the pairs."""
    names = pm.check_terms(terms)
    y = np.asarray(residual_arcsec, dtype=float).ravel()
    a = design_matrix(names, polaris_az_rad, polaris_el_rad, star_az_rad, star_el_rad,
                      polaris_face=polaris_face, star_face=star_face,
                      polaris_elevation_rate=polaris_elevation_rate,
                      star_elevation_rate=star_elevation_rate)
    good = np.all(np.isfinite(a), axis=1) & np.isfinite(y)
    warnings: list[str] = []
    if not good.all():
        warnings.append(f"{int((~good).sum())} pair(s) with a zero or 180° arc (no bearing) or a "
                        "missing residual were left out of the fit")
    a_used, y_used = a[good], y[good]
    unobservable: dict[str, str] = {}
    rms_col = np.sqrt(np.mean(a_used ** 2, axis=0)) if a_used.size else np.zeros(len(names))
    ends = [np.broadcast_to(np.asarray(v, float), y.shape)[good] for v in (
        polaris_az_rad, polaris_el_rad, star_az_rad, star_el_rad)]
    lev = leverage(names, a_used, *ends) if a_used.size else np.zeros(len(names))
    faces = np.concatenate([np.ravel(polaris_face), np.ravel(star_face)])
    for j, name in enumerate(names):
        if rms_col[j] <= ZERO_COLUMN_TOL or lev[j] < MIN_LEVERAGE:
            if name in FACE_RIGHT_REVERSED and np.all(faces == 0):
                why = (f"{name} changes sign between face left and face right and cancels in every "
                       "face-combined reading")
            elif name in ROTATION_REASONS:
                why = ROTATION_REASONS[name]
            else:
                why = f"{name} hardly changes the arcs of these pairs"
            unobservable[name] = why + (f" (the arcs see {lev[j]:.1e} of its pointing offsets, "
                                        f"below {MIN_LEVERAGE:g}; design column RMS {rms_col[j]:.1e})")
    fitted = [t for t in names if t not in unobservable]
    while fitted:  # rank deficiency: drop the last-listed member of each undetermined group
        cols = [names.index(t) for t in fitted]
        _, _, _, groups, _ = pm.solve(a_used[:, cols], y_used, fitted)
        if not groups:
            break
        for g, _k in groups:
            drop = g[-1]  # groups list terms in the order given
            others = [t for t in g if t != drop]
            unobservable[drop] = (f"{drop} is linearly dependent on {', '.join(others)} in these arcs"
                                  if others else f"{drop} is undetermined by these arcs")
            fitted.remove(drop)
    for t in names:
        if t in unobservable:
            warnings.append(f"{t} is unobservable from arcs and was not fitted: {unobservable[t]}")
    m = len(fitted)
    cols = [names.index(t) for t in fitted]
    if m and good.sum() - m < 1:
        raise InputError(f"{int(good.sum())} pairs are too few for {m} observable terms "
                         f"({', '.join(fitted)}): need at least one more pair than terms",
                         "options.fit_pointing_terms")
    x = np.zeros(m)
    err = np.zeros(m)
    corr = np.eye(m)
    sigma = cond = None
    after = y.copy()
    beyond: list[int] = []
    if m:
        am = a_used[:, cols]
        x, cov_unit, _, _, rank = pm.solve(am, y_used, fitted)
        after = y - a[:, cols] @ x
        rss = float(np.sum(after[good] ** 2))
        sigma = float(np.sqrt(rss / max(int(good.sum()) - rank, 1)))
        cov = cov_unit * sigma ** 2
        err = np.sqrt(np.clip(np.diag(cov), 0, None))
        with np.errstate(invalid="ignore", divide="ignore"):
            corr = cov / np.outer(err, err)
        np.fill_diagonal(corr, 1.0)
        sv = np.linalg.svd(am / np.linalg.norm(am, axis=0), compute_uv=False)
        cond = float(sv[0] / sv[-1])
        warnings.extend(pm.correlation_warnings(fitted, corr, correlation_limit))
        if cond > CONDITION_LIMIT:
            warnings.append(f"the arcs hardly separate {', '.join(fitted)}: condition number {cond:.0f} "
                            f"of the column-scaled design (> {CONDITION_LIMIT:g}); spread the stars in "
                            "azimuth and elevation, or fit fewer terms")
        idx = np.flatnonzero(good)
        beyond = [int(i) for i in idx[np.argsort(-np.abs(after[idx]))]
                  if abs(after[i]) > clip_sigma * sigma]
    else:
        warnings.append("no observable term left to fit")
    return ArcPointingFit(
        requested=names, terms=tuple(fitted), values_arcsec=np.asarray(x, float), errors_arcsec=err,
        correlation=corr, unobservable=unobservable,
        leverage=dict(zip(names, map(float, lev), strict=True)), residual_before_arcsec=y,
        residual_after_arcsec=after, sigma_arcsec=sigma, condition_number=cond,
        outlier_candidates=beyond, clip_sigma=clip_sigma, correlation_limit=correlation_limit,
        warnings=warnings)


FACE_SIGN = {"L": 1.0, "R": -1.0, "L+R": 0.0}


def _face_sign(face: str | None) -> float:
    parts = str(face or "L").split("/")
    return float(np.mean([FACE_SIGN.get(p, 1.0) for p in parts]))


def fit_pairs(pairs: Sequence[Mapping], terms: Iterable[str], *, clip_sigma: float = 3.0,
              correlation_limit: float = 0.95) -> ArcPointingFit:
    """:func:`fit_arc_terms` on the ``pairs`` of an arc-length report (its unit-named fields
    ``polaris_azimuth_deg`` … ``star_elevation_deg``, ``d_minus_k_arcsec``, ``face``,
    ``polaris_face``). Refraction's slope is not in the report: rates are taken as 1."""
    if not pairs:
        raise InputError("no pairs to fit", "pairs")
    try:
        p_az, p_el, s_az, s_el = np.radians([
            [p["polaris_azimuth_deg"], p["polaris_elevation_deg"], p["star_azimuth_deg"],
             p["star_elevation_deg"]] for p in pairs]).T
    except KeyError as exc:
        raise InputError(f"the pairs lack {exc.args[0]}: use an arc-length report of this version",
                         "pairs") from None
    y = [p["d_minus_k_arcsec"] for p in pairs]
    return fit_arc_terms(p_az, p_el, s_az, s_el, y, terms,
                         polaris_face=np.array([_face_sign(p.get("polaris_face")) for p in pairs]),
                         star_face=np.array([_face_sign(p.get("face")) for p in pairs]),
                         clip_sigma=clip_sigma, correlation_limit=correlation_limit)
