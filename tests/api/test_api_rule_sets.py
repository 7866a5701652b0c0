"""``GET /api/v1/rule-sets`` (SQLite and PostgreSQL): the standards package's rule sets, each
with its title, and an instrument may name any of them."""

from __future__ import annotations

from starcal.standards import list_rule_sets, load_rule_set


def test_the_list_equals_the_standards_packages_rule_sets(api):
    r = api.client.get("/api/v1/rule-sets", headers=api.h("observer"))
    assert r.status_code == 200, r.text
    truth = [{**s, "title": load_rule_set(s["name"], s["grade"]).title} for s in list_rule_sets()]
    assert r.json() == truth
    assert {(s["name"], s["grade"]) for s in r.json()} == {("GB/T 17943-2000", 1), ("GB/T 17943-2000", 2)}
    assert api.client.get("/api/v1/rule-sets").status_code == 401


def test_every_listed_rule_set_is_accepted_by_the_instrument_register(api):
    sup = api.h("supervisor")
    for i, s in enumerate(api.client.get("/api/v1/rule-sets", headers=sup).json()):
        r = api.client.post("/api/v1/instruments", json={"kind": "total_station", "serial": f"RS-{i}",
                                                         "pe_rule_set": s["name"], "pe_grade": s["grade"]},
                            headers=sup)
        assert r.status_code == 201, r.text
        assert (r.json()["pe_rule_set"], r.json()["pe_grade"]) == (s["name"], s["grade"])
