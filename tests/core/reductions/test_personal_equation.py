"""Campaign personal equation (paper 001 eq. 2, 3, 10) in the core and through the CLI."""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from datetime import UTC, date, datetime

import pytest
from generators import equal_altitude_truth as gen
from starcal.cli import personal_equation as cli_pe
from starcal.errors import InputError
from starcal.exchange import parse_document
from starcal.reductions.common import ReductionContext
from starcal.reductions.equal_altitude import reduce
from starcal.reductions.personal_equation import combine, correct_longitude_deg
from starcal.standards import load_rule_set
from starcal.standards.months import months_between as calendar_months

SIDEREAL = 1.00273781191135448
GRADE2 = load_rule_set(None, 2)
GRADE1 = load_rule_set(None, 1)


def _doc(tau_s: float, start: datetime, observer="Li", instrument="TS30 #1234") -> dict:
    truth = gen.with_truth(gen.Truth(), tau_s=tau_s, noise_arcsec=0.0)
    return gen.make_document(truth, [start], seed=3, n_stars=8, per_star=6,
                             options={"observer": observer, "instrument": instrument})


@pytest.fixture(scope="module")
def pre_post() -> tuple[dict, dict]:
    pre = reduce(parse_document(_doc(0.080, datetime(2024, 3, 10, 12, 30, tzinfo=UTC))), ReductionContext())
    post = reduce(parse_document(_doc(0.140, datetime(2024, 10, 2, 11, 0, tzinfo=UTC))), ReductionContext())
    return pre, post


def _report(pe: float, epoch: str, sigma=0.01, observer="A", instrument="I") -> dict:
    return {"method": "equal_altitude", "personal_equation_s": pe, "sigma_personal_equation_s": sigma,
            "epoch_utc": epoch, "observer": observer, "instrument": instrument, "passed": True}


def _check(out: dict, rule: str) -> dict:
    return next(c for c in out["checks"] if c["rule"] == rule)


def test_campaign_mean_change_and_field_correction(pre_post):
    pre, post = pre_post
    assert pre["personal_equation_s"] == pytest.approx(SIDEREAL * 0.080, abs=2e-4)
    assert post["personal_equation_s"] == pytest.approx(SIDEREAL * 0.140, abs=2e-4)
    out = combine(pre, post, GRADE2, [100.25])
    mean = (pre["personal_equation_s"] + post["personal_equation_s"]) / 2
    assert out["personal_equation_s"] == pytest.approx(mean, abs=1e-6)
    assert out["change_s"] == pytest.approx(SIDEREAL * 0.060, abs=3e-4)
    assert _check(out, "personal_equation_change_max")["passed"]  # 0.060 s ≤ 0.08 s (grade 2)
    assert not _check(combine(pre, post, GRADE1), "personal_equation_change_max")["passed"]  # > 0.06 s
    assert _check(out, "calibration_interval_max")["passed"]
    assert _check(out, "same_observer")["passed"] and _check(out, "same_instrument")["passed"]
    assert out["field_longitudes"][0]["corrected_deg"] == pytest.approx(100.25 + mean / 240.0)
    assert out["rule_set"]["name"] == "GB/T 17943-2000" and out["rule_set"]["edition"] == "2000"
    assert out["rule_set"]["grade"] == 2


def test_eq10_and_campaign_rules_at_their_boundaries():
    assert correct_longitude_deg(116.0, 0.24) == pytest.approx(116.001)
    a = _report(0.10, "2024-01-01T00:00:00Z")
    out = combine(a, _report(0.18, "2024-06-01T00:00:00Z"), GRADE2)
    assert _check(out, "personal_equation_change_max")["passed"]
    out = combine(a, _report(0.1801, "2024-06-01T00:00:00Z"), GRADE2)
    assert not _check(out, "personal_equation_change_max")["passed"] and not out["passed"]
    # 12 calendar months between the UTC dates: 2024-01-01 -> 2024-12-31 is 11 + 30/31
    ok = combine(a, _report(0.1, "2024-12-31T05:49:12Z"), GRADE2)
    assert _check(ok, "calibration_interval_max")["value"] == pytest.approx(11 + 30 / 31, abs=1e-9)
    assert _check(ok, "calibration_interval_max")["passed"]
    late = combine(a, _report(0.1, "2025-01-02T00:00:00Z"), GRADE2)
    assert _check(late, "calibration_interval_max")["value"] == pytest.approx(12 + 1 / 31, abs=1e-9)
    assert not _check(late, "calibration_interval_max")["passed"]
    other = combine(a, _report(0.1, "2024-02-01T00:00:00Z", observer="B"), GRADE2)
    assert not _check(other, "same_observer")["passed"] and _check(other, "same_instrument")["passed"]
    unknown = combine(_report(0.1, "2024-01-01T00:00:00Z", observer=None),
                      _report(0.1, "2024-02-01T00:00:00Z"), GRADE2)
    assert not any(c["rule"] == "same_observer" for c in unknown["checks"])
    assert any("observer" in w for w in unknown["warnings"])
    assert unknown["sigma_personal_equation_s"] == pytest.approx(0.01 / 2**0.5, abs=1e-6)


def test_twelve_months_is_a_calendar_interval():
    """2024-01-10 -> 2025-01-10 spans a leap day (366 days) and is 12 months: it passes."""
    pre = _report(0.1, "2024-01-10T13:05:00Z")
    for post, months, passed in (("2025-01-10T20:40:00Z", 12.0, True),   # later that day: still 12
                                 ("2025-01-11T01:00:00Z", 12 + 1 / 31, False),
                                 ("2024-02-10T00:00:00Z", 1.0, True)):
        out = combine(pre, _report(0.1, post), GRADE2)
        check = _check(out, "calibration_interval_max")
        assert check["value"] == pytest.approx(months, abs=1e-9) and check["passed"] is passed
        assert out["interval_months"] == pytest.approx(months, abs=1e-6)
    assert combine(pre, _report(0.1, "2025-01-10T20:40:00Z"), GRADE2)["interval_days"] > 366
    # month ends clamp: Jan 31 + 1 month = Feb 29 (leap year), Feb 29 + 12 months = Feb 28
    assert calendar_months(date(2024, 1, 31), date(2024, 2, 29)) == 1.0
    assert calendar_months(date(2024, 2, 29), date(2025, 2, 28)) == 12.0
    assert calendar_months(date(2024, 1, 31), date(2024, 2, 14)) == pytest.approx(14 / 29)
    assert calendar_months(date(2023, 3, 15), date(2024, 3, 14)) == pytest.approx(11 + 28 / 29)


def test_combine_refuses_what_is_not_a_calibration():
    a = _report(0.1, "2024-01-01T00:00:00Z")
    with pytest.raises(InputError) as exc:
        combine(a, {"method": "equal_altitude", "epoch_utc": "2024-02-01T00:00:00Z"}, GRADE2)
    assert exc.value.field == "POST" and "known_longitude_deg" in str(exc.value)
    with pytest.raises(InputError) as exc:
        combine(_report(0.1, "2024-05-01T00:00:00Z"), a, GRADE2)
    assert exc.value.field == "POST" and "older" in str(exc.value)
    with pytest.raises(InputError) as exc:
        combine({"method": "arc_length"}, a, GRADE2)
    assert exc.value.field == "PRE"


def test_cli_combine_reduces_observation_files(tmp_path, pre_post, capsys):
    _, post = pre_post
    pre_file = tmp_path / "pre.json"
    pre_file.write_text(json.dumps(_doc(0.080, datetime(2024, 3, 10, 12, 30, tzinfo=UTC))))
    post_file = tmp_path / "post.json"
    post_file.write_text(json.dumps(post))
    parser = argparse.ArgumentParser()
    cli_pe.register(parser.add_subparsers())
    args = parser.parse_args(["personal-equation", "combine", str(pre_file), str(post_file), "--grade", "2",
                              "--field-longitude-deg", "101.5", "--json"])
    assert args.func(args) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["change_s"] == pytest.approx(SIDEREAL * 0.060, abs=3e-4)
    assert out["rule_set"]["grade"] == 2 and out["checks"]
    args = parser.parse_args(["personal-equation", "combine", str(pre_file), str(post_file), "--grade", "1"])
    assert args.func(args) == 0
    text = capsys.readouterr().out
    assert "FAIL personal_equation_change_max" in text and "GB/T 17943-2000" in text


def test_cli_exit_status_and_message_on_bad_file(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    r = subprocess.run([sys.executable, "-m", "starcal.cli", "personal-equation", "combine", str(bad),
                        str(tmp_path / "missing.json")], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "PRE" in r.stderr and r.stdout == ""
