"""Star catalogs: list, search stars (name, HIP, sky box), import CSV or OS-BSC, edit (the
default among them), delete an unused one."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Query, Response

from ...db import catalogs
from ...db import models as m
from ...ranges import DECLINATION_DEG_RANGE
from ...schemas import CatalogImport, CatalogOut, CatalogPatch, StarOut
from ...services import registers as service
from ...services.common import get_or_404
from ..deps import CurrentUser, DbSession, Supervisor
from ..errors import ERROR_RESPONSES
from ..params import PathId

router = APIRouter(prefix="/api/v1/catalogs", tags=["catalogs"], responses=ERROR_RESPONSES)


@router.get("", response_model=list[CatalogOut])
def list_catalogs(who: CurrentUser, db: DbSession) -> list[m.StarCatalog]:
    return list(catalogs.list_catalogs(db))


@router.get("/{catalog_id}", response_model=CatalogOut)
def get_catalog(catalog_id: PathId, who: CurrentUser, db: DbSession) -> m.StarCatalog:
    return get_or_404(db, m.StarCatalog, catalog_id, "catalog")


@router.get("/{catalog_id}/stars", response_model=list[StarOut])
def search_stars(
    catalog_id: PathId, who: CurrentUser, db: DbSession,
    q: Annotated[str | None, Query(max_length=64, description="Name, Bayer or HIP text")] = None,
    hip: Annotated[int | None, Query(ge=1, le=10_000_000)] = None,
    ra_min_deg: Annotated[float | None, Query(ge=0, le=360)] = None,
    ra_max_deg: Annotated[float | None, Query(ge=0, le=360)] = None,
    dec_min_deg: Annotated[float | None, Query(**DECLINATION_DEG_RANGE.bounds)] = None,
    dec_max_deg: Annotated[float | None, Query(**DECLINATION_DEG_RANGE.bounds)] = None,
    mag_max: Annotated[float | None, Query(ge=-2, le=20)] = None,
    limit: Annotated[int, Query(ge=1, le=1000)] = 50, offset: Annotated[int, Query(ge=0)] = 0,
) -> list[m.Star]:
    """Stars brightest first; a box with ``ra_min_deg > ra_max_deg`` crosses 0h."""
    return service.search_stars(db, catalog_id, q=q, hip=hip, ra_min_deg=ra_min_deg, ra_max_deg=ra_max_deg,
                                dec_min_deg=dec_min_deg, dec_max_deg=dec_max_deg, mag_max=mag_max,
                                limit=limit, offset=offset)


@router.post("", response_model=CatalogOut, status_code=201)
def import_catalog(body: CatalogImport, who: Supervisor, db: DbSession) -> m.StarCatalog:
    """Import a catalog file: the StarCal CSV or the OS-BSC fixed-width format."""
    return service.import_catalog(db, who, body.name, body.format, body.content, body.description)


@router.patch("/{catalog_id}", response_model=CatalogOut)
def patch_catalog(catalog_id: PathId, body: CatalogPatch, who: Supervisor, db: DbSession) -> m.StarCatalog:
    """Rename or describe a catalog, or make it the default (exactly one is)."""
    return service.patch_catalog(db, who, catalog_id, body.model_dump(exclude_unset=True))


@router.delete("/{catalog_id}", status_code=204, response_model=None,
               responses={204: {"description": "Deleted"}})
def delete_catalog(catalog_id: PathId, who: Supervisor, db: DbSession) -> Response:
    """Delete an imported catalog and its stars: not the built-in one, not the default, and
    none a session uses (audited)."""
    service.delete_register_row(db, who, m.StarCatalog, catalog_id)
    return Response(status_code=204)
