"""What every reduction report shares: the method, warnings, the provenance, rule checks.

Models are open (``extra="allow"``): a reducer may add fields; the ones declared here are
typed, and reading them through the model is how the web layer uses a report."""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field

#: the name of the published schema of these reports (docs/schemas/starcal-report-1.json)
REPORT_FORMAT = "starcal-report/1"


class Open(BaseModel):
    model_config = ConfigDict(extra="allow")


class Provenance(Open):
    """How the report was made: software, catalog, EOP source, refraction model."""

    software: str | None = None
    catalog: dict[str, Any] | None = None
    eop: dict[str, Any] | None = None
    refraction: dict[str, Any] | None = None
    eop_upload: dict[str, Any] | None = Field(default=None, description="The EOP upload in use (API)")
    pointing_model: dict[str, Any] | None = Field(default=None, description="A stored model applied")


class Check(Open):
    """One rule of a rule set against the result."""

    rule: str
    value: Any = None
    limit: Any = None
    unit: str | None = None
    op: str | None = None
    passed: bool | None = None
    scope: str | None = None
    text: str | None = None


class ReportBase(Open):
    method: str
    warnings: list[str] = Field(default_factory=list)
    provenance: Provenance | None = None
    checks: list[Check] | None = None
