"""``GET /api/v1/audit``: the audit log (who, what, when, before/after), for supervisors."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Query

from ...db import audit as audit_log
from ...schemas import AuditOut
from ..deps import DbSession, Supervisor
from ..errors import ERROR_RESPONSES
from ..params import QueryId

router = APIRouter(prefix="/api/v1/audit", tags=["audit"], responses=ERROR_RESPONSES)


@router.get("", response_model=list[AuditOut])
def list_audit(
    who: Supervisor, db: DbSession,
    entity: Annotated[str | None, Query(max_length=32, description="Table, e.g. sessions")] = None,
    entity_id: QueryId = None,
    limit: Annotated[int, Query(ge=1, le=1000)] = 200, offset: Annotated[int, Query(ge=0)] = 0,
) -> list:
    return list(audit_log.list_audit(db, entity, entity_id, limit, offset))
