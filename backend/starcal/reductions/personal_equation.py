"""Personal equation (人仪差) of an observer and instrument, and campaigns (paper 001 §3, docs/design.md §1e).

At a base point of known longitude: dλ = λ_known − λ_measured in seconds of time (eq. 2),
from an equal-altitude report (:mod:`.equal_altitude`). Before and after a field campaign the
same observer calibrates with the same instrument; the campaign uses the mean
dλ = (dλ₁ + dλ₂)/2 (eq. 3) and field longitudes become λ_obs + dλ (eq. 10). The change
|dλ₁ − dλ₂| and the time between the calibrations are checked against the rule set; the
"12 months" of the standard are calendar months between the UTC dates of the two epochs
(2024-01-10 → 2025-01-10 is 12 months, a leap day or not).
"""

from __future__ import annotations

import math
from datetime import UTC, datetime

from ..errors import InputError
from ..standards import RuleSet
from ..standards.months import months_between


def _epoch(report: dict, field: str) -> datetime:
    value = report.get("epoch_utc") or report.get("last_utc")
    if not isinstance(value, str):
        raise InputError.of("personal_equation.no_epoch", field)
    try:
        return datetime.fromisoformat(value.replace("Z", "+00:00"))
    except ValueError:
        raise InputError.of("personal_equation.epoch_format", field, value=value) from None


def _calibration(report: dict, field: str) -> dict:
    if not isinstance(report, dict) or report.get("method") != "equal_altitude":
        raise InputError.of("personal_equation.not_equal_altitude", field)
    pe = report.get("personal_equation_s")
    if not isinstance(pe, int | float) or isinstance(pe, bool):
        raise InputError.of("personal_equation.no_personal_equation", field)
    sigma = report.get("sigma_personal_equation_s", report.get("sigma_longitude_s"))
    return {
        "personal_equation_s": float(pe),
        "sigma_personal_equation_s": float(sigma) if isinstance(sigma, int | float) else None,
        "epoch_utc": _epoch(report, field).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "observer": report.get("observer"),
        "instrument": report.get("instrument"),
        "known_longitude_deg": report.get("known_longitude_deg"),
        "longitude_deg": report.get("longitude_deg"),
        "n_groups": report.get("n_groups"),
        "passed": report.get("passed"),
        "rule_set": report.get("rule_set"),
        "_epoch": _epoch(report, field),
    }


def correct_longitude_deg(longitude_obs_deg: float, personal_equation_s: float) -> float:
    """Eq. 10: λ = λ_obs + dλ (dλ in seconds of time, 1 s = 15″)."""
    return float(longitude_obs_deg) + personal_equation_s / 240.0


def combine(
    pre: dict,
    post: dict,
    rule_set: RuleSet,
    field_longitudes_deg: list[float] | None = None,
) -> dict:
    """Campaign personal equation from the pre- and post-campaign reports (eq. 3) with checks."""
    a = _calibration(pre, "PRE")
    b = _calibration(post, "POST")
    if b["_epoch"] < a["_epoch"]:
        raise InputError.of("personal_equation.post_before_pre",
                            "POST",
                            epoch_utc=b['epoch_utc'],
                            epoch_utc_2=a['epoch_utc'])
    warnings: list[str] = []
    mean = (a["personal_equation_s"] + b["personal_equation_s"]) / 2.0
    change = b["personal_equation_s"] - a["personal_equation_s"]
    sigma = None
    if a["sigma_personal_equation_s"] is not None and b["sigma_personal_equation_s"] is not None:
        sigma = math.hypot(a["sigma_personal_equation_s"], b["sigma_personal_equation_s"]) / 2.0
    interval_days = (b["_epoch"] - a["_epoch"]).total_seconds() / 86400.0
    months = months_between(a["_epoch"].astimezone(UTC), b["_epoch"].astimezone(UTC))
    values = {
        "abs_change_s": abs(change),
        "interval_months": months,
    }
    for who in ("observer", "instrument"):
        if a[who] is not None and b[who] is not None:
            values[who] = b[who]
            values[f"pre_{who}"] = a[who]
        else:
            warnings.append(
                f"the {who} is not recorded in both reports (option {who!r}): the standard requires "
                f"the same {who} before and after; not checked")
    for name, cal in (("PRE", a), ("POST", b)):
        if cal["passed"] is False:
            warnings.append(f"{name} fails some checks of its own report: see its checks")
        rs = cal["rule_set"]
        if isinstance(rs, dict) and (rs.get("name"), rs.get("grade")) != (rule_set.name, rule_set.grade):
            warnings.append(
                f"{name} was checked against {rs.get('name')} grade {rs.get('grade')}, the campaign "
                f"against {rule_set.name} grade {rule_set.grade}")
    checks = rule_set.evaluate("campaign", values)
    out = {
        "personal_equation_s": round(mean, 6),
        "sigma_personal_equation_s": round(sigma, 6) if sigma is not None else None,
        "change_s": round(change, 6),
        "interval_days": round(interval_days, 4),
        "interval_months": round(months, 6),
        "interval_rule": "calendar months between the UTC dates of the two epochs",
        "pre": {k: v for k, v in a.items() if not k.startswith("_")},
        "post": {k: v for k, v in b.items() if not k.startswith("_")},
        "formula": "(dλ1 + dλ2) / 2 (eq. 3); corrected longitude = λ_obs + dλ (eq. 10)",
        "rule_set": rule_set.describe(),
        "checks": checks,
        "passed": all(c["passed"] for c in checks),
        "warnings": warnings,
    }
    if field_longitudes_deg:
        out["field_longitudes"] = [
            {"observed_deg": float(x), "corrected_deg": correct_longitude_deg(x, mean)}
            for x in field_longitudes_deg
        ]
    return out
