"""Options of the equal-altitude reduction: parsed and checked, every bad one named."""

from __future__ import annotations

from dataclasses import dataclass

from ...errors import InputError, Problem
from ...exchange import Document
from ...standards import RuleSet, load_rule_set
from .. import low_elevation

OPTIONS = {
    "grade": "grade of the rule set: 1 or 2 (default 2)",
    "rule_set": "standard whose rules are checked (default GB/T 17943-2000)",
    "relaxed_m0": "apply the relaxed unit-weight RMS limit (3.0\") of the standard",
    "refraction_scale": "also solve for a refraction scale factor",
    "reject_sigma": "reject sightings with |v| > reject_sigma·m0', iterated, and stars whose median |v| "
                    "exceeds it at the others' solution (default 3; 0 = no rejection)",
    "keep_failed_groups": "keep groups that fail a precision rule in the point mean",
    "observer": "who observed (kept for the campaign check)",
    "instrument": "instrument used (kept for the campaign check)",
    "max_group_span_h": "longest span of one group accepted as input (default 12 h)",
    "reject_stars": "robust start: reject a star whose sightings disagree with the solution of the "
                    "other stars (a wrong star), before the sighting rule (default true)",
    "skip_bad_sightings": "leave out sightings with bad fields and list them (CLI --skip-bad; "
                          "reductions.skipping)",
    **low_elevation.OPTIONS,
}


@dataclass
class Options:
    grade: int
    rule_set: RuleSet
    relaxed_m0: bool
    refraction_scale: bool
    reject_sigma: float
    keep_failed_groups: bool
    observer: str | None
    instrument: str | None
    max_group_span_h: float
    reject_stars: bool


def parse_options(doc: Document) -> Options:
    """The options of ``doc`` (unknown or bad ones raise :class:`InputError`, all at once)."""
    opts = doc.options or {}
    problems = [
        Problem(f"options.{k}", f"unknown option; known: {', '.join(sorted(OPTIONS))}")
        for k in opts if k not in OPTIONS
    ]

    def flag(name: str, default: bool = False) -> bool:
        v = opts.get(name, default)
        if not isinstance(v, bool):
            problems.append(Problem(f"options.{name}", "must be true or false"))
            return default
        return v

    def number(name: str, default: float, lo: float, hi: float) -> float:
        v = opts.get(name, default)
        if isinstance(v, bool) or not isinstance(v, int | float) or not (lo <= v <= hi):
            problems.append(Problem(f"options.{name}", f"must be a number from {lo:g} to {hi:g}"))
            return default
        return float(v)

    def text(name: str) -> str | None:
        v = opts.get(name)
        if v is not None and not isinstance(v, str):
            problems.append(Problem(f"options.{name}", "must be a text"))
            return None
        return v

    flag("skip_bad_sightings")  # validated here, applied by reductions.skipping
    reject = number("reject_sigma", 3.0, 0.0, 100.0)
    if 0 < reject < 2.0:
        problems.append(Problem("options.reject_sigma", "use 0 (no rejection) or at least 2"))
    relaxed_m0, refraction_scale = flag("relaxed_m0"), flag("refraction_scale")
    keep_failed_groups = flag("keep_failed_groups")
    observer, instrument = text("observer"), text("instrument")
    max_group_span_h = number("max_group_span_h", 12.0, 0.1, 48.0)
    reject_stars = flag("reject_stars", True)
    grade = opts.get("grade", 2)
    if grade not in (1, 2, "1", "2"):
        problems.append(Problem("options.grade", "must be 1 or 2"))
        grade = 2
    rule_set_name = opts.get("rule_set")
    if problems:
        raise InputError.collect(problems)
    rs = load_rule_set(rule_set_name, grade)
    return Options(grade=int(grade), rule_set=rs, relaxed_m0=relaxed_m0, refraction_scale=refraction_scale,
                   reject_sigma=reject, keep_failed_groups=keep_failed_groups, observer=observer,
                   instrument=instrument, max_group_span_h=max_group_span_h, reject_stars=reject_stars)


