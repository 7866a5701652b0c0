"""The text summary ``starcal reduce FILE`` prints without ``--json``: the result, the
checks, the warnings and where the numbers came from; ``--json`` gives the whole report."""

from __future__ import annotations

from .text import num


def _arc_length(rep: dict) -> list[str]:
    lines = [f"arc length ({rep.get('mode')} mode), {rep.get('n_pairs')} pairs",
             f"  pointing error Δ {num(rep.get('pointing_error_arcsec'), '″', signed=True)}"
             f" ± {num(rep.get('sigma_of_mean_arcsec'), '″')} (σ of the mean)",
             f"  σ of one pair   {num(rep.get('sigma_arcsec'), '″')}"]
    if rep.get("n_over_tolerance"):
        lines.append(f"  {rep['n_over_tolerance']} pair(s) beyond their time tolerance")
    fit = rep.get("pointing_fit")
    if isinstance(fit, dict) and isinstance(fit.get("terms"), dict):
        errors = fit.get("errors") or {}
        lines.append(f"  pointing terms fitted to the arcs (RMS {num(fit.get('rms_before_arcsec'), '″')}"
                     f" → {num(fit.get('rms_after_arcsec'), '″')}):")
        for term, value in fit["terms"].items():
            lines.append(f"    {term:6s} {num(value, '″', signed=True)} ± {num(errors.get(term), '″')}")
        if fit.get("unobservable"):
            lines.append(f"    not seen by the arcs: {', '.join(fit['unobservable'])}")
    return lines


def _model_lines(rep: dict) -> list[str]:
    """Readings corrected by a pointing model first: what it explained."""
    model = rep.get("pointing_model")
    if not isinstance(model, dict) or not isinstance(model.get("explained_arcsec"), dict):
        return []
    return ["  corrected by a pointing model first; it explains "
            + ", ".join(f"{k} {num(v, '″', signed=True)}" for k, v in model["explained_arcsec"].items())]


def _time_angle(rep: dict) -> list[str]:
    return [f"time angle, {rep.get('n')} sightings",
            f"  ΔA·cos E mean {num(rep.get('mean_daz_cos_el_arcsec'), '″', signed=True)}"
            f"   σ {num(rep.get('sigma_daz_cos_el_arcsec'), '″')}",
            f"  ΔE       mean {num(rep.get('mean_del_arcsec'), '″', signed=True)}"
            f"   σ {num(rep.get('sigma_del_arcsec'), '″')}"]


def _equal_altitude(rep: dict) -> list[str]:
    lines = [f"equal altitude, {rep.get('n_groups')} group(s), {rep.get('n_sightings')} sightings, "
             f"{rep.get('n_rejected', 0)} rejected",
             f"  latitude  {num(rep.get('latitude_deg'), '°')}"
             f" ± {num(rep.get('sigma_latitude_arcsec'), '″')}",
             f"  longitude {num(rep.get('longitude_deg'), '°')} ± {num(rep.get('sigma_longitude_s'), 's')}",
             f"  m0 {num(rep.get('unit_weight_rms_arcsec'), '″')}"]
    if rep.get("personal_equation_s") is not None:
        lines.append(f"  personal equation {num(rep['personal_equation_s'], 's', signed=True)}"
                     f" ± {num(rep.get('sigma_personal_equation_s'), 's')}")
    return lines


METHODS = {"arc_length": _arc_length, "time_angle": _time_angle, "equal_altitude": _equal_altitude}


def check_line(c: dict) -> str:
    unit = c.get("unit") or ""
    where = f" [group {c['group']}]" if c.get("group") is not None else ""
    return (f"  {'PASS' if c.get('passed') else 'FAIL'} {c.get('rule')}{where}: {num(c.get('value'), unit)} "
            f"{c.get('op', '')} {num(c.get('limit'), unit)}").rstrip()


def summarize(rep: dict) -> str:
    """A few lines for people; unknown methods get their method name and the pointer to --json."""
    method = rep.get("method", "")
    lines = METHODS.get(method, lambda r: [str(method)])(rep) + _model_lines(rep)
    checks = rep.get("checks") or []
    if checks:
        rule_set = rep.get("rule_set") or {}
        passed = "passed" if rep.get("passed") else "failed"
        lines.append(f"checks ({rule_set.get('name', 'rule set')} grade {rule_set.get('grade', '?')}): "
                     f"{passed}")
        lines += [check_line(c) for c in checks]
    skipped = rep.get("skipped") or []
    if skipped:
        lines.append(f"{len(skipped)} sighting(s) skipped (see --json)")
    lines += [f"warning: {w}" for w in rep.get("warnings") or []]
    prov = rep.get("provenance") or {}
    eop = prov.get("eop") or {}
    catalog = (prov.get("catalog") or {}).get("name")
    if eop or catalog:
        state = " (predicted)" if eop.get("predicted") else ""
        lines.append(f"catalog {catalog or '?'}, Earth orientation from {eop.get('source', '?')}{state}")
    lines.append("(--json prints the full report)")
    return "\n".join(lines)
