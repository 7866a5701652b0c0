"""Research mode: TPOINT terms fitted to arc-length residuals (reductions/arc_pointing.py).

Truth comes from paths that share nothing with the code under test: readings made by
pyerfa atco13 and the TPOINT formulas applied by hand, exactly (generators/arc_pointing_truth),
arcs by central differences of the exact arc, rotations by explicit matrices.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from generators.arc_pointing_truth import make_night
from generators.pointing_truth import raw_from_model
from starcal.astro.spherical import ARCSEC_PER_RAD as AS
from starcal.astro.spherical import arc_rad
from starcal.cli import main
from starcal.errors import InputError
from starcal.exchange import parse_document
from starcal.reductions import ReductionContext, arc_length
from starcal.reductions import arc_pointing as ap

CTX = ReductionContext()
TRUTH = {"IA": 100.0, "IE": 20.0, "CA": -15.0, "NPAE": 10.0, "AN": 8.0, "AW": -6.0}
TERMS = list(TRUTH)
OBSERVABLE = ("IE", "CA", "NPAE")


def run(doc: dict) -> dict:
    return arc_length.reduce(parse_document(doc), CTX)


@pytest.fixture(scope="module")
def night():
    return make_night(TRUTH, n_pairs=60, noise_arcsec=0.5, seed=1, options={"fit_pointing_terms": TERMS})


@pytest.fixture(scope="module")
def report(night):
    return run(night.doc)


def _sphere(rng, n):
    """Polaris-like first ends near (0°, 38.5°), stars over the sky."""
    pa = rng.normal(0.0, 0.01, n) % (2 * np.pi)
    pe = np.radians(38.5) + rng.normal(0.0, 0.005, n)
    sa = rng.uniform(0, 2 * np.pi, n)
    se = np.radians(rng.uniform(15, 80, n))
    return pa, pe, sa, se


def _d_minus_k(pa, pe, sa, se, model):
    """d − K with readings made by hand from the TPOINT formulas, exactly (raw = ideal − Δ(ideal))."""
    rpa, rpe = raw_from_model(pa, pe, model)
    rsa, rse = raw_from_model(sa, se, model)
    return (arc_rad(pa, pe, sa, se) - arc_rad(rpa, rpe, rsa, rse)) * AS, (rpa, rpe, rsa, rse)


def test_arc_partials_agree_with_central_differences_of_the_exact_arc():
    rng = np.random.default_rng(2024)
    n = 500
    a1, a2 = rng.uniform(0, 2 * np.pi, (2, n))
    e1, e2 = np.radians(rng.uniform(-80, 85, (2, n)))
    theta = arc_rad(a1, e1, a2, e2)
    keep = (theta > np.radians(5)) & (theta < np.radians(175))
    a1, e1, a2, e2 = a1[keep], e1[keep], a2[keep], e2[keep]
    got = ap.arc_partials(a1, e1, a2, e2)
    h = 2e-4

    def d(k):  # fourth-order central difference of arc_rad in argument k
        def at(step):
            args = [a1, e1, a2, e2]
            args[k] = args[k] + step
            return arc_rad(*args)
        return (8 * (at(h) - at(-h)) - (at(2 * h) - at(-2 * h))) / (12 * h)

    scale = [np.cos(e1), 1.0, np.cos(e2), 1.0]  # |∂θ/∂A| ≤ cos E, |∂θ/∂E| ≤ 1
    for k in range(4):
        fd = d(k)
        assert np.all(np.abs(got[k] - fd) <= 1e-9 * np.maximum(np.abs(fd), scale[k])), k
    # the gradient at each end is a unit vector on the sky (θ changes at most 1:1)
    assert np.allclose(np.hypot(got[0] / np.cos(e1), got[1]), 1.0, atol=1e-12)
    assert np.allclose(np.hypot(got[2] / np.cos(e2), got[3]), 1.0, atol=1e-12)


@pytest.mark.parametrize("term", ["IE", "CA", "NPAE", "TF", "HECE"])  # the generator's terms
def test_sign_d_minus_k_equals_plus_gradient_dot_delta(term):
    """ideal = raw + Δ ⇒ d − K = θ(ideal) − θ(ideal − Δ) ≈ +∇θ·Δ; the rows at the readings."""
    rng = np.random.default_rng(7)
    pa, pe, sa, se = _sphere(rng, 200)
    y, raw = _d_minus_k(pa, pe, sa, se, {term: 30.0})
    col = ap.design_matrix([term], *raw)[:, 0]
    assert np.sqrt(np.mean(y ** 2)) > 5.0  # the term changes the arcs
    miss = np.abs(y - 30.0 * col).max()
    assert miss < 0.01  # (30″)² ≈ 0.004″: second order only …
    y_half, raw_half = _d_minus_k(pa, pe, sa, se, {term: 15.0})
    miss_half = np.abs(y_half - 15.0 * ap.design_matrix([term], *raw_half)[:, 0]).max()
    assert miss_half / miss == pytest.approx(0.25, abs=0.05)  # … it quarters when the term halves
    assert np.abs(y + 30.0 * col).max() > 5.0  # the other sign (K − d) is wrong
    # the row is the directional derivative of the exact arc along the term's offsets (−Δ at raw)
    from starcal.reductions import pointing_model as pm
    fa_p, fe_p = pm.term_offsets(term, raw[0], raw[1])
    fa_s, fe_s = pm.term_offsets(term, raw[2], raw[3])
    eps = 1e-6
    plus = arc_rad(raw[0] + eps * fa_p, raw[1] + eps * fe_p, raw[2] + eps * fa_s, raw[3] + eps * fe_s)
    minus = arc_rad(raw[0] - eps * fa_p, raw[1] - eps * fe_p, raw[2] - eps * fa_s, raw[3] - eps * fe_s)
    assert np.allclose(col, (plus - minus) / (2 * eps), rtol=1e-6, atol=1e-8)


def test_rotations_of_the_sky_change_no_arc_and_their_columns_vanish():
    """IA turns the sky about the vertical, AN/AW tilt the azimuth axis: exact rotation matrices."""
    rng = np.random.default_rng(3)
    pa, pe, sa, se = _sphere(rng, 100)
    tn, te, za = 40.0 / AS, -25.0 / AS, 300.0 / AS
    r1 = np.array([[np.cos(tn), 0, np.sin(tn)], [0, 1, 0], [-np.sin(tn), 0, np.cos(tn)]])
    r2 = np.array([[1, 0, 0], [0, np.cos(te), np.sin(te)], [0, -np.sin(te), np.cos(te)]])
    r3 = np.array([[np.cos(za), -np.sin(za), 0], [np.sin(za), np.cos(za), 0], [0, 0, 1]])
    rot = r3 @ r2 @ r1

    def turned(a, e):
        v = rot.T @ np.stack([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])
        return np.arctan2(v[1], v[0]), np.arcsin(v[2])

    k0 = arc_rad(pa, pe, sa, se)
    k1 = arc_rad(*turned(pa, pe), *turned(sa, se))
    assert np.abs(k1 - k0).max() * AS < 1e-9
    a = ap.design_matrix(["IA", "AN", "AW", "IE"], pa, pe, sa, se)
    assert np.abs(a[:, :3]).max() < 1e-12 and np.sqrt(np.mean(a[:, 3] ** 2)) > 0.5


def test_terms_recovered_from_an_arc_length_night(report, night):
    pf = report["pointing_fit"]
    assert pf["n_pairs"] == report["n_pairs"] == 60
    assert pf["unobservable"] == ["IA", "AN", "AW"]
    for name in ("IA", "AN", "AW"):
        assert name not in pf["terms"] and name not in pf["errors"]
        assert any(w.startswith(f"{name} is unobservable") for w in pf["warnings"])
        assert pf["leverage"][name] < ap.MIN_LEVERAGE
    assert set(pf["terms"]) == set(OBSERVABLE)
    for name in OBSERVABLE:
        err = pf["errors"][name]
        assert err is not None and abs(pf["terms"][name] - TRUTH[name]) < 3 * err, name
    assert pf["errors"]["IE"] < 0.2  # IE is well determined by the geometry differences
    # per arc: two ends, 0.5″ per coordinate each ⇒ 0.5·√2 along the arc
    assert pf["sigma_arcsec"] == pytest.approx(0.5 * np.sqrt(2), rel=0.25)
    assert pf["rms_before_arcsec"] > 20 and pf["rms_after_arcsec"] < 1.0
    assert pf["mean_before_arcsec"] == pytest.approx(report["pointing_error_arcsec"], abs=1e-9)
    assert pf["condition_number"] < ap.CONDITION_LIMIT
    assert pf["correlations"]["CA"]["NPAE"] < -0.95  # CA, NPAE both move across: TPOINT's old pair
    json.dumps(report, allow_nan=False)
    assert report["options"]["fit_pointing_terms"] == TERMS
    for key in ("polaris_azimuth_deg", "polaris_elevation_deg", "star_azimuth_deg", "star_elevation_deg"):
        assert key in report["pairs"][0]


def test_the_azimuth_index_does_not_disturb_the_other_terms(report):
    other = run(make_night({**TRUTH, "IA": 0.0}, n_pairs=60, noise_arcsec=0.5, seed=1,
                           options={"fit_pointing_terms": TERMS}).doc)
    for name in OBSERVABLE:
        assert other["pointing_fit"]["terms"][name] == pytest.approx(report["pointing_fit"]["terms"][name],
                                                                     abs=1e-6)
    assert other["pointing_error_arcsec"] == pytest.approx(report["pointing_error_arcsec"], abs=1e-6)


def test_delta_before_and_after_correcting_by_the_fitted_model(report, night):
    fitted = report["pointing_fit"]["terms"]
    rep = run({**night.doc, "options": {"fit_pointing_terms": TERMS, "pointing_model": fitted}})
    pmod = rep["pointing_model"]
    assert pmod["before"]["pointing_error_arcsec"] == pytest.approx(report["pointing_error_arcsec"], abs=1e-9)
    assert abs(pmod["before"]["pointing_error_arcsec"]) > 15
    assert abs(rep["pointing_error_arcsec"]) < 3 * rep["sigma_of_mean_arcsec"]  # noise is left
    assert rep["sigma_arcsec"] < 0.25 * report["sigma_arcsec"]
    # a refit of the corrected readings finds nothing left
    for name, value in rep["pointing_fit"]["terms"].items():
        assert abs(value) < 0.05 * max(1.0, rep["pointing_fit"]["errors"][name]), name
    # and the true model (IA, AN, AW included: the arcs do not care) does as well
    true = run({**night.doc, "options": {"pointing_model": TRUTH}})
    assert abs(true["pointing_error_arcsec"]) < 3 * true["sigma_of_mean_arcsec"]


def test_fit_from_the_report_pairs_agrees(report):
    f = ap.fit_pairs(report["pairs"], TERMS).to_dict()
    pf = report["pointing_fit"]
    assert f["unobservable"] == pf["unobservable"]
    for name in OBSERVABLE:  # the report's pairs lack the slope of refraction: a small share of σ
        assert abs(f["terms"][name] - pf["terms"][name]) < 0.3 * pf["errors"][name]


def test_cli_reduce_json_takes_the_option_from_the_document(tmp_path, capsys, night, report):
    path = tmp_path / "night.json"
    path.write_text(json.dumps(night.doc))
    assert main(["reduce", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["pointing_fit"]["terms"] == pytest.approx(report["pointing_fit"]["terms"], abs=1e-9)
    assert out["pointing_fit"]["unobservable"] == ["IA", "AN", "AW"]


def test_degenerate_geometry_warns_of_correlation_and_conditioning():
    rng = np.random.default_rng(5)
    n = 40
    pa = rng.normal(0, 0.005, n) % (2 * np.pi)
    pe = np.radians(38.5) + rng.normal(0, 0.003, n)
    sa = np.radians(rng.uniform(100, 108, n))  # close azimuths
    se = np.radians(45 + rng.normal(0, 0.1, n))  # one elevation
    model = {"IE": 20.0, "CA": -15.0, "NPAE": 10.0}
    y, raw = _d_minus_k(pa, pe, sa, se, model)
    y = y + rng.normal(0, 0.7, n)
    f = ap.fit_arc_terms(*raw, y, list(model)).to_dict()
    assert f["condition_number"] > 10 * ap.CONDITION_LIMIT
    assert any("condition number" in w for w in f["warnings"])
    assert any("CA and NPAE are -0.99" in w for w in f["warnings"])
    assert f["errors"]["CA"] > 100  # and the errors say how little the arcs tell
    # the same terms over a spread sky are well conditioned
    pa, pe, sa, se = _sphere(rng, n)
    y, raw = _d_minus_k(pa, pe, sa, se, model)
    g = ap.fit_arc_terms(*raw, y + rng.normal(0, 0.7, n), list(model)).to_dict()
    assert g["condition_number"] < ap.CONDITION_LIMIT
    assert not any("condition number" in w for w in g["warnings"])


def test_faces_combined_cancel_ca_npae_ie_and_face_right_reverses_them():
    rng = np.random.default_rng(8)
    pa, pe, sa, se = _sphere(rng, 80)
    f = ap.fit_arc_terms(pa, pe, sa, se, rng.normal(0, 0.5, 80), ["IE", "CA", "NPAE", "TF"],
                         polaris_face=0.0, star_face=0.0)
    assert set(f.unobservable) == {"IE", "CA", "NPAE"} and f.terms == ("TF",)
    assert "face-combined" in f.unobservable["CA"]
    # face right: the mount's CA, NPAE, IE act with the opposite sign on the (reduced) readings
    model = {"IE": 20.0, "CA": -15.0, "NPAE": 10.0}
    y, raw = _d_minus_k(pa, pe, sa, se, {k: -v for k, v in model.items()})
    g = ap.fit_arc_terms(*raw, y, list(model), polaris_face=-1.0, star_face=-1.0)
    assert g.model == pytest.approx(model, abs=0.01)


@pytest.mark.parametrize("value", [["IE", "XX"], "IE,ZZ", 5, [], ["TF", "HECE"], [3]])
def test_bad_terms_name_the_option(night, value):
    with pytest.raises(InputError) as err:
        run({**night.doc, "options": {"fit_pointing_terms": value}})
    assert err.value.field == "options.fit_pointing_terms"
    if value == ["IE", "XX"]:
        assert "'XX'" in str(err.value)


def test_a_comma_separated_text_is_accepted(night):
    rep = run({**night.doc, "sightings": night.doc["sightings"][:21],
               "options": {"fit_pointing_terms": "ie, ca"}})
    assert rep["options"]["fit_pointing_terms"] == ["IE", "CA"]
    assert set(rep["pointing_fit"]["terms"]) == {"IE", "CA"} and rep["pointing_fit"]["n_pairs"] == 10


def test_too_few_pairs_for_the_terms_are_refused(night):
    with pytest.raises(InputError) as err:
        run({**night.doc, "sightings": night.doc["sightings"][:5],
             "options": {"fit_pointing_terms": ["IE", "CA", "NPAE"]}})
    assert err.value.field == "options.fit_pointing_terms" and "too few" in str(err.value)


def test_without_the_option_the_report_has_no_fit(night):
    rep = run({**night.doc, "sightings": night.doc["sightings"][:9], "options": {}})
    assert "pointing_fit" not in rep and rep["options"]["fit_pointing_terms"] is None
