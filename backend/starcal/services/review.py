"""The session review page's data in one bundle, the supervisor's decision, and excluding or
restoring a sighting with a reason (a new reduction version, in one transaction).

The decision goes through the sessions service's own status rules
(:func:`starcal.services.sessions.patch_session`), so an approved session stays immutable
(409) and the audit log records the change."""

from __future__ import annotations

from typing import Any

from sqlalchemy.orm import Session

from .. import __version__
from ..canonical import sha256_of
from ..db import audit as audit_log
from ..db import models as m
from ..db import reductions, sightings
from ..db.base import utcnow
from ..db.registers import get_row
from ..schemas import AuditOut, ReductionOut, SessionOut, SightingOut
from . import pointing_models
from . import sessions as session_service
from .errors import ApiError


def display_names(db: Session, s: m.ObservationSession) -> dict:
    out: dict = {"observer": None, "instrument": None, "site": None, "reviewer": None, "campaign": None,
                 "base_point": None}
    obs = get_row(db, m.User, s.observer_id)
    if obs is not None:
        out["observer"] = obs.full_name or obs.username
    if s.instrument_id:
        ins = get_row(db, m.Instrument, s.instrument_id)
        out["instrument"] = {"id": ins.id, "kind": ins.kind, "model": ins.model, "serial": ins.serial,
                             "owner": ins.owner}
    if s.site_id:
        site = get_row(db, m.Site, s.site_id)
        out["site"] = {"id": site.id, "name": site.name, "latitude_deg": site.latitude_deg,
                       "longitude_deg": site.longitude_deg, "height_m": site.height_m,
                       "approximate": site.approximate}
    elif s.site:
        out["site"] = {"name": "(inline)", **s.site}
    if s.reviewed_by_id:
        rev = get_row(db, m.User, s.reviewed_by_id)
        out["reviewer"] = rev.full_name or rev.username if rev else None
    if s.campaign_id:
        c = get_row(db, m.Campaign, s.campaign_id)
        out["campaign"] = {"id": c.id, "name": c.name, "phase": s.campaign_phase}
    if s.base_point_id:
        bp = get_row(db, m.BasePoint, s.base_point_id)
        out["base_point"] = {"id": bp.id, "name": bp.name, "latitude_deg": bp.latitude_deg,
                             "longitude_deg": bp.longitude_deg}
    return out


def approved_record(s: m.ObservationSession, versions) -> dict | None:
    """What the approval pinned, and whether the stored report still hashes to it."""
    if s.status != "approved" or s.approved_reduction_version is None:
        return None
    pinned = next((r for r in versions if r.version == s.approved_reduction_version), None)
    return {"version": s.approved_reduction_version, "report_sha256": s.approved_report_sha256,
            "verified": pinned is not None and sha256_of(pinned.report) == s.approved_report_sha256}


def session_bundle(db: Session, session_id: int, who: Any, all_versions: bool = False) -> dict:
    """Everything the review and report pages show about one session (JSON-ready); with
    ``all_versions`` also every reduction version in full (``reductions``, the export)."""
    s = session_service.load(db, session_id)
    rows = sightings.list_sightings(db, s.id)
    versions = reductions.session_reductions(db, s.id)
    newest = versions[-1] if versions else None
    if s.status == "approved" and s.approved_reduction_version is not None:  # the approved one
        newest = next((r for r in versions if r.version == s.approved_reduction_version), newest)
    out = {
        "session": session_service.session_out(db, s).model_dump(mode="json"),
        "names": display_names(db, s),
        "sightings": [SightingOut.model_validate(r).model_dump(mode="json") for r in rows],
        "reduction": ReductionOut.model_validate(newest).model_dump(mode="json") if newest else None,
        "versions": [{"version": r.version, "created_at": r.created_at.isoformat(),
                      "created_by_id": r.created_by_id} for r in versions],
        "audit": [AuditOut.model_validate(a).model_dump(mode="json")
                  for a in audit_log.session_trail(db, s.id)],
        "approved": approved_record(s, versions),
        "can_review": who.at_least("supervisor") and s.status == "submitted",
        "immutable": s.status == "approved",
        "viewer": {"user_id": who.user_id, "username": who.username, "role": who.role},
        "software_version": __version__,
    }
    if all_versions:
        out["reductions"] = [ReductionOut.model_validate(r).model_dump(mode="json") for r in versions]
    return out


def decide(db: Session, who: Any, session_id: int, decision: str, comment: str,
           override_reason: str | None) -> SessionOut:
    """Approve or return a submitted session, with the supervisor's comment."""
    values: dict[str, Any] = {"status": "approved" if decision == "approve" else "returned",
                              "review_comment": comment}
    if override_reason:
        values["override_reason"] = override_reason
    return session_service.patch_session(db, who, session_id, values)


def _options_again(newest: m.Reduction | None) -> dict:
    """The newest version's options, sent again (a stored model by id, not its copied terms)."""
    options = dict(newest.options or {}) if newest else {}
    if options.get(pointing_models.OPTION) is not None:
        options.pop("pointing_model", None)
    return options


def change_exclusion(state: Any, db: Session, who: Any, session_id: int, sighting_id: int,
                     excluded: bool, reason: str) -> tuple[SightingOut, ReductionOut]:
    """The flag, its audit entry (with the reason) and the new reduction version are stored in
    one transaction with the newest version's options: if the reduction fails, nothing is."""
    s = session_service.load(db, session_id)
    row = session_service.sighting_of(db, s, sighting_id)
    session_service.ensure_writer(s, who)
    if row.excluded == excluded:
        state_now = "excluded" if row.excluded else "included"
        raise ApiError(409, f"sighting {sighting_id} is already {state_now}", "excluded")
    before = audit_log.snapshot(row)
    row.excluded = excluded
    row.exclusion_reason = reason if excluded else None
    row.excluded_by_id = who.user_id
    row.excluded_at = utcnow()
    db.flush()
    audit_log.audit(db, who, "exclude" if excluded else "include", row, before,
                    after={**audit_log.snapshot(row), "reason": reason})
    newest = (reductions.session_reductions(db, s.id) or [None])[-1]
    reduction = session_service.reduce_session(state, db, who, session_id, _options_again(newest))
    return SightingOut.model_validate(row), reduction
