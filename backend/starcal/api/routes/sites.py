"""Sites (any signed-in user may register one) and base points (supervisors).

A base point's coordinates are astronomical, or geodetic with both components of the
deflection of the vertical (ξ, η) that convert them; one component alone is refused.
"""

from __future__ import annotations

from fastapi import APIRouter
from sqlalchemy import select

from ...db import models as m
from ...db import repo
from ...db.base import utcnow
from ...registry_names import registry_name
from ..deps import CurrentUser, DbSession, Supervisor, commit
from ..errors import ERROR_RESPONSES, ApiError, conflict
from ..schemas import (
    BasePointCreate,
    BasePointOut,
    BasePointPatch,
    PathId,
    QueryId,
    SiteCreate,
    SiteOut,
    SitePatch,
    both_or_neither_deflection,
)
from ._common import get_or_404

router = APIRouter(prefix="/api/v1", tags=["sites"], responses=ERROR_RESPONSES)
_ONE_COMPONENT = ("give both components of the deflection of the vertical (deflection_xi_arcsec and "
                  "deflection_eta_arcsec) for geodetic coordinates, or neither for astronomical ones")


def _unique_name(db, model, name: str | None, what: str, own_id: QueryId = None) -> str | None:
    """The name as stored (:func:`registry_name`); 409 when another row has the same one."""
    if name is None:
        return None
    name = registry_name(name)
    if not name:
        raise ApiError(422, f"give the {what} a name that is not only white space", "name")
    for other_id, other in db.execute(select(model.id, model.name)):
        if other_id != own_id and registry_name(other) == name:
            raise conflict(f"a {what} named {other!r} exists (names are compared after Unicode "
                           "NFKC normalisation)", "name")
    return name


@router.get("/sites", response_model=list[SiteOut])
def list_sites(who: CurrentUser, db: DbSession) -> list[m.Site]:
    return list(db.scalars(select(m.Site).order_by(m.Site.id)))


@router.post("/sites", response_model=SiteOut, status_code=201)
def create_site(body: SiteCreate, who: CurrentUser, db: DbSession) -> m.Site:
    name = _unique_name(db, m.Site, body.name, "site")
    row = repo.create(db, who, m.Site(**{**body.model_dump(), "name": name}, created_at=utcnow()))
    commit(db)
    return row


@router.get("/sites/{site_id}", response_model=SiteOut)
def get_site(site_id: PathId, who: CurrentUser, db: DbSession) -> m.Site:
    return get_or_404(db, m.Site, site_id, "site")


@router.patch("/sites/{site_id}", response_model=SiteOut)
def patch_site(site_id: PathId, body: SitePatch, who: Supervisor, db: DbSession) -> m.Site:
    row = get_or_404(db, m.Site, site_id, "site")
    values = body.model_dump(exclude_unset=True, exclude_none=True)
    if "name" in values:
        values["name"] = _unique_name(db, m.Site, body.name, "site", row.id)
    repo.update(db, who, row, values)
    commit(db)
    return row


@router.get("/base-points", response_model=list[BasePointOut])
def list_base_points(who: CurrentUser, db: DbSession) -> list[m.BasePoint]:
    return list(db.scalars(select(m.BasePoint).order_by(m.BasePoint.id)))


@router.post("/base-points", response_model=BasePointOut, status_code=201)
def create_base_point(body: BasePointCreate, who: Supervisor, db: DbSession) -> m.BasePoint:
    name = _unique_name(db, m.BasePoint, body.name, "base point")
    if body.site_id is not None and db.get(m.Site, body.site_id) is None:
        raise ApiError(422, f"no site with id {body.site_id}", "site_id")
    one = both_or_neither_deflection(body.deflection_xi_arcsec, body.deflection_eta_arcsec)
    if one:
        raise ApiError(422, _ONE_COMPONENT, one)
    row = repo.create(db, who, m.BasePoint(**{**body.model_dump(), "name": name}, created_at=utcnow()))
    commit(db)
    return row


@router.get("/base-points/{base_point_id}", response_model=BasePointOut)
def get_base_point(base_point_id: PathId, who: CurrentUser, db: DbSession) -> m.BasePoint:
    return get_or_404(db, m.BasePoint, base_point_id, "base point")


@router.patch("/base-points/{base_point_id}", response_model=BasePointOut)
def patch_base_point(base_point_id: PathId, body: BasePointPatch, who: Supervisor,
                     db: DbSession) -> m.BasePoint:
    row = get_or_404(db, m.BasePoint, base_point_id, "base point")
    values = body.model_dump(exclude_unset=True, exclude_none=True)
    if "name" in values:
        values["name"] = _unique_name(db, m.BasePoint, body.name, "base point", row.id)
    if body.site_id is not None and db.get(m.Site, body.site_id) is None:
        raise ApiError(422, f"no site with id {body.site_id}", "site_id")
    for k in ("deflection_xi_arcsec", "deflection_eta_arcsec"):  # null clears (astronomical again)
        if k in body.model_fields_set:
            values[k] = getattr(body, k)
    one = both_or_neither_deflection(values.get("deflection_xi_arcsec", row.deflection_xi_arcsec),
                                     values.get("deflection_eta_arcsec", row.deflection_eta_arcsec))
    if one:
        raise ApiError(422, _ONE_COMPONENT, one)
    repo.update(db, who, row, values)
    commit(db)
    return row
