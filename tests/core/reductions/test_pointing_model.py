"""Pointing model: the MMT run (real data), truth recovery, degeneracy, exclusion, correction."""

from __future__ import annotations

import numpy as np
import pytest
from starcal.errors import InputError
from starcal.reductions import pointing_model as pm
from starcal.reductions.tpoint_file import read_tpoint

AS = 206264.80624709636  # arcsec per radian

#: The six basic terms fitted to tests/data/pytelpoint/k_and_e.dat (MMT, 2021-08-21,
#: 80 points), TPOINT's sign convention (ideal = raw + Δ, as pytelpoint).
MMT_TERMS = {"IA": 1209.19, "IE": -12.506, "CA": -5.826, "NPAE": -3.609, "AN": 2.737, "AW": -9.597}
#: The eight terms MMT quotes for this run ("truths", pytelpoint notebooks/dev.ipynb): TPOINT's fit.
MMT_TPOINT_8 = {"IA": 1209.2612, "IE": -2.9933, "NPAE": -3.4724, "CA": -5.9455, "AN": 2.4950,
                "AW": -10.3347, "TF": 21.4118, "TX": -2.7165}
MMT_SKY_RMS = 3.833
MMT_PSD = 3.986


@pytest.fixture(scope="module")
def mmt_path(data_dir):
    return data_dir / "pytelpoint" / "k_and_e.dat"


@pytest.fixture(scope="module")
def mmt_data(mmt_path) -> pm.PointingData:
    run = read_tpoint(mmt_path.read_text())
    return pm.PointingData(run.observed_azimuth_rad, run.observed_elevation_rad,
                           run.raw_azimuth_rad, run.raw_elevation_rad, run.labels)


def _independent_mmt_fit(path):
    """Straight from the TPOINT formulas, in the file's own azimuth (south 0, east 90)."""
    rows = []
    for line in path.read_text().splitlines()[20:]:
        rows.append([float(t) for t in line.split()])
    a, e, ra, re = np.radians(np.array(rows)).T
    dA = (a - ra + np.pi) % (2 * np.pi) - np.pi  # ideal − raw
    y = np.concatenate([dA * np.cos(e), e - re]) * AS
    one, zero = np.ones_like(a), np.zeros_like(a)
    cols = {  # (ΔA·cos E, ΔE) per unit coefficient
        "IA": (-np.cos(e), zero),
        "IE": (zero, one),
        "CA": (-one, zero),
        "NPAE": (-np.sin(e), zero),
        "AN": (-np.sin(a) * np.sin(e), -np.cos(a)),
        "AW": (-np.cos(a) * np.sin(e), np.sin(a)),
    }
    m = np.stack([np.concatenate(cols[t]) for t in pm.BASIC_TERMS], axis=1)
    x, *_ = np.linalg.lstsq(m, y, rcond=None)
    r = y - m @ x  # ideal − corrected, south-based
    return dict(zip(pm.BASIC_TERMS, x, strict=True)), r[:a.size], r[a.size:], m


def test_mmt_run_six_terms_pinned(mmt_data):
    f = pm.fit(mmt_data, pm.BASIC_TERMS)
    rep = f.to_dict()
    assert rep["n"] == 80 and rep["excluded"] == []
    for name, value in MMT_TERMS.items():
        assert rep["terms"][name] == pytest.approx(value, rel=0.01), name
    assert rep["sky_rms_arcsec"] == pytest.approx(MMT_SKY_RMS, rel=0.01)
    assert rep["population_sd_arcsec"] == pytest.approx(MMT_PSD, rel=0.01)
    assert rep["sky_rms_before_arcsec"] > 700  # IA alone is 20 arcmin
    # the MMT's azimuth-zero terms are strongly correlated on this run, as TPOINT would say
    assert rep["correlations"]["CA"]["NPAE"] < -0.95
    assert any("CA and NPAE" in w for w in rep["warnings"])
    assert len(rep["residuals"]) == len(rep["residuals_before"]) == 80


def test_mmt_residuals_match_an_independent_computation(mmt_data, mmt_path):
    terms, rs_tp, re_tp, m = _independent_mmt_fit(mmt_path)
    f = pm.fit(mmt_data, pm.BASIC_TERMS)
    for name in pm.BASIC_TERMS:
        assert f.model[name] == pytest.approx(terms[name], abs=1e-7), name
    # StarCal reports corrected − ideal with north-based azimuth: both signs differ from
    # (ideal − corrected) and the azimuth one a second time (south-based turns the other way)
    assert np.abs(f.residual_s_arcsec - rs_tp).max() < 1e-7
    assert np.abs(f.residual_e_arcsec - (-re_tp)).max() < 1e-7
    sky_rms = np.sqrt(np.mean(rs_tp ** 2 + re_tp ** 2))
    assert f.sky_rms_arcsec == pytest.approx(sky_rms, rel=1e-12)
    # formal errors: s² (MᵀM)⁻¹ with s² = RSS / (2n − m)
    s2 = np.sum(rs_tp ** 2 + re_tp ** 2) / (2 * 80 - 6)
    err = np.sqrt(np.diag(np.linalg.inv(m.T @ m)) * s2)
    assert np.allclose(f.errors_arcsec, err, rtol=1e-9)


def test_mmt_run_eight_terms_agree_with_the_tpoint_fit_mmt_quotes(mmt_data):
    f = pm.fit(mmt_data, list(MMT_TPOINT_8))
    for name, value in MMT_TPOINT_8.items():
        assert f.model[name] == pytest.approx(value, abs=0.01), name
    assert f.sky_rms_arcsec == pytest.approx(0.932, abs=0.001)


def _sky(rng, n, el_range=(15, 85)):
    az = rng.uniform(0, 2 * np.pi, n)
    el = np.radians(rng.uniform(*el_range, n))
    return az, el


def _raw_from_truth(az, el, truth, rng, noise_arcsec):
    """Independent generator: TPOINT formulas in A' = π − A, applied by hand."""
    a = np.pi - az
    t = {k: v / AS for k, v in truth.items()}
    dA_tp = (-t.get("IA", 0) - t.get("CA", 0) / np.cos(el) - t.get("NPAE", 0) * np.tan(el)
             - t.get("AN", 0) * np.sin(a) * np.tan(el) - t.get("AW", 0) * np.cos(a) * np.tan(el))
    dE = (t.get("IE", 0) - t.get("AN", 0) * np.cos(a) + t.get("AW", 0) * np.sin(a)
          - t.get("TF", 0) * np.cos(el) + t.get("HECE", 0) * np.cos(el))
    n = az.size
    noise_s, noise_e = rng.normal(0, noise_arcsec / AS, (2, n))
    raw_az = az + dA_tp + noise_s / np.cos(el)  # raw = ideal − Δ; north-based turns the other way
    raw_el = el - dE + noise_e
    return raw_az % (2 * np.pi), raw_el


TRUTH = {"IA": 350.0, "IE": -42.0, "CA": 25.0, "NPAE": -12.0, "AN": 18.0, "AW": -9.0, "TF": 7.5}


def test_synthetic_terms_recovered_within_formal_errors():
    rng = np.random.default_rng(20260101)
    az, el = _sky(rng, 120)
    raw_az, raw_el = _raw_from_truth(az, el, TRUTH, rng, noise_arcsec=1.0)
    f = pm.fit(pm.PointingData(az, el, raw_az, raw_el), list(TRUTH))
    for name, value in TRUTH.items():
        i = f.terms.index(name)
        assert abs(f.values_arcsec[i] - value) < 3 * f.errors_arcsec[i], name
    assert f.sigma_arcsec == pytest.approx(1.0, rel=0.15)
    assert f.sky_rms_arcsec == pytest.approx(np.sqrt(2), rel=0.15)


def test_formal_errors_match_monte_carlo_scatter():
    rng = np.random.default_rng(7)
    az, el = _sky(rng, 60)
    fits = []
    for _ in range(200):
        raw_az, raw_el = _raw_from_truth(az, el, TRUTH, rng, noise_arcsec=2.0)
        fits.append(pm.fit(pm.PointingData(az, el, raw_az, raw_el), list(TRUTH)))
    values = np.array([f.values_arcsec for f in fits])
    mean_err = np.mean([f.errors_arcsec for f in fits], axis=0)
    scatter = values.std(axis=0, ddof=1)
    assert np.all(np.abs(scatter / mean_err - 1) < 0.2), scatter / mean_err
    assert np.all(np.abs(values.mean(axis=0) - list(TRUTH.values())) < 4 * scatter / np.sqrt(200))


def test_exact_axis_tilt_geometry_gives_an_and_aw():
    """Rotate the azimuth axis by exact matrices (no pointing formulas): the terms' physical sense."""
    rng = np.random.default_rng(3)
    az, el = _sky(rng, 80)
    tn, te = 40.0 / AS, -25.0 / AS  # tilt of the axis top toward north, toward east
    zero_a, zero_e = 120.0 / AS, -30.0 / AS  # encoder zero points (north-based readings high by)
    r1 = np.array([[np.cos(tn), 0, np.sin(tn)], [0, 1, 0], [-np.sin(tn), 0, np.cos(tn)]])
    r2 = np.array([[1, 0, 0], [0, np.cos(te), np.sin(te)], [0, -np.sin(te), np.cos(te)]])
    rot = r2 @ r1  # mount frame axes in the true frame (x north, y east, z up)
    assert np.allclose(rot @ [0, 0, 1], [np.sin(tn), np.sin(te) * np.cos(tn), np.cos(te) * np.cos(tn)])
    v = np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
    vm = rot.T @ v
    raw_az = np.arctan2(vm[1], vm[0]) + zero_a
    raw_el = np.arcsin(vm[2]) + zero_e
    f = pm.fit(pm.PointingData(az, el, raw_az % (2 * np.pi), raw_el), ["IA", "IE", "AN", "AW"])
    got = f.model
    assert got["AN"] == pytest.approx(-40.0, abs=0.01)  # AN > 0: axis top tilted south
    assert got["AW"] == pytest.approx(25.0, abs=0.01)  # AW > 0: axis top tilted west
    assert got["IA"] == pytest.approx(-120.0, abs=0.01)  # IA > 0: north-based encoder reads low
    assert got["IE"] == pytest.approx(30.0, abs=0.01)  # IE > 0: elevation encoder reads low
    assert f.sky_rms_arcsec < 0.05  # second order in the 47″ tilt


def test_all_points_at_one_elevation_cannot_separate_ia_ca_npae():
    rng = np.random.default_rng(11)
    az = rng.uniform(0, 2 * np.pi, 40)
    el = np.full(40, np.radians(40.0))
    raw_az, raw_el = _raw_from_truth(az, el, {"IA": 60, "IE": 5, "AN": 10}, rng, 1.0)
    f = pm.fit(pm.PointingData(az, el, raw_az, raw_el), pm.BASIC_TERMS)
    rep = f.to_dict()
    assert rep["undetermined"] == [["IA", "CA", "NPAE"]]
    assert any(w.startswith("IA, CA, NPAE cannot be told apart") and "2 combinations" in w
               for w in rep["warnings"])
    assert rep["errors"]["CA"] is None and rep["errors"]["IA"] is None
    # the separable terms still come out right
    i = f.terms.index("AN")
    assert abs(f.values_arcsec[i] - 10) < 3 * f.errors_arcsec[i]


def test_narrow_elevation_band_gives_the_correlation_warning():
    rng = np.random.default_rng(12)
    az = rng.uniform(0, 2 * np.pi, 40)
    el = np.radians(rng.uniform(44.5, 45.5, 40))
    raw_az, raw_el = _raw_from_truth(az, el, {"IA": 60, "CA": 20}, rng, 1.0)
    rep = pm.fit(pm.PointingData(az, el, raw_az, raw_el), ["IA", "IE", "CA"]).to_dict()
    assert rep["correlations"]["IA"]["CA"] < -0.99
    assert any(w.startswith("IA and CA are -") and "correlated" in w for w in rep["warnings"])
    assert rep["undetermined"] == []


def test_iterative_exclusion_and_exclusions_survive_refits():
    rng = np.random.default_rng(5)
    az, el = _sky(rng, 50)
    raw_az, raw_el = _raw_from_truth(az, el, TRUTH, rng, 1.0)
    raw_el[7] += 25 / AS
    raw_az[31] += 30 / AS / np.cos(el[31])
    data = pm.PointingData(az, el, raw_az, raw_el)
    plain = pm.fit(data, list(TRUTH))
    assert set(plain.outlier_candidates) >= {7, 31}
    f = pm.fit(data, list(TRUTH), iterate=True)
    assert sorted(x.index for x in f.excluded) == [7, 31]
    assert all(x.reason.startswith("outlier") for x in f.excluded)
    assert f.n == 48 and f.sky_rms_arcsec < 1.8
    # a refit keeps both out, a user exclusion adds one, restoring brings one back
    g = pm.refit(f, exclude=[3])
    assert sorted(x.index for x in g.excluded) == [3, 7, 31] and g.n == 47
    h = pm.refit(g, restore=[7])
    assert sorted(x.index for x in h.excluded) == [3, 31]
    assert 7 in h.outlier_candidates
    rep = h.to_dict()
    assert {r["index"] for r in rep["residuals"]}.isdisjoint({3, 31})
    assert [x["index"] for x in rep["excluded"]] == [3, 31]
    with pytest.raises(InputError, match="not excluded"):
        pm.refit(h, restore=[7])


def test_correct_readings_inverts_the_model():
    rng = np.random.default_rng(9)
    az, el = _sky(rng, 200, (5, 88))
    raw_az, raw_el = pm.predict_raw(az, el, TRUTH)
    caz, cel = pm.correct_readings(raw_az, raw_el, TRUTH)
    assert np.abs((caz - az + np.pi) % (2 * np.pi) - np.pi).max() * AS < 1e-7
    assert np.abs(cel - el).max() * AS < 1e-7
    # and agrees with the independent generator without noise
    raw_az2, raw_el2 = _raw_from_truth(az, el, TRUTH, rng, 0.0)
    assert np.abs((raw_az2 - raw_az + np.pi) % (2 * np.pi) - np.pi).max() * AS < 1e-9
    assert np.abs(raw_el2 - raw_el).max() * AS < 1e-9


def test_correcting_the_mmt_run_leaves_the_fit_residuals(mmt_data):
    f = pm.fit(mmt_data, pm.BASIC_TERMS)
    caz, cel = pm.correct_readings(mmt_data.raw_azimuth_rad, mmt_data.raw_elevation_rad, f.model)
    after = pm.PointingData(mmt_data.observed_azimuth_rad, mmt_data.observed_elevation_rad, caz, cel)
    s, e = after.residuals_arcsec()
    assert np.sqrt(np.mean(s ** 2 + e ** 2)) == pytest.approx(f.sky_rms_arcsec, abs=0.01)


def test_term_selection_errors():
    data = pm.PointingData([0.1, 1.0], [0.5, 0.6], [0.1, 1.0], [0.5, 0.6])
    with pytest.raises(InputError, match="unknown term 'XX'"):
        pm.fit(data, ["IA", "XX"])
    with pytest.raises(InputError, match="TF and HECE are the same function"):
        pm.fit(data, ["TF", "hece"])
    with pytest.raises(InputError, match="too few"):
        pm.fit(data, pm.BASIC_TERMS)
    with pytest.raises(InputError, match="does not exist"):
        pm.fit(data, ["IA"], excluded=[5])
    assert pm.check_terms(["ia", "IA", " npae "]) == ("IA", "NPAE")


def test_hece_is_tf_with_the_opposite_sign():
    rng = np.random.default_rng(4)
    az, el = _sky(rng, 30)
    raw_az, raw_el = _raw_from_truth(az, el, {"IE": 3, "TF": 12}, rng, 0.5)
    data = pm.PointingData(az, el, raw_az, raw_el)
    tf = pm.fit(data, ["IE", "TF"]).model["TF"]
    hece = pm.fit(data, ["IE", "HECE"]).model["HECE"]
    assert tf == pytest.approx(-hece, abs=1e-9)
    assert tf == pytest.approx(12, abs=1)


def test_iterative_exclusion_stops_at_its_cap_and_says_so():
    rng = np.random.default_rng(21)
    az, el = _sky(rng, 20)
    raw_az, raw_el = _raw_from_truth(az, el, {"IA": 30, "IE": 10}, rng, 1.0)
    raw_el[[2, 5, 9]] += np.array([40, -35, 30]) / AS
    data = pm.PointingData(az, el, raw_az, raw_el)
    f = pm.fit(data, ["IA", "IE"], excluded={0: "bad focus"}, iterate=True, max_excluded_fraction=0.1)
    auto = [x.index for x in f.excluded if x.reason.startswith("outlier")]
    assert len(auto) == 2 and set(auto) <= {2, 5, 9}
    assert f.excluded[0].index == 0 and f.excluded[0].reason == "bad focus"
    assert any("stopped after 2 points" in w for w in f.warnings)


def test_fixed_terms_are_held_and_reported(mmt_data):
    free = pm.fit(mmt_data, ["IA", "IE", "NPAE", "AN", "AW"])
    zero = pm.fit(mmt_data, ["IA", "IE", "NPAE", "AN", "AW"], fixed={"CA": 0.0})
    assert zero.model == {**free.model, "CA": 0.0}
    held = pm.fit(mmt_data, ["IA", "IE", "NPAE", "AN", "AW"], fixed={"ca": 5.0})
    # the same as fitting what is left after the fixed term's share
    names = ["IA", "IE", "NPAE", "AN", "AW"]
    s, e = mmt_data.residuals_arcsec()
    y = np.concatenate([s, e]) - 5.0 * pm.design_matrix(["CA"], mmt_data.observed_azimuth_rad,
                                                         mmt_data.observed_elevation_rad)[:, 0]
    x, *_ = np.linalg.lstsq(pm.design_matrix(names, mmt_data.observed_azimuth_rad,
                                             mmt_data.observed_elevation_rad), y, rcond=None)
    assert np.allclose(held.values_arcsec, x, atol=1e-8)
    rep = held.to_dict()
    assert rep["terms"]["CA"] == 5.0 and rep["errors"]["CA"] is None and rep["fixed"] == ["CA"]
    assert not any("CA" in w for w in rep["warnings"])
    assert pm.refit(held, exclude=[1]).fixed == {"CA": 5.0}
    with pytest.raises(InputError) as err:
        pm.fit(mmt_data, pm.BASIC_TERMS, fixed={"CA": 1.0})
    assert err.value.field == "fixed.CA"
    with pytest.raises(InputError, match="TF and HECE"):
        pm.fit(mmt_data, ["IA", "HECE"], fixed={"TF": 1.0})


def test_points_without_labels_are_numbered_in_the_report():
    """An empty label list (as well as none) numbers the points, so the report can name each one."""
    rng = np.random.default_rng(8)
    az, el = _sky(rng, 12)
    raw_az, raw_el = _raw_from_truth(az, el, TRUTH, rng, 1.0)
    for data in (pm.PointingData(az, el, raw_az, raw_el), pm.PointingData(az, el, raw_az, raw_el, [])):
        assert data.labels == [f"point {i}" for i in range(12)]
        rep = pm.fit(data, ["IA", "IE"]).to_dict()
        assert [p["label"] for p in rep["residuals"]] == data.labels
