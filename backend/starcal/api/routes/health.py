"""``GET /api/v1/health``: liveness and database reachability (no credentials needed)."""

from __future__ import annotations

from fastapi import APIRouter, Request

from ... import __version__
from ...db.session import reachable
from ...schemas import HealthOut

router = APIRouter(prefix="/api/v1", tags=["health"])


@router.get("/health", response_model=HealthOut)
def health(request: Request) -> HealthOut:
    database = request.app.state.database
    ok = reachable(database)
    return HealthOut(status="ok" if ok else "degraded", version=__version__,
                     database=database.engine.dialect.name, database_ok=ok)
