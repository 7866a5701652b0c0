"""The session review page's data in one request, and the supervisor's decision with a comment.

- ``GET /api/v1/review/sessions/{id}``: the session, its sightings (exclusions with reasons),
  every reduction version (the newest in full), display names, and the audit trail of the
  session, its sightings and its reductions — visible to every signed-in user, observers
  included (the general ``/api/v1/audit`` listing is for supervisors).
- ``POST /api/v1/review/sessions/{id}/decision``: approve or return, supervisors only, a
  comment required. It goes through the sessions service's own status rules, so an
  approved session stays immutable (409) and the audit log records the change.
- ``POST /api/v1/review/sessions/{id}/sightings/{sighting_id}/exclusion``: a supervisor
  excludes or restores one sighting with a reason (audited) and the session is reduced
  again into a new version, in one transaction.
"""

from __future__ import annotations

from typing import Literal

from fastapi import APIRouter, Request
from pydantic import BaseModel, ConfigDict, Field, field_validator

from ...schemas import ReductionOut, SessionOut, SightingOut
from ...schemas.views import ReviewBundle
from ...services import review as service
from ..deps import CurrentUser, DbSession, Supervisor
from ..errors import ERROR_RESPONSES
from ..params import PathId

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


@router.get("/sessions/{session_id}", response_model=ReviewBundle,
            summary="A session with sightings, reductions and audit trail")
def get_review(session_id: PathId, who: CurrentUser, db: DbSession) -> dict:
    return service.session_bundle(db, session_id, who)


@router.post("/sessions/{session_id}/decision", response_model=SessionOut,
             summary="Approve or return a submitted session (supervisors, with a comment)")
def decide(session_id: PathId, body: DecisionIn, who: Supervisor, db: DbSession) -> SessionOut:
    return service.decide(db, who, session_id, body.decision, body.comment, body.override_reason)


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


@router.post("/sessions/{session_id}/sightings/{sighting_id}/exclusion", response_model=ExclusionChangeOut,
             status_code=201, summary="Exclude or restore a sighting with a reason and reduce again "
                                      "(supervisors; a new reduction version)")
def change_exclusion(session_id: PathId, sighting_id: PathId, body: ExclusionChangeIn, request: Request,
                     who: Supervisor, db: DbSession) -> ExclusionChangeOut:
    """The flag, its audit entry (with the reason) and the new reduction version are stored in
    one transaction with the newest version's options: if the reduction fails, nothing is."""
    sighting, reduction = service.change_exclusion(request.app.state, db, who, session_id, sighting_id,
                                                   body.excluded, body.reason)
    return ExclusionChangeOut(sighting=sighting, reduction=reduction)
