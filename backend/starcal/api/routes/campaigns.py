"""Campaigns: a field campaign with its pre/post personal-equation calibration sessions."""

from __future__ import annotations

from fastapi import APIRouter, Response

from ...db import models as m
from ...schemas import CampaignCreate, CampaignOut, CampaignPatch
from ...services import registers as service
from ..deps import CurrentUser, DbSession, Supervisor
from ..errors import ERROR_RESPONSES
from ..params import PathId

router = APIRouter(prefix="/api/v1/campaigns", tags=["campaigns"], responses=ERROR_RESPONSES)


@router.get("", response_model=list[CampaignOut])
def list_campaigns(who: CurrentUser, db: DbSession) -> list[CampaignOut]:
    return service.list_campaigns(db)


@router.post("", response_model=CampaignOut, status_code=201)
def create_campaign(body: CampaignCreate, who: Supervisor, db: DbSession) -> CampaignOut:
    return service.create_campaign(db, who, body.model_dump())


@router.get("/{campaign_id}", response_model=CampaignOut)
def get_campaign(campaign_id: PathId, who: CurrentUser, db: DbSession) -> CampaignOut:
    return service.get_campaign(db, campaign_id)


@router.patch("/{campaign_id}", response_model=CampaignOut)
def patch_campaign(campaign_id: PathId, body: CampaignPatch, who: Supervisor, db: DbSession) -> CampaignOut:
    return service.patch_campaign(db, who, campaign_id, body.model_dump(exclude_unset=True))


@router.delete("/{campaign_id}", status_code=204, response_model=None,
               responses={204: {"description": "Deleted"}})
def delete_campaign(campaign_id: PathId, who: Supervisor, db: DbSession) -> Response:
    """Delete a campaign no session belongs to (audited)."""
    service.delete_register_row(db, who, m.Campaign, campaign_id)
    return Response(status_code=204)
