"""``starcal personal-equation combine PRE.json POST.json --grade 2 --json`` (paper 001 eq. 3, 10).

PRE and POST are equal-altitude reports (``starcal reduce --json`` output) or the
exchange-format observation files themselves, which are reduced first.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from ..errors import InputError
from ..jsontext import syntax_problem
from ._args import number


def register(sub) -> None:
    p = sub.add_parser("personal-equation", help="personal equation: combine pre- and post-campaign")
    pe_sub = p.add_subparsers(dest="pe_command", required=True)
    c = pe_sub.add_parser("combine", help="campaign personal equation from two base-point calibrations")
    c.add_argument("pre", metavar="PRE", help="pre-campaign report or observation file (JSON)")
    c.add_argument("post", metavar="POST", help="post-campaign report or observation file (JSON)")
    c.add_argument("--grade", type=int, choices=(1, 2), default=2, help="grade of the rule set")
    c.add_argument("--rule-set", default=None, help="standard (default GB/T 17943-2000)")
    c.add_argument("--field-longitude-deg", type=number(-180, 360, "°"), action="append", default=[],
                   help="an observed field longitude to correct by eq. 10 (repeatable)")
    c.add_argument("--json", action="store_true", help="print JSON")
    c.set_defaults(func=run_combine)


def load_report(path_text: str, field: str, eop_dir=None) -> dict:
    """A report from ``path_text``; an observation file is reduced first."""
    path = Path(path_text)
    if not path.is_file():
        raise InputError.of("eop.no_such_file", field, path=path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise InputError.of("personal_equation.not_utf8", field, path=path) from None
    except json.JSONDecodeError as exc:
        raise InputError.of("personal_equation.not_json", field, path=path, problem=syntax_problem(exc.msg),
                            lineno=exc.lineno, colno=exc.colno) from None
    if isinstance(data, dict) and "sightings" in data:
        from ..reductions import ReductionContext, reduce_document

        try:
            return reduce_document(data, ReductionContext(eop_dir=eop_dir))
        except InputError as exc:
            for p in exc.problems:
                p.field = f"{field}: {p.field}" if p.field else field
            raise
    return data


def run_combine(args: argparse.Namespace) -> int:
    from ..config import get_settings
    from ..reductions.personal_equation import combine
    from ..standards import load_rule_set
    from . import emit
    from .summary import check_line

    eop_dir = get_settings().eop_dir
    rule_set = load_rule_set(args.rule_set, args.grade, field="--rule-set")
    pre = load_report(args.pre, "PRE", eop_dir)
    post = load_report(args.post, "POST", eop_dir)
    out = combine(pre, post, rule_set, args.field_longitude_deg)
    lines = [
        f"personal equation {out['personal_equation_s']:+.4f} s "
        f"(pre {out['pre']['personal_equation_s']:+.4f} s, post {out['post']['personal_equation_s']:+.4f} s, "
        f"change {out['change_s']:+.4f} s, {out['interval_days']:.0f} days apart)",
        f"rule set {rule_set.name} ({rule_set.edition}) grade {rule_set.grade}",
    ]
    lines += [check_line(c) for c in out["checks"]]
    for f in out.get("field_longitudes", []):
        lines.append(f"  field longitude {f['observed_deg']:.7f}° -> {f['corrected_deg']:.7f}°")
    lines += [f"warning: {w}" for w in out["warnings"]]
    emit(out, args.json, "\n".join(lines))
    return 0
