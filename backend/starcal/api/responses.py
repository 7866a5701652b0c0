"""Answers that skip FastAPI's per-value encoder: orjson JSON and CSV."""

from __future__ import annotations

import orjson
from fastapi.responses import JSONResponse, Response


class FastJSONResponse(JSONResponse):
    """orjson: ~10× faster than json.dumps on thousands of points (NaN/Inf become null)."""

    def render(self, content) -> bytes:
        return orjson.dumps(content)


class CSVResponse(Response):
    media_type = "text/csv"


#: the OpenAPI description of a CSV answer
CSV_DOC = {200: {"content": {"text/csv": {"schema": {"type": "string"}}},
                 "description": "RFC 4180 CSV, UTF-8 with BOM"}}


def csv_response(text: str, filename: str) -> Response:
    """A CSV download: UTF-8 with a BOM (spreadsheets read non-ASCII text), as an attachment."""
    return CSVResponse("\ufeff" + text, media_type="text/csv; charset=utf-8",
                       headers={"Content-Disposition": f'attachment; filename="{filename}"'})
