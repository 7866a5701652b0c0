"""Load rule sets (``rulesets/*.json``) and evaluate measured values into checks.

A check is ``{rule, value, limit, unit, passed}`` plus the rule's text, scope and, where
it applies, the group it is about. ``op`` is ``>=``, ``<=`` or ``==``; a limit may be a
number, ``{"same_as": key}`` (compare with another measured value) or
``{"formula": "difference_limit", "k", "m_group"}`` (paper 001 eq. 6-8, evaluated with the
number of groups n). A rule with ``relaxed_limit`` uses it only when asked (``relaxed``),
and the check says so.
"""

from __future__ import annotations

import json
import math
import numbers
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources
from typing import Any

import numpy as np

from ..errors import InputError

DEFAULT_RULE_SET = "GB/T 17943-2000"
_OPS = (">=", "<=", "==")


def difference_limit(n: int, m_group: float, k: float) -> float:
    """Limit of the difference between a group result and the mean of n groups.

    k · sqrt((n + 1) / n) · m_group (paper 001 eq. 6-8: n = 7, m_group = 0.04 s gives
    0.086 s for k = 2 and 0.128 s for k = 3).
    """
    if n < 1:
        raise ValueError("n must be at least 1")
    return k * math.sqrt((n + 1) / n) * m_group


@dataclass(frozen=True)
class Rule:
    id: str
    scope: str  # group | point | point_group | campaign
    quantity: str
    op: str
    limit: Any
    unit: str
    text: str
    relaxed_limit: float | None = None
    discard_group: bool = False

    def limit_value(self, values: dict, params: dict, relaxed: bool, n: int | None) -> Any:
        lim = self.limit
        if isinstance(lim, dict) and "same_as" in lim:
            return values.get(lim["same_as"])
        if isinstance(lim, dict) and lim.get("formula") == "difference_limit":
            if n is None:
                raise ValueError(f"rule {self.id} needs the number of groups n")
            return difference_limit(n, float(params[lim["m_group"]]), float(lim["k"]))
        if relaxed and self.relaxed_limit is not None:
            return self.relaxed_limit
        return lim

    def check(self, value: Any, limit: Any) -> bool:
        if self.op == ">=":
            return bool(value >= limit)
        if self.op == "<=":
            return bool(value <= limit)
        return value == limit


@dataclass(frozen=True)
class RuleSet:
    name: str
    edition: str
    grade: int
    title: str
    source: str
    rules: tuple[Rule, ...]
    params: dict = field(default_factory=dict)
    notes: tuple[str, ...] = ()

    def describe(self, relaxed_m0: bool = False) -> dict:
        """The ``rule_set`` block of a report."""
        out = {
            "name": self.name,
            "edition": self.edition,
            "grade": self.grade,
            "title": self.title,
            "source": self.source,
            "notes": list(self.notes),
            "relaxed_m0": bool(relaxed_m0),
        }
        if relaxed_m0:
            relaxed = [r for r in self.rules if r.relaxed_limit is not None]
            out["relaxed"] = [
                f"{r.id}: limit {r.relaxed_limit:g} {r.unit} instead of {r.limit:g} {r.unit}, "
                "as asked (option relaxed_m0)" for r in relaxed
            ]
        return out

    def rules_for(self, scope: str) -> list[Rule]:
        return [r for r in self.rules if r.scope == scope]

    def rule(self, rule_id: str) -> Rule:
        for r in self.rules:
            if r.id == rule_id:
                return r
        raise KeyError(rule_id)

    def evaluate(
        self,
        scope: str,
        values: dict[str, Any],
        *,
        relaxed: bool = False,
        n: int | None = None,
        group: str | None = None,
    ) -> list[dict]:
        """Checks of every rule of ``scope`` whose quantity is in ``values`` (None = not measured)."""
        out = []
        for rule in self.rules_for(scope):
            value = values.get(rule.quantity)
            if value is None:
                continue
            limit = rule.limit_value(values, self.params, relaxed, n)
            if limit is None:
                continue
            check = {
                "rule": rule.id,
                "value": _json_number(value),
                "limit": _json_number(limit),
                "unit": rule.unit,
                "op": rule.op,
                "passed": rule.check(value, limit),
                "scope": scope,
                "text": rule.text,
            }
            if group is not None:
                check["group"] = group
            if relaxed and rule.relaxed_limit is not None:
                check["relaxed"] = True
            out.append(check)
        return out


def _json_number(x: Any) -> Any:
    """Plain int / float (numpy scalars converted), unrounded: a check shows what was compared."""
    if isinstance(x, bool | np.bool_):
        return bool(x)
    if isinstance(x, numbers.Integral):
        return int(x)
    if isinstance(x, numbers.Real):
        return float(x)
    return x


def _files() -> list:
    return sorted(
        (p for p in resources.files(__package__).joinpath("rulesets").iterdir() if p.name.endswith(".json")),
        key=lambda p: p.name,
    )


@lru_cache(maxsize=1)
def _all() -> tuple[RuleSet, ...]:
    out = []
    for path in _files():
        data = json.loads(path.read_text(encoding="utf-8"))
        rules = []
        for r in data["rules"]:
            if r["op"] not in _OPS:
                raise ValueError(f"{path.name}: rule {r['id']} has unknown op {r['op']!r}")
            rules.append(Rule(**r))
        out.append(
            RuleSet(
                name=data["name"],
                edition=str(data["edition"]),
                grade=int(data["grade"]),
                title=data["title"],
                source=data["source"],
                rules=tuple(rules),
                params=dict(data.get("params", {})),
                notes=tuple(data.get("notes", ())),
            )
        )
    return tuple(out)


def list_rule_sets() -> list[dict]:
    """Every rule set shipped: name, edition, grade."""
    return [{"name": r.name, "edition": r.edition, "grade": r.grade} for r in _all()]


def load_rule_set(name: str | None = None, grade: int | str = 2, field: str = "options.rule_set") -> RuleSet:
    """The rule set of standard ``name`` (default GB/T 17943-2000) and ``grade`` (1 or 2)."""
    name = name or DEFAULT_RULE_SET
    try:
        grade_i = int(grade)
    except (TypeError, ValueError):
        raise InputError.of("checker.grade", "options.grade", grade=grade) from None
    by_name = [r for r in _all() if r.name.lower() == str(name).strip().lower()]
    if not by_name:
        known = sorted({r.name for r in _all()})
        raise InputError.of("checker.unknown_rule_set", field, name=name, known=', '.join(known))
    for r in by_name:
        if r.grade == grade_i:
            return r
    grades = ", ".join(str(r.grade) for r in by_name)
    raise InputError.of("checker.no_such_grade", "options.grade", name=name, grade=grade, grades=grades)
