"""Reports as typed models: each method's report model from the registry
(:mod:`starcal.methods`), their discriminated union and its published JSON schema
``starcal-report/1`` (docs/schemas/starcal-report-1.json, ``GET /api/v1/schemas/report``)."""

from __future__ import annotations

from functools import lru_cache
from typing import Annotated, Any, Union

from pydantic import BaseModel, Field, TypeAdapter, ValidationError

from .. import methods
from ..reports import REPORT_FORMAT


class ReportInvalid(RuntimeError):
    """A reducer's report does not match its method's model (a bug: the server answers 500)."""


@lru_cache(maxsize=1)
def _adapter(key: tuple[str, ...]) -> TypeAdapter:
    models = tuple(methods.get(name).report_model for name in key)
    union = models[0] if len(models) == 1 else Annotated[Union[models], Field(discriminator="method")]  # noqa: UP007
    return TypeAdapter(union)


def adapter() -> TypeAdapter:
    """The discriminated union (on ``method``) of every registered method's report model."""
    return _adapter(methods.names())


def parse(report: dict[str, Any]) -> BaseModel:
    """The report as its method's model (:class:`ReportInvalid` when it is not one)."""
    try:
        return adapter().validate_python(report)
    except ValidationError as exc:
        raise ReportInvalid(f"the {report.get('method')!r} report does not match "
                            f"{REPORT_FORMAT}: {exc}") from exc


def validated(report: dict[str, Any]) -> dict[str, Any]:
    """``report`` unchanged once it validates as its method's model."""
    parse(report)
    return report


def json_schema() -> dict[str, Any]:
    """The JSON schema ``starcal-report/1``: one of the registered methods' reports."""
    schema = adapter().json_schema()
    return {"$schema": "https://json-schema.org/draft/2020-12/schema", "$id": REPORT_FORMAT,
            "title": REPORT_FORMAT, "description": "A StarCal reduction report (one of the registered "
            "methods, told apart by `method`). Fields not declared here may be present.", **schema}
