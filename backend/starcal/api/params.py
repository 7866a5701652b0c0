"""Path and query parameters every router shares."""

from __future__ import annotations

from typing import Annotated

from fastapi import Path, Query

from ..ranges import MAX_ID

PathId = Annotated[int, Path(ge=1, le=MAX_ID, description="Record id")]
QueryId = Annotated[int | None, Query(ge=1, le=MAX_ID)]
