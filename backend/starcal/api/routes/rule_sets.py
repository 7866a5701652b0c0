"""``GET /api/v1/rule-sets``: the standards' rule sets an instrument's ``pe_rule_set`` and
``pe_grade`` may name (:mod:`starcal.standards`)."""

from __future__ import annotations

from fastapi import APIRouter

from ...schemas import RuleSetOut
from ...services import rule_sets as service
from ..deps import CurrentUser
from ..errors import ERROR_RESPONSES

router = APIRouter(prefix="/api/v1", tags=["rule sets"], responses=ERROR_RESPONSES)


@router.get("/rule-sets", response_model=list[RuleSetOut], summary="The shipped rule sets (standard, grade)")
def list_rule_sets(who: CurrentUser) -> list[RuleSetOut]:
    return service.rule_sets()
