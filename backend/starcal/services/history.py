"""History statistics of the supervisor review: per instrument and per observer, over time.

The rows (each counted session with its newest reduction's numbers) come from
:mod:`starcal.db.history`. The personal-equation change band and the 12-month validity come
from :mod:`starcal.reporting` with the limits of the rule set (:mod:`starcal.standards`).

Each session gets two separate verdicts:

- ``spec`` (*in specification*): against the instrument's own limits (arc length |Δ| and σ,
  time-angle RMS, the personal-equation rule set and grade; :class:`Instrument` columns);
- ``control`` (*in statistical control*): against robust limits (median, 1.4826·MAD) of the
  *other* approved sessions of the same instrument and quantity (personal equation: the same
  observer and instrument), never the session itself (:mod:`starcal.standards.control`);
  ``not_enough_history`` below ``min_reference`` of them.

``limits`` (mean ± 2σ/3σ of the shown sessions) stays as a description of the series only.
"""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from datetime import UTC, datetime

from sqlalchemy.orm import Session

from .. import methods, reporting
from ..db import history as q
from ..db.history import (  # noqa: F401  (the history API in one place)
    CACHE,
    DEFAULT_STATUSES,
    Filters,
    Row,
    instrument_limits,
    load_rows,
    names,
    warm_cache,
)
from ..db.models import SESSION_STATUSES
from ..db.sessions import get_session
from ..standards import DEFAULT_RULE_SET, RuleSet, load_rule_set
from ..standards import control as robust
from .errors import ApiError

__all__ = ["CACHE", "DEFAULT_STATUSES", "Filters", "Row", "load_rows", "names", "warm_cache"]

#: the methods judged per pointing series, and those whose results are personal equations
POINTING_METHODS = methods.of_kind("pointing")
PE_METHODS = q.PE_METHODS

# --- rule-set limits -------------------------------------------------------------------------

@dataclass(frozen=True)
class PeRules:
    grade: int
    change_limit_s: float
    validity_months: int
    source: str


def pe_rules(grade: int | None, rule_set: str | None = None) -> PeRules:
    """The change band (``personal_equation_change_max``) and the validity
    (``calibration_interval_max``) of a grade, from the rule set; grade 2 when none is known."""
    rs = load_rule_set(rule_set or DEFAULT_RULE_SET, grade if grade in (1, 2) else 2)
    change_rule = rs.rule("personal_equation_change_max")
    interval_rule = rs.rule("calibration_interval_max")
    return PeRules(rs.grade, float(change_rule.limit), int(interval_rule.limit),
                   f"{rs.name} grade {rs.grade}: {change_rule.id}, {interval_rule.id}")



# --- verdicts: in specification, in statistical control --------------------------------------

#: quantity: (method, value key, sigma key, n key), from the registry's pointing series
_POINTING_QUANTITIES = {quantity: (method, ser.value_key, ser.sigma_key, ser.n_key)
                        for quantity, (method, ser) in methods.pointing_series().items()}
#: the instrument columns that limit each quantity: (|value| limit, σ limit, RMS limit)
_SPEC_COLUMNS = {quantity: (ser.abs_limit_column, ser.sigma_limit_column, ser.rms_limit_column)
                 for quantity, (_method, ser) in methods.pointing_series().items()}


def rms_about_zero(mean: float | None, sigma: float | None, n) -> float | None:
    """RMS of n residuals about zero from their mean and sample σ: √(mean² + σ²·(n−1)/n)."""
    if mean is None or n is None or n < 1:
        return None
    var = 0.0 if n < 2 or sigma is None else sigma * sigma * (n - 1) / n
    return math.sqrt(mean * mean + var)


def pointing_spec(quantity: str, value: float, sigma: float | None, n, limits: dict | None) -> dict:
    """``{spec, spec_failed, rms_arcsec?}`` of one session's quantity against the instrument's limits.

    ``spec``: ``in``, ``out``, ``unknown`` (a limited number is missing) or ``no_limits``.
    """
    abs_col, sigma_col, rms_col = _SPEC_COLUMNS[quantity]
    limits = limits or {}
    checks: list[tuple[str, float | None, float]] = []
    out: dict = {}
    if abs_col and limits.get(abs_col) is not None:
        checks.append(("pointing_error", abs(value), limits[abs_col]))
    if sigma_col and limits.get(sigma_col) is not None:
        checks.append(("sigma", sigma, limits[sigma_col]))
    if rms_col:
        rms = rms_about_zero(value, sigma, n)
        out["rms_arcsec"] = rms
        if limits.get(rms_col) is not None:
            checks.append(("rms", rms, limits[rms_col]))
    failed = [code for code, v, lim in checks if v is not None and v > lim]
    if not checks:
        verdict = "no_limits"
    elif failed:
        verdict = "out"
    elif any(v is None for _, v, _ in checks):
        verdict = "unknown"
    else:
        verdict = "in"
    out.update(spec=verdict, spec_failed=failed)
    return out


def spec_limits_of(quantity: str, limits: dict | None) -> dict:
    abs_col, sigma_col, rms_col = _SPEC_COLUMNS[quantity]
    limits = limits or {}
    return {"pointing_error_max_arcsec": limits.get(abs_col) if abs_col else None,
            "sigma_max_arcsec": limits.get(sigma_col) if sigma_col else None,
            "rms_max_arcsec": limits.get(rms_col) if rms_col else None}


class ControlReference:
    """Reference values (approved sessions) of one series and each judged session's limits."""

    def __init__(self, ref: dict[int, float], min_reference: int, all_points: bool):
        self.ref, self.min_reference = ref, min_reference
        self.whole = robust.robust_limits(ref.values(), min_reference)
        self._loo: dict[int, robust.RobustLimits] = {}
        if all_points and ref:
            ids = list(ref)
            loo = robust.leave_one_out([ref[i] for i in ids], [True] * len(ids), min_reference)
            self._loo = dict(zip(ids, loo, strict=True))

    def limits(self, session_id: int) -> robust.RobustLimits:
        """Limits from the reference without ``session_id``."""
        if session_id not in self.ref:
            return self.whole
        if session_id not in self._loo:
            self._loo[session_id] = robust.robust_limits(
                [v for k, v in self.ref.items() if k != session_id], self.min_reference)
        return self._loo[session_id]

    def judge(self, session_id: int, value: float) -> dict:
        lim = self.limits(session_id)
        z = robust.z_score(value, lim)
        return {"control": robust.classify(value, lim), "control_n": lim.n,
                "control_z": None if z is None else round(z, 3)}


# --- computations on rows --------------------------------------------------------------------


def _point(r: Row, value: float, sigma: float | None, n, verdicts: dict) -> dict:
    return {"session_id": r.session_id, "at": r.at.isoformat(), "status": r.status,
            "observer_id": r.observer_id, "site_id": r.site_id, "reduction_version": r.version,
            "grade": r.grade, "value_arcsec": value, "sigma_arcsec": sigma,
            "n": int(n) if n is not None else None, **verdicts}


def pointing_series(rows: Sequence[Row], with_points: bool = True, ref_rows: Sequence[Row] = (),
                    limits_by_instrument: dict[int, dict] | None = None,
                    min_reference: int = robust.DEFAULT_MIN_REFERENCE) -> list[dict]:
    """Per instrument and quantity: Δ and σ per session with both verdicts.

    ``ref_rows``: the approved sessions the control limits come from (default: the approved
    ones among ``rows``). Without ``with_points`` only the latest point is built (the summary).
    """
    def by_group(rs: Iterable[Row]) -> dict[tuple, list[Row]]:
        grouped: dict[tuple, list[Row]] = defaultdict(list)
        for r in rs:
            for quantity, (method, vkey, _skey, _nkey) in _POINTING_QUANTITIES.items():
                if r.method == method and r.values.get(vkey) is not None:
                    grouped[(r.instrument_id, quantity)].append(r)
        return grouped

    grouped = by_group(rows)
    refs = by_group(ref_rows or [r for r in rows if r.status == "approved"])
    limits_by_instrument = limits_by_instrument or {}
    out = []
    for (instrument_id, quantity), rs in sorted(grouped.items(), key=lambda kv: (kv[0][0] or 0, kv[0][1])):
        _method, vkey, skey, nkey = _POINTING_QUANTITIES[quantity]
        ref_values = {r.session_id: r.values[vkey] for r in refs.get((instrument_id, quantity), [])}
        ref = ControlReference(ref_values, min_reference, with_points)
        ins_limits = limits_by_instrument.get(instrument_id)
        values = [r.values[vkey] for r in rs]
        sigmas = [r.values.get(skey) for r in rs]
        series = {"instrument_id": instrument_id, "quantity": quantity, "method": _method, "n": len(rs),
                  "limits": reporting.control_limits(values).to_dict(),
                  "sigma_limits": reporting.control_limits(sigmas).to_dict(),
                  "control_limits": ref.whole.to_dict(), "spec_limits": spec_limits_of(quantity, ins_limits)}

        judged = zip(rs, values, sigmas, strict=True) if with_points else [(rs[-1], values[-1], sigmas[-1])]
        pts = [_point(r, v, sg, r.values.get(nkey), {**ref.judge(r.session_id, v), **pointing_spec(
            quantity, v, sg, r.values.get(nkey), ins_limits)}) for r, v, sg in judged]
        series["latest"] = pts[-1]
        if with_points:
            series["points"] = pts
        out.append(series)
    return out


def _pe_point(r: Row, pe: float, verdicts: dict) -> dict:
    return {**r.base(), "personal_equation_s": pe, "sigma_s": r.values.get("sigma_personal_equation_s"),
            "campaign_id": r.campaign_id, "campaign_phase": r.campaign_phase, **verdicts}


def _pe_spec(r: Row, rules: RuleSetChecks, change: dict | None) -> dict:
    """The session against the rule set's point rules, and its change from the one before."""
    values = {k: r.values.get(k) for k in ("n_groups", "sigma_longitude_s", "sigma_latitude_arcsec")}
    if values["sigma_longitude_s"] is None:
        values["sigma_longitude_s"] = r.values.get("sigma_personal_equation_s")
    checks = rules.rule_set.evaluate("point", values)
    failed = [c["rule"] for c in checks if not c["passed"]]
    if change is not None and not change["passed_change"]:
        failed.append("personal_equation_change_max")
    return {"spec": "out" if failed else "in", "spec_failed": failed}


@dataclass(frozen=True)
class RuleSetChecks:
    """The rule set a personal-equation series is judged by, and where it came from."""

    rule_set: RuleSet
    source: str  # "instrument" | "session"


def _pe_rule_set(ins_limits: dict | None, grade: int | None) -> RuleSetChecks:
    if ins_limits and (ins_limits.get("pe_grade") or ins_limits.get("pe_rule_set")):
        return RuleSetChecks(load_rule_set(ins_limits.get("pe_rule_set") or DEFAULT_RULE_SET,
                                           ins_limits.get("pe_grade") or 2), "instrument")
    return RuleSetChecks(load_rule_set(DEFAULT_RULE_SET, grade if grade in (1, 2) else 2), "session")


def pe_series(rows: Sequence[Row], now: datetime, warn_days: int, grade: int | None,
              with_points: bool = True, ref_rows: Sequence[Row] = (),
              limits_by_instrument: dict[int, dict] | None = None,
              min_reference: int = robust.DEFAULT_MIN_REFERENCE) -> list[dict]:
    """Per observer × instrument: dλ ± σ, both verdicts, adjacent changes, validity of the latest.

    The instrument's rule set and grade (else the session's) give the change band, the
    validity and the point rules of "in specification". Without ``with_points`` the points
    and changes are left out (the summary and expiry lists).
    """
    def by_pair(rs: Iterable[Row]) -> dict[tuple, list[Row]]:
        grouped: dict[tuple, list[Row]] = defaultdict(list)
        for r in rs:
            if r.values.get("personal_equation_s") is not None:
                grouped[(r.observer_id, r.instrument_id)].append(r)
        return grouped

    grouped = by_pair(rows)
    refs = by_pair(ref_rows or [r for r in rows if r.status == "approved"])
    limits_by_instrument = limits_by_instrument or {}
    out = []
    for (observer_id, instrument_id), rs in sorted(grouped.items(), key=lambda kv: (kv[0][0], kv[0][1] or 0)):
        ins_limits = limits_by_instrument.get(instrument_id)
        series_grade = grade or next((r.grade for r in reversed(rs) if r.grade), None)
        checks = _pe_rule_set(ins_limits, series_grade)
        if checks.source == "instrument":
            series_grade = checks.rule_set.grade
        rules = pe_rules(series_grade, checks.rule_set.name)
        pe = [r.values["personal_equation_s"] for r in rs]
        ref_values = {r.session_id: r.values["personal_equation_s"]
                      for r in refs.get((observer_id, instrument_id), [])}
        ref = ControlReference(ref_values, min_reference, with_points)
        limits = reporting.control_limits(pe)
        changes = []
        for a, b, va, vb in zip(rs, rs[1:], pe, pe[1:], strict=False):
            c = reporting.change(va, vb, a.at, b.at, rules.change_limit_s, rules.validity_months).to_dict()
            c.update(before_session_id=a.session_id, after_session_id=b.session_id,
                     before_at=a.at.isoformat(), after_at=b.at.isoformat())
            changes.append(c)

        judged = range(len(rs)) if with_points else [len(rs) - 1]
        pts = [_pe_point(rs[i], pe[i], {**ref.judge(rs[i].session_id, pe[i]), **_pe_spec(
            rs[i], checks, changes[i - 1] if i else None)}) for i in judged]
        latest = pts[-1]
        warn_details: list[dict] = []
        valid = reporting.validity(rs[-1].at, now, rules.validity_months, warn_days).to_dict()
        last = changes[-1] if changes else None
        # each problem as text and as {code, parameters} for the review pages' message table;
        # "kind": spec (the standard's rules) or control (the statistical verdict)
        details: list[dict] = []
        if last and not last["passed_change"]:
            lim = rules.change_limit_s
            details.append({"code": "change_exceeds", "kind": "spec", "change": round(last["change_s"], 3),
                            "limit": lim, "text": f"last change {last['change_s']:+.3f} s exceeds ±{lim} s"})
        if last and not last["passed_interval"]:
            details.append({"code": "interval", "kind": "spec", "months": round(last["months_apart"], 1),
                            "max": rules.validity_months,
                            "text": f"last two calibrations {last['months_apart']:.1f} months apart "
                                    f"(> {rules.validity_months})"})
        failed_rules = [f for f in latest["spec_failed"] if f != "personal_equation_change_max"]
        if failed_rules:
            details.append({"code": "pe_spec", "kind": "spec", "rules": ", ".join(failed_rules),
                            "text": f"latest calibration fails {', '.join(failed_rules)} of {rules.source}"})
        if latest["control"] == "out":
            details.append({"code": "pe_out", "kind": "control",
                            "text": "latest personal equation outside the control limits "
                                    "(median ± 3σ̂ of the other approved calibrations)"})
        if valid["status"] in ("expired", "expiring"):
            days = round(abs(valid["days_left"]))
            entry = {"code": valid["status"], "kind": "spec", "days": days, "date": valid["expires_at"][:10],
                     "text": valid["warning"]}
            (details if valid["status"] == "expired" else warn_details).append(entry)
        problems = [d["text"] for d in details]
        series = {"observer_id": observer_id, "instrument_id": instrument_id, "n": len(rs),
                  "grade": rules.grade, "grade_assumed": series_grade is None, "rules": rules.__dict__,
                  "rules_from": checks.source, "limits": limits.to_dict(),
                  "control_limits": ref.whole.to_dict(),
                  "n_changes_failed": sum(not c["passed"] for c in changes),
                  "last_change": last, "latest": latest, "validity": valid, "stable": not problems,
                  "problems": problems, "problem_details": details, "warning_details": warn_details}
        if with_points:
            series["points"] = pts
            series["changes"] = changes
        out.append(series)
    return out


def campaign_pairs(db: Session, rows: Sequence[Row], grade: int | None) -> list[dict]:
    """Pre/post calibrations of each campaign (newest of each phase) with the change and the mean."""
    by_campaign: dict[int, dict[str, Row]] = defaultdict(dict)
    for r in rows:
        pe = r.values.get("personal_equation_s")
        if r.campaign_id and r.campaign_phase in ("pre", "post") and pe is not None:
            by_campaign[r.campaign_id][r.campaign_phase] = r
    if not by_campaign:
        return []
    titles = q.campaign_titles(db, by_campaign)
    out = []
    for cid, phases in sorted(by_campaign.items(), key=lambda kv: min(r.at for r in kv[1].values())):
        pre, post = phases.get("pre"), phases.get("post")
        entry = {"campaign_id": cid, "name": titles.get(cid, ""), "pre": None, "post": None, "change": None}
        for key, r in (("pre", pre), ("post", post)):
            if r:
                entry[key] = {**r.base(), "personal_equation_s": r.values["personal_equation_s"],
                              "sigma_s": r.values.get("sigma_personal_equation_s")}
        any_row = pre or post
        entry["observer_id"], entry["instrument_id"] = any_row.observer_id, any_row.instrument_id
        if pre and post:
            rules = pe_rules(grade or post.grade or pre.grade)
            entry["grade"] = rules.grade
            entry["change"] = reporting.change(pre.values["personal_equation_s"],
                                               post.values["personal_equation_s"], pre.at, post.at,
                                               rules.change_limit_s, rules.validity_months).to_dict()
        out.append(entry)
    return out



# --- the answers of the history routes -------------------------------------------------------

def utc_now(now: datetime | None) -> datetime:
    if now is None:
        return datetime.now(UTC)
    return now if now.tzinfo else now.replace(tzinfo=UTC)


@dataclass
class View:
    """The rows a route shows, the approved rows their control limits come from, the limits."""

    rows: list[Row]
    ref: list[Row]
    limits: dict[int, dict]
    min_reference: int


def view(db: Session, flt: Filters) -> View:
    rows = load_rows(db, flt)
    narrowed = flt.date_from or flt.date_to or flt.observer_id or flt.site_id or flt.grade
    if not narrowed and "approved" in (flt.status or DEFAULT_STATUSES):
        ref = [r for r in rows if r.status == "approved"]  # the reference is among the rows already
    else:
        ref = load_rows(db, flt.reference())
    return View(rows, ref, instrument_limits(db, (r.instrument_id for r in rows)), flt.min_reference)


def _pointing(v: View, rows: Sequence[Row] | None = None, with_points: bool = True) -> list[dict]:
    rows = v.rows if rows is None else rows
    return pointing_series([r for r in rows if r.method in POINTING_METHODS], with_points,
                           [r for r in v.ref if r.method in POINTING_METHODS], v.limits, v.min_reference)


def _pe(v: View, now: datetime, warn_days: int, grade: int | None, with_points: bool = True) -> list[dict]:
    return pe_series([r for r in v.rows if r.method in PE_METHODS], now, warn_days, grade, with_points,
                     [r for r in v.ref if r.method in PE_METHODS], v.limits, v.min_reference)


def pointing(db: Session, flt: Filters) -> dict:
    """Pointing error Δ and σ per instrument over time, with both verdicts."""
    if not flt.method:
        flt.method = list(POINTING_METHODS)
    v = view(db, flt)
    return {"filters": flt.as_dict(), "series": _pointing(v), "names": names(db, v.rows)}


def personal_equation(db: Session, flt: Filters, now: datetime | None, warn_days: int) -> dict:
    """Personal equations per observer and instrument over time."""
    flt.method = list(PE_METHODS)
    v = view(db, flt)
    return {"filters": flt.as_dict(), "now": utc_now(now).isoformat(),
            "series": _pe(v, utc_now(now), warn_days, flt.grade), "names": names(db, v.rows)}


def campaigns(db: Session, flt: Filters) -> dict:
    """Pre/post campaign personal-equation pairs and their change."""
    flt.method = list(PE_METHODS)
    rows = load_rows(db, flt)
    return {"filters": flt.as_dict(), "campaigns": campaign_pairs(db, rows, flt.grade),
            "names": names(db, rows)}


def expiry(db: Session, flt: Filters, now: datetime | None, warn_days: int) -> dict:
    """Validity (12 months) of each observer × instrument calibration, soonest first."""
    flt.method = list(PE_METHODS)
    v = view(db, flt)
    series = _pe(v, utc_now(now), warn_days, flt.grade, with_points=False)
    items = [{"observer_id": s["observer_id"], "instrument_id": s["instrument_id"], "grade": s["grade"],
              "last_session_id": s["latest"]["session_id"],
              "personal_equation_s": s["latest"]["personal_equation_s"],
              **s["validity"]} for s in series]
    items.sort(key=lambda x: x["days_left"])
    return {"now": utc_now(now).isoformat(), "warn_days": warn_days, "items": items,
            "n_expired": sum(i["status"] == "expired" for i in items),
            "n_expiring": sum(i["status"] == "expiring" for i in items), "names": names(db, v.rows)}


def _latest_text(s: dict) -> str:
    v = s["latest"]["value_arcsec"]
    return f"instrument {s['instrument_id']}: latest {s['quantity']} {v:+.2f}\""


def summary(db: Session, flt: Filters, now: datetime | None, warn_days: int) -> dict:
    """Two verdicts on the latest session of each series.

    ``in_spec``: no latest session outside the instrument's limits and no personal-equation
    rule broken (change band, interval, expiry, the grade's point rules); null when no
    instrument in view has a limit for what it measured. ``in_control``: no latest session
    outside the robust control limits; null when none has enough history to be judged.
    """
    flt.method = None
    v = view(db, flt)
    pointing_ = _pointing(v, with_points=False)
    pe = _pe(v, utc_now(now), warn_days, flt.grade, with_points=False)
    reasons: list[dict] = []  # spec: {code, instrument_id, observer_id?, …, text}
    control_reasons: list[dict] = []
    for s in pointing_:
        latest = s["latest"]
        if latest["spec"] == "out":
            reasons.append({"code": "pointing_spec", "kind": "spec", "instrument_id": s["instrument_id"],
                            "quantity": s["quantity"], "value": round(latest["value_arcsec"], 2),
                            "failed": latest["spec_failed"],
                            "text": f"{_latest_text(s)} outside the instrument's limits "
                                    f"({', '.join(latest['spec_failed'])})"})
        if latest["control"] == "out":
            control_reasons.append({"code": "pointing_out", "kind": "control",
                                    "instrument_id": s["instrument_id"], "quantity": s["quantity"],
                                    "value": round(latest["value_arcsec"], 2),
                                    "text": f"{_latest_text(s)} outside the control limits "
                                            "(median ± 3σ̂ of the other approved sessions)"})
    warnings: list[dict] = []
    for s in pe:
        who = {"observer_id": s["observer_id"], "instrument_id": s["instrument_id"]}
        prefix = f"observer {s['observer_id']} / instrument {s['instrument_id']}: "
        for d in s["problem_details"]:
            to = reasons if d["kind"] == "spec" else control_reasons
            to.append({**d, **who, "text": prefix + d["text"]})
        warnings += [{**d, **who, "text": prefix + d["text"]} for d in s["warning_details"]]
    judged_spec = [s["latest"]["spec"] for s in pointing_ if s["latest"]["spec"] != "no_limits"] + \
                  ["in" for _ in pe]
    judged_control = [s["latest"]["control"] for s in [*pointing_, *pe]
                      if s["latest"]["control"] not in (robust.NOT_ENOUGH, "unknown")]
    in_spec = (not reasons) if (v.rows and judged_spec) else (False if reasons else None)
    in_control = (not control_reasons) if judged_control else (False if control_reasons else None)
    return {"filters": flt.as_dict(), "now": utc_now(now).isoformat(), "n_sessions": len(v.rows),
            "in_spec": in_spec, "in_control": in_control,
            "reasons": [r["text"] for r in reasons], "control_reasons": [r["text"] for r in control_reasons],
            "warnings": [w["text"] for w in warnings], "reason_details": reasons,
            "control_details": control_reasons, "warning_details": warnings,
            "pointing": pointing_,
            "personal_equation": pe,
            "names": names(db, v.rows)}


def session_verdicts(db: Session, session_id: int, now: datetime | None, min_reference: int) -> dict:
    """What the history says of this session's newest reduction: per quantity (pointing) or
    for its personal equation, ``spec`` against the instrument's limits and ``control``
    against the other approved sessions (the session itself never among them)."""
    s = get_session(db, session_id)
    if s is None:
        raise ApiError(404, f"no session {session_id}", "session_id")
    flt = Filters(instrument_id=[s.instrument_id] if s.instrument_id else None, method=[s.method],
                  status=list(SESSION_STATUSES), min_reference=min_reference)
    same = [r for r in load_rows(db, flt) if r.instrument_id == s.instrument_id]
    ref = [r for r in same if r.status == "approved"]
    mine = [r for r in same if r.session_id == s.id]
    limits = instrument_limits(db, [s.instrument_id])
    out = {"session_id": s.id, "method": s.method, "status": s.status, "instrument_id": s.instrument_id,
           "observer_id": s.observer_id, "min_reference": min_reference, "reduction_version": None,
           "pointing": [], "personal_equation": None}
    if mine:
        out["reduction_version"] = mine[0].version
    if mine and s.method in POINTING_METHODS:
        for x in pointing_series(mine, False, ref, limits, min_reference):
            vkey = _POINTING_QUANTITIES[x["quantity"]][1]
            out["pointing"].append({"quantity": x["quantity"], "spec_limits": x["spec_limits"],
                                    "control_limits": _limits_without(vkey, ref, s.id, min_reference),
                                    **x["latest"]})
    elif mine:  # the calibrations of this observer with this instrument up to this one
        series_rows = [r for r in same if r.observer_id == s.observer_id and r.at <= mine[0].at
                       and (r.status in DEFAULT_STATUSES or r.session_id == s.id)]
        series = pe_series(series_rows, utc_now(now), reporting.DEFAULT_WARN_DAYS, None, False,
                           [r for r in ref if r.observer_id == s.observer_id], limits, min_reference)
        if series:
            x = series[0]
            mine_ref = [r for r in ref if r.observer_id == s.observer_id]
            out["personal_equation"] = {
                "rules": x["rules"], "rules_from": x["rules_from"], "grade": x["grade"],
                "last_change": x["last_change"], **x["latest"],
                "control_limits": _limits_without("personal_equation_s", mine_ref, s.id, min_reference)}
    return out


def _limits_without(vkey: str, ref: Sequence[Row], session_id: int, min_reference: int) -> dict:
    """The robust limits the session was judged against (the reference without it)."""
    values = [r.values.get(vkey) for r in ref if r.session_id != session_id]
    return robust.robust_limits(values, min_reference).to_dict()


def facets(db: Session) -> dict:
    """Instruments, observers and sites that have sessions, with their counts, for the filters."""
    counts = q.facet_counts(db)
    agg: dict[str, dict] = {k: defaultdict(int) for k in ("instruments", "observers", "sites")}
    for ins, obs, site, n in counts:
        if ins:
            agg["instruments"][ins] += n
        agg["observers"][obs] += n
        if site:
            agg["sites"][site] += n
    fake_rows = [Row(0, datetime.now(UTC), "", "", o, i, s, None, None, 0, 0, {}) for i, o, s, _ in counts]
    nm = names(db, fake_rows)
    return {key: [{"id": k, "name": nm[key].get(str(k), str(k)), "n_sessions": v}
                  for k, v in sorted(agg[key].items())] for key in agg}
