"""The rule sets shipped with the standards package (:mod:`starcal.standards`), for the
instrument register's ``pe_rule_set`` and ``pe_grade``."""

from __future__ import annotations

from ..schemas import RuleSetOut
from ..standards import list_rule_sets, load_rule_set


def rule_sets() -> list[RuleSetOut]:
    """Every rule set: name, edition, grade and title, in the standards package's order."""
    return [RuleSetOut(**r, title=load_rule_set(r["name"], r["grade"]).title) for r in list_rule_sets()]
