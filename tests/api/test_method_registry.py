"""A new reduction method needs only its registry entry, its reducer and its report model (and
its view in the review page): registered in a fresh process before StarCal is imported, a toy
method is accepted by the API, dispatched to its reducer, its report validated, and the
history, the exports, ``GET /api/v1/methods`` and the report schema pick it up — no other
file changes. (An existing database would also need a migration widening the
``sessions.method`` check constraint; this one is created from the models.)"""

from __future__ import annotations

import csv
import io
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

import pytest
from starcal import methods

HERE = Path(__file__).parent
#: two sessions' elevations as read; the toy's truth is mean(el − 45°) in arcsec
ELEVATIONS = [[45.01, 45.02, 45.03], [44.99, 45.00, 45.04, 45.05]]


def truth(els: list[float]) -> tuple[float, float]:
    offsets = [(e - 45.0) * 3600.0 for e in els]
    return statistics.fmean(offsets), statistics.stdev(offsets)


@pytest.fixture(scope="module")
def toy() -> dict:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(HERE.parents[1] / "backend"),
                                                        os.environ.get("PYTHONPATH", "")])}
    proc = subprocess.run([sys.executable, str(HERE / "toy_method_app.py"), json.dumps(ELEVATIONS)],
                          capture_output=True, text=True, timeout=600, env=env, cwd=HERE)
    assert proc.returncode == 0, proc.stderr[-4000:]
    return json.loads(proc.stdout.strip().splitlines()[-1])


def test_the_toy_reducer_is_dispatched_and_its_report_stored(toy):
    for els, red in zip(ELEVATIONS, toy["reports"], strict=True):
        assert red["status"] == 201, red
        report = red["body"]["report"]
        mean, sigma = truth(els)
        assert report["method"] == "toy_offset"
        assert report["toy_offset_arcsec"] == pytest.approx(mean, abs=1e-6)
        assert report["toy_sigma_arcsec"] == pytest.approx(sigma, abs=1e-6)
        assert report["n_items"] == len(els)
    assert toy["stateless"]["toy_offset_arcsec"] == pytest.approx(0.5 * 3600, abs=1e-6)


def test_the_history_draws_the_toy_series(toy):
    series = [s for s in toy["history"]["series"] if s["quantity"] == "toy_offset"]
    assert len(series) == 1 and series[0]["method"] == "toy_offset" and series[0]["n"] == 2
    values = [p["value_arcsec"] for p in series[0]["points"]]
    assert values == pytest.approx([truth(e)[0] for e in ELEVATIONS], abs=1e-6)
    assert series[0]["latest"]["spec"] == "no_limits"  # the toy names no instrument limit


def test_the_exports_carry_the_toy_numbers_and_rows(toy):
    rows = list(csv.DictReader(io.StringIO(toy["history_csv"].lstrip("\ufeff"))))
    assert {"toy_offset_arcsec", "toy_sigma_arcsec", "n_items"} <= set(rows[0])
    assert [float(r["toy_offset_arcsec"]) for r in rows] == pytest.approx([truth(e)[0] for e in ELEVATIONS])
    items = list(csv.DictReader(io.StringIO(toy["results_csv"].lstrip("\ufeff"))))
    expected = [(e - 45) * 3600 for e in ELEVATIONS[0]]
    assert [float(r["offset_arcsec"]) for r in items] == pytest.approx(expected)


def test_the_method_list_and_the_report_schema_name_the_toy(toy):
    listed = {x["name"]: x for x in toy["methods"]}
    assert list(listed) == [*methods.names(), "toy_offset"]
    assert listed["toy_offset"]["series"] == ["toy_offset"] and listed["toy_offset"]["result_list"] == "items"
    assert "ToyReport" in toy["schema"]["$defs"]
    assert toy["schema"]["discriminator"]["mapping"]["toy_offset"].endswith("/ToyReport")


def test_an_unregistered_method_is_refused_naming_the_field(toy):
    assert [d["field"] for d in toy["unknown"]["detail"]] == ["method"]


def test_an_entry_naming_a_key_its_report_lacks_is_refused():
    arc = methods.get("arc_length")
    spec = methods.MethodSpec(name="broken", reducer=lambda d, c: {}, report_model=arc.report_model,
                              kind="pointing", quantities=("no_such_number",), series=arc.series)
    with pytest.raises(ValueError, match="no_such_number"):
        methods.register(spec)
    assert methods.get("broken") is None
