"""Requirements of the surveying standards as data (docs/design.md §1f) and the checker that applies them.

A rule set is one JSON file per standard and grade under ``rulesets/``; reductions never
hard-code a threshold, they hand measured values to :meth:`RuleSet.evaluate` and put the
resulting checks (``rule, value, limit, unit, passed``) into their report.
"""

from .checker import DEFAULT_RULE_SET, Rule, RuleSet, difference_limit, list_rule_sets, load_rule_set

__all__ = ["DEFAULT_RULE_SET", "Rule", "RuleSet", "difference_limit", "list_rule_sets", "load_rule_set"]
