"""``starcal pointing fit|correct``: TPOINT-style pointing models.

``fit FILE`` takes a TPOINT ALTAZ file or a time-angle exchange document (JSON) and prints
the terms, their errors, correlations, sky RMS and the residuals before and after the fit.
``correct FILE --model M`` prints the exchange document with its readings corrected by a
stored model (a fit report, or a JSON object {term: arcsec}). ``export SESSION --tpoint``
writes a stored time-angle session as a TPOINT file (:mod:`.pointing_export`).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ..errors import InputError
from ..jsontext import syntax_problem
from ._args import number


def _csv_terms(text: str) -> list[str]:
    from ..reductions.pointing_model import check_terms

    try:
        return list(check_terms(text.split(",")))
    except InputError as exc:
        raise argparse.ArgumentTypeError(exc.problems[0].message) from None


def _indices(text: str) -> list[int]:
    try:
        out = [int(t) for t in text.split(",") if t.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"{text!r}: give point indices as in the report, e.g. 3,17") from None
    if any(i < 0 for i in out):
        raise argparse.ArgumentTypeError("point indices start at 0")
    return out


def _fixed(text: str) -> dict[str, float]:
    out: dict[str, float] = {}
    for item in text.split(","):
        if not item.strip():
            continue
        name, sep, value = item.partition("=")
        try:
            if not sep:
                raise ValueError
            out[name.strip().upper()] = float(value)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{item!r}: give TERM=arcsec, e.g. CA=0,NPAE=3.6") from None
    return out


def register(sub) -> None:
    p = sub.add_parser("pointing", help="pointing models (TPOINT terms): fit, correct readings, export")
    psub = p.add_subparsers(dest="pointing_command", required=True)
    f = psub.add_parser("fit", help="fit a TPOINT ALTAZ file or a time-angle session")
    f.add_argument("file", help="TPOINT ALTAZ file, or exchange JSON (method time_angle); '-' for stdin")
    f.add_argument("--terms", type=_csv_terms, default=None,
                   help="comma-separated terms (default IA,IE,CA,NPAE,AN,AW; also TF, TX, HECE)")
    f.add_argument("--fix", type=_fixed, default={}, metavar="TERM=V,...",
                   help="hold terms at these values (arcsec) instead of fitting them, e.g. CA=0")
    f.add_argument("--exclude", type=_indices, default=[], metavar="I,J",
                   help="leave these points out (indices of the report's residuals)")
    f.add_argument("--iterate", action="store_true",
                   help="drop the worst point beyond --clip-sigma and refit, until none is left")
    f.add_argument("--clip-sigma", type=number(0.5, 100), default=3.0,
                   help="outlier threshold in units of the unit-weight σ (default 3)")
    f.add_argument("--correlation-limit", type=number(0.5, 0.99999), default=0.95,
                   help="warn when two terms correlate beyond this (default 0.95)")
    f.add_argument("--azimuth-convention", choices=("south0_east90", "south0_west90", "north0_east90"),
                   default=None, help="TPOINT file azimuths (default: as the file states, else TPOINT's "
                   "south0_east90)")
    f.add_argument("--json", action="store_true", help="print the report as JSON")
    f.set_defaults(func=run_fit)
    c = psub.add_parser("correct", help="correct an exchange document's readings by a stored model")
    c.add_argument("file", help="exchange JSON document ('-' for stdin)")
    c.add_argument("--model", required=True, type=Path,
                   help="JSON: a `pointing fit --json` report or an object {term: arcsec}")
    c.add_argument("--json", action="store_true", help="(the output is always JSON)")
    c.set_defaults(func=run_correct)
    from .pointing_export import add_parser

    add_parser(psub)


def _read(name: str, what: str = "FILE") -> str:
    if name == "-":
        return sys.stdin.read()
    path = Path(name)
    if not path.is_file():
        raise InputError.of("eop.no_such_file", what, path=path)
    try:
        return path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise InputError.of("pointing.not_utf8", what, path=path) from None


def fit_text(text: str, args: argparse.Namespace) -> dict:
    """Fit ``text`` (JSON exchange document or TPOINT file) with the CLI's options."""
    from ..reductions import pointing_model as pm
    from ..reductions import pointing_session as ps

    terms = args.terms or [t for t in pm.BASIC_TERMS if t not in args.fix]
    common = {"iterate": args.iterate, "clip_sigma": args.clip_sigma,
              "correlation_limit": args.correlation_limit, "fixed": args.fix}
    if text.lstrip().startswith("{"):
        from ..config import get_settings
        from ..exchange import loads
        from ..reductions import ReductionContext

        doc = loads(text)
        return ps.fit_document(doc, ReductionContext(eop_dir=get_settings().eop_dir), terms,
                               excluded=args.exclude or None, **common)
    return ps.fit_tpoint_text(text, terms, excluded=args.exclude,
                              azimuth_convention=args.azimuth_convention, **common)


def as_text(rep: dict) -> str:
    src = rep["source"]
    title = src.get("caption") or f"time-angle session ({src.get('n_sightings')} sightings)"
    lines = [f"{title}: {rep['n']} of {rep['n_total']} points fitted, {len(rep['excluded'])} excluded",
             "", "  term        value″      σ″"]
    for name, value in rep["terms"].items():
        err = rep["errors"][name]
        state = "fixed" if name in rep["fixed"] else "undetermined"
        lines.append(f"  {name:<6} {value:>11.2f} {err:>8.2f}" if err is not None
                     else f"  {name:<6} {value:>11.2f}   {state}")
    psd = rep["population_sd_arcsec"]
    lines += ["", f"  sky RMS {rep['sky_rms_arcsec']:.2f}″ (before the fit "
              f"{rep['sky_rms_before_arcsec']:.1f}″)" + (f"   PSD {psd:.2f}″" if psd else "")]
    for x in rep["excluded"]:
        lines.append(f"  excluded {x['index']} ({x['label']}): {x['reason']}")
    for x in rep["outlier_candidates"]:
        lines.append(f"  outlier candidate {x['index']} ({x['label']}): "
                     f"ΔA·cosE {x['daz_cos_el_arcsec']:+.1f}″ ΔE {x['del_arcsec']:+.1f}″")
    lines += [f"  warning: {w}" for w in rep["warnings"]]
    return "\n".join(lines)


def run_fit(args: argparse.Namespace) -> int:
    from . import emit

    rep = fit_text(_read(args.file), args)
    emit(rep, args.json, as_text(rep))
    return 0


def run_correct(args: argparse.Namespace) -> int:
    from ..exchange import loads
    from ..reductions.pointing_session import correct_document
    from . import emit

    try:
        model = json.loads(_read(str(args.model), "--model"))
    except json.JSONDecodeError as exc:
        raise InputError.of("pointing.json_syntax", "--model", problem=syntax_problem(exc.msg),
                            lineno=exc.lineno, colno=exc.colno) from None
    if isinstance(model, dict) and isinstance(model.get("terms"), dict):
        model = model["terms"]
    doc = correct_document(loads(_read(args.file)), model)
    emit(doc.model_dump(mode="json", exclude_none=True), True)
    return 0
