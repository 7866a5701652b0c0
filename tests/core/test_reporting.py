"""Control-chart limits, calibration validity and the personal-equation change band."""

from __future__ import annotations

from datetime import UTC, datetime

import numpy as np
import pytest
from starcal import reporting


def test_control_limits_match_numpy():
    rng = np.random.default_rng(7)
    xs = rng.normal(0.05, 0.02, 40)
    lim = reporting.control_limits(xs.tolist() + [float("nan"), None])
    assert lim.n == 40
    assert lim.mean == pytest.approx(xs.mean(), abs=1e-15)
    assert lim.sigma == pytest.approx(xs.std(ddof=1), rel=1e-12)
    assert lim.upper_3sigma - lim.lower_3sigma == pytest.approx(6 * xs.std(ddof=1), rel=1e-12)
    assert lim.upper_2sigma == pytest.approx(xs.mean() + 2 * xs.std(ddof=1), rel=1e-12)


def test_too_few_values_give_no_limits():
    assert reporting.control_limits([1.0]).sigma is None
    assert reporting.control_limits([]).mean is None


def test_months_are_calendar_months():
    assert reporting.add_months(datetime(2024, 3, 1, 21, 5), 12) == datetime(2025, 3, 1, 21, 5)
    assert reporting.add_months(datetime(2024, 1, 31), 1) == datetime(2024, 2, 29)  # clamped
    assert reporting.add_months(datetime(2024, 2, 29), 12) == datetime(2025, 2, 28)
    assert reporting.months_between(datetime(2024, 1, 10), datetime(2025, 1, 10, 23)) == 12.0
    one_day_late = reporting.months_between(datetime(2024, 1, 10), datetime(2025, 1, 11))
    assert one_day_late == pytest.approx(12 + 1 / 31)
    assert reporting.months_between(datetime(2000, 1, 1), datetime(2400, 1, 1)) == 4800.0


def test_validity_states_flip_at_their_boundaries():
    cal = datetime(2025, 6, 1, 21, 0, tzinfo=UTC)
    exp = datetime(2026, 6, 1, 21, 0, tzinfo=UTC)  # 12 calendar months on
    assert reporting.validity(cal, datetime(2026, 4, 1, tzinfo=UTC), 12).status == "valid"
    v = reporting.validity(cal, datetime(2026, 5, 20, tzinfo=UTC), 12, warn_days=30)
    assert v.status == "expiring" and v.expires_at == exp and "expires in" in v.warning
    v = reporting.validity(cal, datetime(2026, 6, 2, 6, tzinfo=UTC), 12)
    assert v.status == "expired" and v.days_left < 0
    assert reporting.validity(cal, exp, 12).status == "expiring"


def test_change_band_and_interval():
    a, b = datetime(2025, 3, 1), datetime(2025, 10, 1)
    ok = reporting.change(0.081, 0.131, a, b, limit_s=0.06, max_months=12)
    assert ok.change_s == pytest.approx(0.05) and ok.passed and ok.mean_s == pytest.approx(0.106)
    bad = reporting.change(0.081, 0.142, a, b, limit_s=0.06, max_months=12)
    assert not bad.passed_change and not bad.passed
    late = reporting.change(0.08, 0.08, a, datetime(2026, 3, 2), limit_s=0.06, max_months=12)
    assert late.passed_change and not late.passed_interval and late.months_apart > 12
    edge = reporting.change(0.08, 0.08, a, datetime(2026, 3, 1, 23), limit_s=0.06, max_months=12)
    assert edge.passed_interval and edge.months_apart == 12.0  # same date, a year on
    chs = reporting.adjacent_changes([(b, 0.1), (a, 0.05), (datetime(2026, 1, 1), 0.2)], 0.08, 12)
    assert [round(c.change_s, 3) for c in chs] == [0.05, 0.1]
    assert [c.passed for c in chs] == [True, False]
