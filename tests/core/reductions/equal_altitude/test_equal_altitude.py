"""Equal altitude: truth recovery against an independent pyerfa-atco13 generator (docs/design.md §5)."""

from __future__ import annotations

import copy
import json
import math
from datetime import UTC, datetime

import numpy as np
import pytest
from astropy.time import Time
from generators import equal_altitude_truth as gen
from starcal.astro.eop import EopOverride, earth_orientation
from starcal.astro.places import Site, apparent_places, gast_rad, observed_places
from starcal.astro.stars import resolve_targets
from starcal.errors import InputError
from starcal.exchange import parse_document
from starcal.reductions.common import ReductionContext
from starcal.reductions.equal_altitude import (
    diurnal_aberration_beta,
    itrs_directions,
    model_altaz,
    polar_motion_shift,
    reduce,
)

SIDEREAL = 1.00273781191135448
START = datetime(2024, 3, 10, 12, 30, tzinfo=UTC)
TRUTH = gen.Truth()
NOISE_FREE = gen.with_truth(TRUTH, noise_arcsec=0.0)


def run(doc: dict) -> dict:
    return reduce(parse_document(doc), ReductionContext())


@pytest.fixture(scope="module")
def night_doc() -> dict:
    """14 stars × 12 sightings near 45°, hidden τ = 0.085 s, index error 8″, noise 1.5″."""
    return gen.make_document(TRUTH, [START], seed=11)


@pytest.fixture(scope="module")
def night_report(night_doc) -> dict:
    return run(night_doc)


@pytest.fixture(scope="module")
def clean_doc() -> dict:
    return gen.make_document(NOISE_FREE, [START], seed=11, options={"reject_sigma": 0})


def test_model_matches_atco13_at_a_trial_site(clean_doc):
    """One astropy call at the approximate site, re-viewed from another site = atco13 there."""
    doc = parse_document(clean_doc)
    stars = resolve_targets([s.target for s in doc.sightings])
    utc = Time([s.utc.replace(tzinfo=None) for s in doc.sightings], scale="utc", precision=6)
    eo = earth_orientation(utc, EopOverride(TRUTH.dut1_s, TRUTH.xp_arcsec, TRUTH.yp_arcsec))
    site0 = Site(TRUTH.latitude_deg + 0.4, TRUTH.longitude_deg - 0.5, TRUTH.height_m)
    op = observed_places(stars, utc, site0, eo=eo)
    directions = itrs_directions(op.azimuth_rad, op.elevation_unrefracted_rad, site0)
    az, el = model_altaz(directions, math.radians(TRUTH.latitude_deg), math.radians(TRUTH.longitude_deg),
                         TRUTH.height_m)
    times = [gen.parse_utc(s["utc"]) for s in clean_doc["sightings"]]
    hip = [int(s["target"].split()[1]) for s in clean_doc["sightings"]]
    az_ref, el_ref = gen.observed(hip, times, TRUTH.latitude_deg, TRUTH.longitude_deg, TRUTH, refracted=False)
    assert np.max(np.abs(el - el_ref)) / gen.AS2R < 0.001  # arcsec
    assert np.max(np.abs(np.angle(np.exp(1j * (az - az_ref))) * np.cos(el))) / gen.AS2R < 0.001


def test_model_is_the_papers_equation_1(clean_doc):
    """sin h = sin φ sin δ + cos φ cos δ cos t, t = S − α + λ on apparent places of date and GAST,
    with φ, λ referred to the CIP by the polar motion, plus diurnal aberration −β sin h sin A."""
    doc = parse_document(clean_doc)
    stars = resolve_targets([s.target for s in doc.sightings])
    utc = Time([s.utc.replace(tzinfo=None) for s in doc.sightings], scale="utc", precision=6)
    eo = earth_orientation(utc, EopOverride(TRUTH.dut1_s, TRUTH.xp_arcsec, TRUTH.yp_arcsec))
    ra, dec, _ = apparent_places(stars, utc, eo)
    gast = gast_rad(utc, eo)
    phi, lam = math.radians(TRUTH.latitude_deg), math.radians(TRUTH.longitude_deg)
    dphi, dlam = polar_motion_shift(phi, lam, TRUTH.xp_arcsec, TRUTH.yp_arcsec)
    phi_cip, lam_cip = phi + dphi * gen.AS2R, lam + dlam * gen.AS2R
    t = gast - ra + lam_cip
    h_eq1 = np.arcsin(np.sin(phi_cip) * np.sin(dec) + np.cos(phi_cip) * np.cos(dec) * np.cos(t))
    site0 = Site(TRUTH.latitude_deg + 0.3, TRUTH.longitude_deg + 0.2, TRUTH.height_m)
    op = observed_places(stars, utc, site0, eo=eo)
    az, h = model_altaz(itrs_directions(op.azimuth_rad, op.elevation_unrefracted_rad, site0),
                        phi, lam, TRUTH.height_m)
    beta = diurnal_aberration_beta(phi, TRUTH.height_m)
    assert beta * np.sin(h).max() / gen.AS2R > 0.15  # diurnal aberration matters (0.17" in elevation here)
    assert np.max(np.abs(h - (h_eq1 - beta * np.sin(h) * np.sin(az)))) / gen.AS2R < 0.002


@pytest.mark.parametrize("latitude_deg", [0.0, 40.0, 55.0])
def test_leaving_diurnal_aberration_out_biases_longitude_by_omega_a_over_c_sin_h(latitude_deg, monkeypatch):
    """Eq. 1 without diurnal aberration: Δλ = (ωa/c)·sin h, 0.320" × sin 45° = 0.0151 s at any latitude
    (the elevation shift β sin h sin A, β = (ωa/c) cos φ, over ∂h/∂λ = cos φ sin A)."""
    from starcal.reductions.common import prepare
    from starcal.reductions.equal_altitude import model as ea_model
    from starcal.reductions.equal_altitude import solve_group
    from starcal.reductions.equal_altitude.groups import star_keys

    truth = gen.with_truth(NOISE_FREE, latitude_deg=latitude_deg)
    doc = parse_document(gen.make_document(truth, [START], seed=1, n_stars=12))
    r = prepare(doc, ReductionContext(), need_utc=True)
    site0 = Site(doc.site.latitude_deg, doc.site.longitude_deg, doc.site.height_m)
    op = observed_places(r.stars, r.utc, site0, eo=r.eo)
    args = (itrs_directions(op.azimuth_rad, op.elevation_unrefracted_rad, site0), r.elevation_rad,
            r.refraction_rad, star_keys(r), math.radians(site0.latitude_deg),
            math.radians(site0.longitude_deg), site0.height_m)
    with_aberration = solve_group(*args, reject_sigma=0)
    monkeypatch.setattr(ea_model, "diurnal_aberration_beta", lambda *_: 0.0)
    without = solve_group(*args, reject_sigma=0)
    bias_s = math.degrees(with_aberration.longitude_rad - without.longitude_rad) * 240.0
    omega_a_over_c_arcsec = 7.292115e-5 * 6378137.0 / 299792458.0 / gen.AS2R  # 0.3200"
    want_s = omega_a_over_c_arcsec * np.mean(np.sin(r.elevation_rad)) / 15.0
    assert bias_s == pytest.approx(want_s, abs=3e-4) and want_s == pytest.approx(0.0151, abs=5e-4)


def test_noise_free_recovers_truth_exactly(clean_doc):
    rep = run(clean_doc)
    g = rep["groups"][0]
    assert abs(g["latitude_deg"] - TRUTH.latitude_deg) * 3600 < 1e-3
    assert abs(rep["personal_equation_s"] - SIDEREAL * TRUTH.tau_s) < 1e-4
    assert abs(g["altitude_term_arcsec"] - TRUTH.index_error_arcsec) < 0.01
    assert g["unit_weight_rms_arcsec"] < 1e-3


def test_personal_equation_recovered_within_formal_error(night_doc, night_report):
    rep = night_report
    g = rep["groups"][0]
    sigma = rep["sigma_personal_equation_s"]
    assert sigma == pytest.approx(g["sigma_longitude_s"])
    assert 0.005 < sigma < 0.04
    assert abs(rep["personal_equation_s"] - SIDEREAL * TRUTH.tau_s) < 3 * sigma
    assert abs(rep["latitude_difference_arcsec"]) < 3 * g["sigma_latitude_arcsec"]
    # against a plain Gauss-Newton on atco13, with the same readings (the rejected ones left out)
    kept = copy.deepcopy(night_doc)
    rejected = {r["index"] for r in g["rejected"]}
    kept["sightings"] = [s for i, s in enumerate(kept["sightings"]) if i not in rejected]
    plain = gen.plain_gauss_newton(kept, TRUTH)
    pe_plain = (TRUTH.longitude_deg - plain["longitude_deg"]) * 240.0
    assert abs(rep["personal_equation_s"] - pe_plain) < 0.25 * sigma
    assert abs(g["latitude_deg"] - plain["latitude_deg"]) * 3600 < 0.25 * g["sigma_latitude_arcsec"]
    assert g["sigma_longitude_s"] == pytest.approx(plain["sigma_longitude_s"], rel=0.02)
    assert g["unit_weight_rms_arcsec"] == pytest.approx(1.5, rel=0.2)
    assert abs(g["altitude_term_arcsec"] - TRUTH.index_error_arcsec) < 4 * g["sigma_altitude_term_arcsec"]


def test_group_report_keys_and_bookkeeping(night_report):
    rep = night_report
    for key in ("latitude_deg", "longitude_deg", "sigma_latitude_arcsec", "sigma_longitude_s",
                "unit_weight_rms_arcsec", "personal_equation_s", "sigma_personal_equation_s",
                "checks", "warnings", "provenance", "rule_set"):
        assert key in rep
    g = rep["groups"][0]
    assert g["n_stars"] == 14 and g["n_sightings_total"] == 168
    assert g["n_sightings"] == 168 - len(g["rejected"])
    assert sum(g["stars_per_quadrant"].values()) == 14
    assert all(v >= 2 for v in g["stars_per_quadrant"].values())
    assert len(g["stars"]) == 14 and all(abs(s["mean_residual_arcsec"]) < 2.0 for s in g["stars"])
    assert rep["rule_set"]["name"] == "GB/T 17943-2000" and rep["rule_set"]["edition"] == "2000"
    assert rep["provenance"]["eop"]["source"] == "override"
    for c in rep["checks"]:
        assert set(c) >= {"rule", "value", "limit", "unit", "passed"}


def test_blunders_are_rejected_with_reason_and_flagged_when_too_many(night_doc):
    doc = gen.make_document(TRUTH, [START], seed=11, blunders={5: 15.0, 40: -12.0})
    g = run(doc)["groups"][0]
    idx = {r["index"] for r in g["rejected"]}
    assert {5, 40} <= idx
    r5 = next(r for r in g["rejected"] if r["index"] == 5)
    assert r5["residual_arcsec"] > 12.0 and "m0" in r5["reason"]
    assert r5["target"] == doc["sightings"][5]["target"]
    assert not g["flagged"]
    # more than 1/5 of the group bad: every rejection listed, group flagged, rule failed
    many = {i: (30.0 if i % 2 else -30.0) for i in range(0, 168, 4)}  # 42 of 168 = 25 %
    rep = run(gen.make_document(TRUTH, [START], seed=11, blunders=many))
    g = rep["groups"][0]
    assert g["flagged"] and len(g["rejected"]) > 168 / 5
    assert set(many) <= {r["index"] for r in g["rejected"]}
    check = next(c for c in rep["checks"] if c["rule"] == "group_rejected_fraction_max")
    assert not check["passed"] and check["value"] > 0.2
    assert any("1/5" in w for w in rep["warnings"])


def test_eop_override_dut1_moves_longitude_by_the_same_time(clean_doc):
    base = run(clean_doc)
    shifted = copy.deepcopy(clean_doc)
    shifted["eop"]["dut1_s"] += 0.1
    moved = run(shifted)
    dlon_s = (moved["longitude_deg"] - base["longitude_deg"]) * 240.0
    assert dlon_s == pytest.approx(-0.1 * SIDEREAL, abs=2e-4)
    assert moved["latitude_deg"] == pytest.approx(base["latitude_deg"], abs=0.01 / 3600)


def test_polar_motion_sign_against_erfa():
    """Readings made by atco13 with large (xp, yp): reduced with them → truth; reduced without
    them → coordinates referred to the CIP, shifted by the classic formula with ERFA's signs."""
    truth = gen.with_truth(NOISE_FREE, xp_arcsec=0.9, yp_arcsec=0.7, tau_s=0.0)
    doc = gen.make_document(truth, [START], seed=5, options={"reject_sigma": 0})
    with_pm = run(doc)
    assert abs(with_pm["latitude_deg"] - truth.latitude_deg) * 3600 < 1e-3
    assert abs(with_pm["longitude_deg"] - truth.longitude_deg) * 3600 < 2e-3
    no_pm = copy.deepcopy(doc)
    no_pm["eop"].update(xp_arcsec=0.0, yp_arcsec=0.0)
    inst = run(no_pm)
    dphi, dlam = polar_motion_shift(math.radians(truth.latitude_deg), math.radians(truth.longitude_deg),
                                    truth.xp_arcsec, truth.yp_arcsec)
    reduction = with_pm["point"]["polar_motion"]
    assert reduction["reduction_latitude_arcsec"] == pytest.approx(-dphi, abs=1e-4)
    assert reduction["reduction_longitude_s"] == pytest.approx(-dlam / 15, abs=1e-5)
    assert abs(dphi) > 0.5 and abs(dlam) > 0.3  # big enough that a wrong sign cannot pass
    assert (inst["latitude_deg"] - with_pm["latitude_deg"]) * 3600 == pytest.approx(dphi, abs=0.005)
    assert (inst["longitude_deg"] - with_pm["longitude_deg"]) * 3600 == pytest.approx(dlam, abs=0.005)


def test_refraction_scale_option_solves_a_wrong_refraction():
    """Readings refracted 3 % more than the stated meteo says, at 30° and 60° in one group."""
    truth = gen.with_truth(NOISE_FREE, pressure_hpa=1005.0 * 1.03)
    low = gen.make_document(truth, [START], seed=11, altitude_deg=30.0, n_stars=8)
    high = gen.make_document(truth, [START], seed=12, altitude_deg=60.0, n_stars=8)
    doc = low
    doc["sightings"] += high["sightings"]
    doc["options"] = {"reject_sigma": 0, "refraction_scale": True}
    for s in doc["sightings"]:
        s["pressure_hpa"] = 1005.0
    g = run(doc)["groups"][0]
    assert g["refraction_scale"] == pytest.approx(0.03, abs=0.001)
    assert abs(g["latitude_deg"] - truth.latitude_deg) * 3600 < 0.01
    doc["options"]["refraction_scale"] = False
    plain = run(doc)["groups"][0]
    assert "refraction_scale" not in plain
    assert not g["flagged"] and abs(g["correlation_altitude_term_refraction_scale"]) < 0.99
    # at one altitude the scale and the altitude term cannot be separated: said, not hidden
    one = gen.make_document(NOISE_FREE, [START], seed=11, n_stars=8,
                            options={"reject_sigma": 0, "refraction_scale": True})
    rep = run(one)
    assert rep["groups"][0]["flagged"] and any("two altitudes" in w for w in rep["warnings"])
    assert plain["unit_weight_rms_arcsec"] > 0.3  # the unmodelled scale shows in the residuals


def test_point_result_over_groups_and_nights():
    starts = [datetime(2024, 3, d, h, m, tzinfo=UTC) for d in (10, 12, 14) for h, m in ((12, 0), (13, 10))]
    starts.append(datetime(2024, 3, 14, 14, 20, tzinfo=UTC))
    doc = gen.make_document(TRUTH, starts, seed=22)
    rep = run(doc)
    point = rep["point"]
    assert rep["n_groups"] == 7 and point["n_groups_used"] == 7
    lon = np.array([g["longitude_deg"] for g in rep["groups"]])
    lat = np.array([g["latitude_deg"] for g in rep["groups"]])
    assert rep["longitude_deg"] == pytest.approx(lon.mean(), abs=1e-12)
    v = (lon - lon.mean()) * 240.0
    assert rep["sigma_longitude_s"] == pytest.approx(math.sqrt((v**2).sum() / (7 * 6)), abs=1e-6)
    assert [d["longitude_s"] for d in point["deviations"]] == pytest.approx(v, abs=1e-5)
    pe = np.array([g["personal_equation_s"] for g in rep["groups"]])
    assert pe.mean() == pytest.approx(rep["personal_equation_s"], abs=1e-5)
    assert rep["sigma_latitude_arcsec"] == pytest.approx(
        math.sqrt((((lat - lat.mean()) * 3600) ** 2).sum() / 42), abs=1e-4)
    # paper eq. 7-8 limits for n = 7 (grade 2, m_group = 0.04 s)
    assert round(point["difference_limits"]["k2"]["longitude_s"], 3) == 0.086
    assert round(point["difference_limits"]["k3"]["longitude_s"], 3) == 0.128
    assert point["nights"] == {"2024-03-10": 2, "2024-03-12": 2, "2024-03-14": 3}
    # eq. 9 from 7 groups is a rough estimate of the error: compare with the formal one as well
    assert abs(rep["personal_equation_s"] - SIDEREAL * TRUTH.tau_s) < 3 * point["formal_sigma_longitude_s"]
    assert 0.3 < rep["sigma_longitude_s"] / point["formal_sigma_longitude_s"] < 2.0
    rules = {c["rule"] for c in rep["checks"]}
    assert {"nights_min", "groups_min", "groups_per_night_max", "point_sigma_longitude_max",
            "group_deviation_longitude_max", "rejected_groups_fraction_max"} <= rules
    nights = next(c for c in rep["checks"] if c["rule"] == "nights_min")
    assert nights["value"] == 3 and nights["passed"]
    groups_min = next(c for c in rep["checks"] if c["rule"] == "groups_min")
    assert groups_min["value"] == 7 and groups_min["passed"]  # grade 2 needs 6
    grade1 = copy.deepcopy(doc)
    grade1["options"]["grade"] = 1
    rep1 = run(grade1)
    g1 = next(c for c in rep1["checks"] if c["rule"] == "groups_min")
    assert g1["limit"] == 12 and not g1["passed"] and not rep1["passed"]
    assert rep1["point"]["difference_limits"]["m_group_longitude_s"] == 0.02


def test_standard_rules_are_checks_not_errors(night_doc):
    """Too few stars or a group over an hour is a failed check, not bad input."""
    doc = copy.deepcopy(night_doc)
    keep = {s["target"] for s in doc["sightings"]}
    keep = sorted(keep)[:5]
    doc["sightings"] = [s for s in doc["sightings"] if s["target"] in keep]
    rep = run(doc)
    stars = next(c for c in rep["checks"] if c["rule"] == "stars_per_group_min")
    assert stars["value"] == 5 and not stars["passed"] and not rep["passed"]


def test_relaxed_m0_only_when_asked(night_doc):
    noisy = gen.make_document(gen.with_truth(TRUTH, noise_arcsec=2.75), [START], seed=11)
    rep = run(noisy)
    m0 = next(c for c in rep["checks"] if c["rule"] == "unit_weight_rms_max")
    assert m0["limit"] == 2.5 and "relaxed" not in m0 and not rep["rule_set"]["relaxed_m0"]
    noisy["options"]["relaxed_m0"] = True
    rep = run(noisy)
    m0r = next(c for c in rep["checks"] if c["rule"] == "unit_weight_rms_max")
    assert m0r["limit"] == 3.0 and m0r["relaxed"] and rep["rule_set"]["relaxed_m0"]
    assert rep["rule_set"]["relaxed"] and "3" in rep["rule_set"]["relaxed"][0]
    assert 2.5 < m0r["value"] < 3.0 and m0r["passed"] and not m0["passed"]


def _fields(exc: pytest.ExceptionInfo) -> set[str]:
    return {p.field for p in exc.value.problems}


def test_bad_input_names_the_field(night_doc):
    two_stars = copy.deepcopy(night_doc)
    targets = sorted({s["target"] for s in two_stars["sightings"]})[:2]
    two_stars["sightings"] = [s for s in two_stars["sightings"] if s["target"] in targets]
    with pytest.raises(InputError, match="at least 3 stars") as exc:
        run(two_stars)
    assert _fields(exc) == {"sightings[0].group"}

    no_site = copy.deepcopy(night_doc)
    del no_site["site"]
    with pytest.raises(InputError, match="approximate site") as exc:
        run(no_site)
    assert _fields(exc) == {"site"}

    days = copy.deepcopy(night_doc)
    days["sightings"][100]["utc"] = "2024-03-13T12:40:00Z"
    with pytest.raises(InputError, match="days apart") as exc:
        run(days)

    unknown = copy.deepcopy(night_doc)
    unknown["sightings"][7]["target"] = "Betelgeusx"
    with pytest.raises(InputError) as exc:
        run(unknown)
    assert _fields(exc) == {"sightings[7].target"}

    no_time = copy.deepcopy(night_doc)
    no_time["sightings"][3]["utc"] = None
    with pytest.raises(InputError) as exc:
        run(no_time)
    assert _fields(exc) == {"sightings[3].utc"}

    bad_opt = copy.deepcopy(night_doc)
    bad_opt["options"] = {"grade": 3, "rejct_sigma": 2}
    with pytest.raises(InputError) as exc:
        run(bad_opt)
    assert _fields(exc) == {"options.grade", "options.rejct_sigma"}

    mixed = copy.deepcopy(night_doc)
    mixed["sightings"][9]["group"] = None
    with pytest.raises(InputError) as exc:
        run(mixed)
    assert _fields(exc) == {"sightings[9].group"}


def test_excluded_and_skipped_sightings_are_left_out(night_doc):
    doc = copy.deepcopy(night_doc)
    doc["sightings"][2]["excluded"] = True
    doc["sightings"][4]["target"] = "Betelgeusx"
    doc["options"]["skip_bad_sightings"] = True
    rep = run(doc)
    assert rep["n_sightings"] == 166
    assert [s["sighting"] for s in rep["skipped"]] == [4]
    assert rep["skipped"][0]["field"] == "sightings[4].target"
    # a sighting the parse refuses (elevation out of range) is skipped too; indices stay the document's
    doc["sightings"][0]["elevation_deg"] = 123.0
    doc["sightings"][50]["elevation_deg"] += 20.0 / 3600.0
    rep = reduce(parse_document(doc, skip_bad=True), ReductionContext())
    assert [s["sighting"] for s in rep["skipped"]] == [0, 4]
    rejected = [r["index"] for g in rep["groups"] for r in g["rejected"]]
    assert 50 in rejected
    assert all(doc["sightings"][i]["target"] == t for i, t in
               zip(rejected, [r["target"] for g in rep["groups"] for r in g["rejected"]], strict=True))


def test_eop_from_tables_without_override_is_named(night_doc):
    doc = copy.deepcopy(night_doc)
    del doc["eop"]
    rep = run(doc)
    eop = rep["provenance"]["eop"]
    assert eop["source"] != "override" and eop["sources"] and not eop["out_of_range"]
    # a night past the end of every table: the edge value is used and the report says so
    late = gen.make_document(TRUTH, [datetime(2028, 3, 10, 12, 30, tzinfo=UTC)], seed=2, n_stars=8,
                             per_star=6, eop_override=False)
    rep = run(late)
    assert rep["provenance"]["eop"]["out_of_range"]
    assert any("Earth-orientation" in w and "longitude" in w for w in rep["warnings"])


def test_starcal_reduce_cli(tmp_path, night_doc, capsys):
    from starcal.cli import main

    path = tmp_path / "night.json"
    path.write_text(json.dumps(night_doc))
    assert main(["reduce", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["method"] == "equal_altitude"
    assert abs(out["personal_equation_s"] - SIDEREAL * TRUTH.tau_s) < 3 * out["sigma_personal_equation_s"]
    bad = copy.deepcopy(night_doc)
    bad["sightings"] = [s for s in bad["sightings"] if s["target"] == bad["sightings"][0]["target"]]
    path.write_text(json.dumps(bad))
    assert main(["reduce", str(path), "--json"]) == 2
    err = capsys.readouterr().err
    assert "sightings[0].group" in err and "at least 3 stars" in err
