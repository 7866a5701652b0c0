"""examples/: the files the README reduces are what scripts/make_examples.py makes from the
test generators (pyerfa atco13, not StarCal), and reducing each one with the command line
recovers the truth recorded in examples/truth.json."""

from __future__ import annotations

import importlib.util
import json
import math

import pytest
from ops_support import REPO
from starcal.cli import main

EXAMPLES = REPO / "examples"
TRUTH = json.loads((EXAMPLES / "truth.json").read_text())


def _make_examples():
    spec = importlib.util.spec_from_file_location("make_examples", REPO / "scripts" / "make_examples.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _same(a, b, path="") -> None:
    """Equal structures, floats to 1e-9 relative (the last bits may differ between numpy builds)."""
    if isinstance(a, float) or isinstance(b, float):
        assert math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-9), (path, a, b)
    elif isinstance(a, dict):
        assert a.keys() == b.keys(), path
        for k in a:
            _same(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _same(x, y, f"{path}[{i}]")
    else:
        assert a == b, (path, a, b)


def json_out(capsys, *argv) -> dict:
    rc = main([*argv, "--json"])
    out, err = capsys.readouterr()
    assert rc == 0, err
    return json.loads(out)


def test_examples_are_what_the_generator_makes():
    made = _make_examples().build()
    assert set(made) == {p.name for p in EXAMPLES.iterdir() if p.name != "README.md"}
    for name, text in made.items():
        on_disk = (EXAMPLES / name).read_text(encoding="utf-8")
        if name.endswith(".json"):
            _same(json.loads(text), json.loads(on_disk), name)
        else:
            assert text == on_disk, name


def test_arc_night_recovers_the_injected_pointing_error(capsys):
    truth = TRUTH["arc-night.json"]
    # the truth pairs each star with the Polaris before it, as the paper does
    rep = json_out(capsys, "reduce", str(EXAMPLES / "arc-night.json"), "--option", "pairing=preceding")
    assert rep["n_pairs"] == truth["n_pairs"]
    assert rep["pointing_error_arcsec"] == pytest.approx(truth["pointing_error_arcsec"], abs=0.01)
    assert rep["sigma_arcsec"] == pytest.approx(truth["sigma_arcsec"], abs=0.01)


@pytest.mark.parametrize("name", ["time-angle.json", "tpoint.dat"])
def test_pointing_fit_recovers_the_hidden_terms(capsys, name):
    truth = TRUTH[name]
    rep = json_out(capsys, "pointing", "fit", str(EXAMPLES / name))
    assert rep["n"] == truth["n"]
    for term, value in truth["terms_arcsec"].items():
        assert abs(rep["terms"][term] - value) < 3.5 * rep["errors"][term], (term, rep["terms"][term])
    assert rep["sky_rms_arcsec"] == pytest.approx(truth["noise_arcsec"] * math.sqrt(2), rel=0.3)


def test_equal_altitude_pair_recovers_the_personal_equations(capsys):
    pre, post = (json_out(capsys, "reduce", str(EXAMPLES / f"pe-{w}.json")) for w in ("pre", "post"))
    for rep, name in ((pre, "pe-pre.json"), (post, "pe-post.json")):
        truth = TRUTH[name]
        assert abs(rep["personal_equation_s"] - truth["personal_equation_s"]) \
            < 3 * rep["sigma_personal_equation_s"], (name, rep["personal_equation_s"])
        assert abs(rep["latitude_deg"] - truth["latitude_deg"]) * 3600 < 3 * rep["sigma_latitude_arcsec"]
    out = json_out(capsys, "personal-equation", "combine", str(EXAMPLES / "pe-pre.json"),
                   str(EXAMPLES / "pe-post.json"), "--grade", "1")
    true_mean = sum(TRUTH[f"pe-{w}.json"]["personal_equation_s"] for w in ("pre", "post")) / 2
    assert abs(out["personal_equation_s"] - true_mean) < 3 * out["sigma_personal_equation_s"]
    assert out["personal_equation_s"] == pytest.approx(
        (pre["personal_equation_s"] + post["personal_equation_s"]) / 2, abs=1e-6)
    assert out["passed"]  # 0.03 s apart, 7 months: inside grade 1
