"""``GET /api/v1/methods``: the registered reduction methods (:mod:`starcal.methods`), and
``GET /api/v1/schemas/report``: the JSON schema ``starcal-report/1`` of their reports."""

from __future__ import annotations

from typing import Any, Literal

from fastapi import APIRouter
from pydantic import BaseModel, Field

from ... import methods
from ...services import reports
from ..deps import CurrentUser
from ..errors import ERROR_RESPONSES

router = APIRouter(prefix="/api/v1", tags=["methods"], responses=ERROR_RESPONSES)


class MethodOut(BaseModel):
    name: str
    kind: Literal["pointing", "personal_equation"]
    label_key: str = Field(description="The apps' i18n key of the method's name")
    label: str = Field(description="The name in English")
    quantities: list[str] = Field(description="Report numbers the history reads")
    series: list[str] = Field(description="History series (pointing methods)")
    result_list: str = Field(description="The report's list of per-item rows (results CSV)")
    report_model: str


@router.get("/methods", response_model=list[MethodOut], summary="The registered reduction methods")
def list_methods(who: CurrentUser) -> list[MethodOut]:
    return [MethodOut(name=s.name, kind=s.kind, label_key=s.label_key, label=s.label,
                      quantities=list(s.quantities), series=[x.quantity for x in s.series],
                      result_list=s.result_list, report_model=s.report_model.__name__)
            for s in methods.all_methods()]


@router.get("/schemas/report", response_model=dict[str, Any],
            summary="The JSON schema starcal-report/1 of reduction reports")
def report_schema() -> dict[str, Any]:
    """Public, like the OpenAPI document: one of the registered methods' reports."""
    return reports.json_schema()
