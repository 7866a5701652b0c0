"""Sites (any signed-in user may register one) and base points (supervisors).

A base point's coordinates are astronomical, or geodetic with both components of the
deflection of the vertical (ξ, η) that convert them; one component alone is refused.
"""

from __future__ import annotations

from fastapi import APIRouter, Response

from ...db import models as m
from ...db import registers
from ...schemas import BasePointCreate, BasePointOut, BasePointPatch, SiteCreate, SiteOut, SitePatch
from ...services import registers as service
from ...services.common import get_or_404
from ..deps import CurrentUser, DbSession, Supervisor
from ..errors import ERROR_RESPONSES
from ..params import PathId

router = APIRouter(prefix="/api/v1", tags=["sites"], responses=ERROR_RESPONSES)


@router.get("/sites", response_model=list[SiteOut])
def list_sites(who: CurrentUser, db: DbSession) -> list[m.Site]:
    return list(registers.list_rows(db, m.Site))


@router.post("/sites", response_model=SiteOut, status_code=201)
def create_site(body: SiteCreate, who: CurrentUser, db: DbSession) -> m.Site:
    return service.create_site(db, who, body.model_dump())


@router.get("/sites/{site_id}", response_model=SiteOut)
def get_site(site_id: PathId, who: CurrentUser, db: DbSession) -> m.Site:
    return get_or_404(db, m.Site, site_id, "site")


@router.patch("/sites/{site_id}", response_model=SiteOut)
def patch_site(site_id: PathId, body: SitePatch, who: Supervisor, db: DbSession) -> m.Site:
    return service.patch_site(db, who, site_id, body.model_dump(exclude_unset=True))


@router.get("/base-points", response_model=list[BasePointOut])
def list_base_points(who: CurrentUser, db: DbSession) -> list[m.BasePoint]:
    return list(registers.list_rows(db, m.BasePoint))


@router.post("/base-points", response_model=BasePointOut, status_code=201)
def create_base_point(body: BasePointCreate, who: Supervisor, db: DbSession) -> m.BasePoint:
    return service.create_base_point(db, who, body.model_dump())


@router.get("/base-points/{base_point_id}", response_model=BasePointOut)
def get_base_point(base_point_id: PathId, who: CurrentUser, db: DbSession) -> m.BasePoint:
    return get_or_404(db, m.BasePoint, base_point_id, "base point")


@router.patch("/base-points/{base_point_id}", response_model=BasePointOut)
def patch_base_point(base_point_id: PathId, body: BasePointPatch, who: Supervisor,
                     db: DbSession) -> m.BasePoint:
    return service.patch_base_point(db, who, base_point_id, body.model_dump(exclude_unset=True))


@router.delete("/sites/{site_id}", status_code=204, response_model=None,
               responses={204: {"description": "Deleted"}})
def delete_site(site_id: PathId, who: Supervisor, db: DbSession) -> Response:
    """Delete a site no session and no base point refers to (audited)."""
    service.delete_register_row(db, who, m.Site, site_id)
    return Response(status_code=204)


@router.delete("/base-points/{base_point_id}", status_code=204, response_model=None,
               responses={204: {"description": "Deleted"}})
def delete_base_point(base_point_id: PathId, who: Supervisor, db: DbSession) -> Response:
    """Delete a base point no session and no campaign refers to (audited)."""
    service.delete_register_row(db, who, m.BasePoint, base_point_id)
    return Response(status_code=204)
