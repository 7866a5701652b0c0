"""Rule sets as data: every rule flips at its boundary; names, editions and the relaxed m0 rule."""

from __future__ import annotations

import pytest
from starcal.errors import InputError
from starcal.standards import difference_limit, list_rule_sets, load_rule_set

RULE_SETS = [load_rule_set("GB/T 17943-2000", g) for g in (1, 2)]


def _values_at(rule, value, other=None):
    values = {rule.quantity: value}
    if isinstance(rule.limit, dict) and "same_as" in rule.limit:
        values[rule.limit["same_as"]] = other
    return values


@pytest.mark.parametrize("rs", RULE_SETS, ids=lambda r: f"grade{r.grade}")
def test_every_rule_flips_at_its_boundary(rs):
    n = 7
    assert len(rs.rules) >= 20
    for rule in rs.rules:
        if isinstance(rule.limit, dict) and "same_as" in rule.limit:
            (ok,) = rs.evaluate(rule.scope, _values_at(rule, "A", "A"))
            (bad,) = rs.evaluate(rule.scope, _values_at(rule, "B", "A"))
            assert ok["passed"] and not bad["passed"], rule.id
            continue
        limit = rule.limit_value({}, rs.params, False, n)
        eps = 1e-9 * max(1.0, abs(limit))
        beyond = limit + eps if rule.op == "<=" else limit - eps
        inside = limit - eps if rule.op == "<=" else limit + eps
        checks = [rs.evaluate(rule.scope, {rule.quantity: v}, n=n) for v in (limit, inside, beyond)]
        got = [next(c for c in cs if c["rule"] == rule.id) for cs in checks]
        assert [c["passed"] for c in got] == [True, True, False], rule.id
        assert {"rule", "value", "limit", "unit", "passed"} <= set(got[0])
        assert got[0]["limit"] == pytest.approx(limit)


def test_paper_values_and_tables():
    g1, g2 = RULE_SETS
    # table 2 / table 3 / §3 text
    assert g2.rule("point_sigma_longitude_max").limit == 0.04
    assert g1.rule("point_sigma_longitude_max").limit == 0.02
    assert g2.rule("point_sigma_latitude_max").limit == 0.5
    assert g1.rule("point_sigma_latitude_max").limit == 0.3
    assert g1.rule("nights_min").limit == 3 and g2.rule("nights_min").limit == 2
    assert g1.rule("groups_min").limit == 12 and g2.rule("groups_min").limit == 6
    assert g1.rule("personal_equation_change_max").limit == 0.06
    assert g2.rule("personal_equation_change_max").limit == 0.08
    for rs in RULE_SETS:
        m0 = rs.rule("unit_weight_rms_max")
        assert m0.limit == 2.5 and m0.relaxed_limit == 3.0
        assert rs.rule("group_rejected_fraction_max").limit == 0.2
        assert rs.rule("rejected_groups_fraction_max").limit == 0.3
        assert rs.rule("calibration_interval_max").limit == 12
    # eq. 7 and 8: n = 7, m_group = 0.04 s
    assert round(difference_limit(7, 0.04, 2), 3) == 0.086
    assert round(difference_limit(7, 0.04, 3), 3) == 0.128
    (check,) = g2.evaluate("point_group", {"abs_deviation_longitude_s": 0.094}, n=7, group="2")
    assert check["limit"] == pytest.approx(0.128, abs=5e-4) and check["passed"] and check["group"] == "2"
    with pytest.raises(ValueError):
        difference_limit(0, 0.04, 2)


def test_relaxed_m0_only_when_asked_and_said():
    rs = RULE_SETS[1]
    (strict,) = rs.evaluate("group", {"unit_weight_rms_arcsec": 2.8})
    (relaxed,) = rs.evaluate("group", {"unit_weight_rms_arcsec": 2.8}, relaxed=True)
    assert not strict["passed"] and strict["limit"] == 2.5 and "relaxed" not in strict
    assert relaxed["passed"] and relaxed["limit"] == 3.0 and relaxed["relaxed"] is True
    (edge,) = rs.evaluate("group", {"unit_weight_rms_arcsec": 3.0 + 1e-9}, relaxed=True)
    assert not edge["passed"]
    assert rs.describe(relaxed_m0=True)["relaxed_m0"] is True
    assert "3" in rs.describe(relaxed_m0=True)["relaxed"][0]
    assert rs.describe()["relaxed_m0"] is False


def test_names_editions_and_bad_choices():
    listed = list_rule_sets()
    assert {"name": "GB/T 17943-2000", "edition": "2000", "grade": 1} in listed
    assert {"name": "GB/T 17943-2000", "edition": "2000", "grade": 2} in listed
    d = RULE_SETS[0].describe()
    assert d["name"] == "GB/T 17943-2000" and d["edition"] == "2000" and d["grade"] == 1
    assert any("17943-2025" in n for n in d["notes"])
    with pytest.raises(InputError) as exc:
        load_rule_set("GB/T 99999", 2)
    assert exc.value.field == "options.rule_set"
    with pytest.raises(InputError) as exc:
        load_rule_set(None, 3)
    assert exc.value.field == "options.grade"
