"""The session review page's data in one request, and the supervisor's decision with a comment.

- ``GET /api/v1/review/sessions/{id}``: the session, its sightings (exclusions with reasons),
  every reduction version (the newest in full), display names, and the audit trail of the
  session, its sightings and its reductions — visible to every signed-in user, observers
  included (the general ``/api/v1/audit`` listing is for supervisors).
- ``POST /api/v1/review/sessions/{id}/decision``: approve or return, supervisors only, a
  comment required. It goes through the sessions router's own status rules, so an
  approved session stays immutable (409) and the audit log records the change.
- ``POST /api/v1/review/sessions/{id}/sightings/{sighting_id}/exclusion``: a supervisor
  excludes or restores one sighting with a reason (audited) and the session is reduced
  again into a new version, in one transaction.
"""

from __future__ import annotations

from typing import Literal

from fastapi import APIRouter, Request
from pydantic import BaseModel, ConfigDict, Field, field_validator
from sqlalchemy import and_, or_, select
from sqlalchemy.orm import Session

from ... import __version__
from ...canonical import sha256_of
from ...db import models as m
from ...db import repo
from ...db.base import utcnow
from .. import stored_pointing_models
from ..deps import CurrentUser, DbSession, Supervisor
from ..errors import ERROR_RESPONSES, ApiError
from ..schemas import AuditOut, PathId, ReduceIn, ReductionOut, SessionOut, SessionPatch, SightingOut
from . import sessions as sessions_routes

router = APIRouter(prefix="/api/v1/review", tags=["review"], responses=ERROR_RESPONSES)


class DecisionIn(BaseModel):
    model_config = ConfigDict(extra="forbid")

    decision: Literal["approve", "return"]
    comment: str = Field(min_length=1, max_length=5000,
                         description="Why the session is approved or returned (required)")

    @field_validator("comment")
    @classmethod
    def _not_blank(cls, v: str) -> str:
        if not v.strip():
            raise ValueError("write a comment: why the session is approved or returned")
        return v.strip()

    override_reason: str | None = Field(
        default=None, min_length=3, max_length=2000, pattern=r"\S",
        description="Admins only: why the four-eyes rule is overridden (audited)")


def audit_trail(db: Session, s: m.ObservationSession) -> list[m.AuditEntry]:
    """Audit entries of the session, its sightings and its reductions, oldest first."""
    A = m.AuditEntry
    sighting_ids = select(m.Sighting.id).where(m.Sighting.session_id == s.id)
    reduction_ids = select(m.Reduction.id).where(m.Reduction.session_id == s.id)
    return db.scalars(select(A).where(or_(
        and_(A.entity == "sessions", A.entity_id == s.id),
        and_(A.entity == "sightings", A.entity_id.in_(sighting_ids)),
        and_(A.entity == "reductions", A.entity_id.in_(reduction_ids)),
    )).order_by(A.at, A.id)).all()


def display_names(db: Session, s: m.ObservationSession) -> dict:
    out: dict = {"observer": None, "instrument": None, "site": None, "reviewer": None, "campaign": None,
                 "base_point": None}
    obs = db.get(m.User, s.observer_id)
    if obs is not None:
        out["observer"] = obs.full_name or obs.username
    if s.instrument_id:
        ins = db.get(m.Instrument, s.instrument_id)
        out["instrument"] = {"id": ins.id, "kind": ins.kind, "model": ins.model, "serial": ins.serial,
                             "owner": ins.owner}
    if s.site_id:
        site = db.get(m.Site, s.site_id)
        out["site"] = {"id": site.id, "name": site.name, "latitude_deg": site.latitude_deg,
                       "longitude_deg": site.longitude_deg, "height_m": site.height_m,
                       "approximate": site.approximate}
    elif s.site:
        out["site"] = {"name": "(inline)", **s.site}
    if s.reviewed_by_id:
        rev = db.get(m.User, s.reviewed_by_id)
        out["reviewer"] = rev.full_name or rev.username if rev else None
    if s.campaign_id:
        c = db.get(m.Campaign, s.campaign_id)
        out["campaign"] = {"id": c.id, "name": c.name, "phase": s.campaign_phase}
    if s.base_point_id:
        bp = db.get(m.BasePoint, s.base_point_id)
        out["base_point"] = {"id": bp.id, "name": bp.name, "latitude_deg": bp.latitude_deg,
                             "longitude_deg": bp.longitude_deg}
    return out


def approved_record(s: m.ObservationSession, reductions) -> dict | None:
    """What the approval pinned, and whether the stored report still hashes to it."""
    if s.status != "approved" or s.approved_reduction_version is None:
        return None
    pinned = next((r for r in reductions if r.version == s.approved_reduction_version), None)
    return {"version": s.approved_reduction_version, "report_sha256": s.approved_report_sha256,
            "verified": pinned is not None and sha256_of(pinned.report) == s.approved_report_sha256}


def session_bundle(db: Session, session_id: int, who) -> dict:
    """Everything the review and report pages show about one session (JSON-ready)."""
    s = sessions_routes.load(db, session_id)
    sightings = repo.list_sightings(db, s.id)
    reductions = repo.session_reductions(db, s.id)
    newest = reductions[-1] if reductions else None
    if s.status == "approved" and s.approved_reduction_version is not None:  # the approved one
        newest = next((r for r in reductions if r.version == s.approved_reduction_version), newest)
    return {
        "session": sessions_routes.session_out(db, s).model_dump(mode="json"),
        "names": display_names(db, s),
        "sightings": [SightingOut.model_validate(r).model_dump(mode="json") for r in sightings],
        "reduction": ReductionOut.model_validate(newest).model_dump(mode="json") if newest else None,
        "versions": [{"version": r.version, "created_at": r.created_at.isoformat(),
                      "created_by_id": r.created_by_id} for r in reductions],
        "audit": [AuditOut.model_validate(a).model_dump(mode="json") for a in audit_trail(db, s)],
        "approved": approved_record(s, reductions),
        "can_review": who.at_least("supervisor") and s.status == "submitted",
        "immutable": s.status == "approved",
        "viewer": {"user_id": who.user_id, "username": who.username, "role": who.role},
        "software_version": __version__,
    }


@router.get("/sessions/{session_id}", summary="A session with sightings, reductions and audit trail")
def get_review(session_id: PathId, who: CurrentUser, db: DbSession) -> dict:
    return session_bundle(db, session_id, who)


@router.post("/sessions/{session_id}/decision", response_model=SessionOut,
             summary="Approve or return a submitted session (supervisors, with a comment)")
def decide(session_id: PathId, body: DecisionIn, who: Supervisor, db: DbSession) -> SessionOut:
    status = "approved" if body.decision == "approve" else "returned"
    patch = SessionPatch(status=status, review_comment=body.comment,
                         **({"override_reason": body.override_reason} if body.override_reason else {}))
    return sessions_routes.patch_session(session_id, patch, who, db)


# --- excluding / restoring a sighting from the review page ---------------------------------


class ExclusionChangeIn(BaseModel):
    model_config = ConfigDict(extra="forbid")

    excluded: bool = Field(description="true: leave the reading out; false: restore it")
    reason: str = Field(min_length=1, max_length=500, description="Why (required, kept in the audit log)")

    @field_validator("reason")
    @classmethod
    def _reason_not_blank(cls, v: str) -> str:
        if not v.strip():
            raise ValueError("give the reason for excluding or restoring this reading")
        return v.strip()


class ExclusionChangeOut(BaseModel):
    sighting: SightingOut
    reduction: ReductionOut


def _options_again(newest: m.Reduction | None) -> dict:
    """The newest version's options, sent again (a stored model by id, not its copied terms)."""
    options = dict(newest.options or {}) if newest else {}
    if options.get(stored_pointing_models.OPTION) is not None:
        options.pop("pointing_model", None)
    return options


@router.post("/sessions/{session_id}/sightings/{sighting_id}/exclusion", response_model=ExclusionChangeOut,
             status_code=201, summary="Exclude or restore a sighting with a reason and reduce again "
                                      "(supervisors; a new reduction version)")
def change_exclusion(session_id: PathId, sighting_id: PathId, body: ExclusionChangeIn, request: Request,
                     who: Supervisor, db: DbSession) -> ExclusionChangeOut:
    """The flag, its audit entry (with the reason) and the new reduction version are stored in
    one transaction with the newest version's options: if the reduction fails, nothing is."""
    s = sessions_routes.load(db, session_id)
    row = db.get(m.Sighting, sighting_id)
    if row is None or row.session_id != s.id:
        raise ApiError(404, f"session {session_id} has no sighting {sighting_id}", "sighting_id")
    sessions_routes.ensure_writer(s, who)
    if row.excluded == body.excluded:
        state = "excluded" if row.excluded else "included"
        raise ApiError(409, f"sighting {sighting_id} is already {state}", "excluded")
    before = repo.snapshot(row)
    row.excluded = body.excluded
    row.exclusion_reason = body.reason if body.excluded else None
    row.excluded_by_id = who.user_id
    row.excluded_at = utcnow()
    db.flush()
    repo.audit(db, who, "exclude" if body.excluded else "include", row, before,
               after={**repo.snapshot(row), "reason": body.reason})
    newest = (repo.session_reductions(db, s.id) or [None])[-1]
    reduction = sessions_routes.reduce_session(session_id, request, who, db,
                                               ReduceIn(options=_options_again(newest)))
    return ExclusionChangeOut(sighting=SightingOut.model_validate(row), reduction=reduction)
