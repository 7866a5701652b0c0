"""The None cases the type check found in the services are answered, not AttributeErrors:
a pointing fit given no source is a 422 naming the field (the API's body model refuses it
first; the service does not rely on that)."""

from __future__ import annotations

from types import SimpleNamespace
from unittest.mock import Mock

import pytest
from starcal.services import pointing
from starcal.services.errors import ApiError


def test_a_fit_with_no_source_is_a_422_naming_the_document():
    body = SimpleNamespace(document=None, session_id=None, tpoint=None, terms=["IA", "IE"], excluded=None,
                           fixed={}, iterate=False, clip_sigma=3.0, correlation_limit=0.95,
                           azimuth_convention=None)
    db = Mock()
    with pytest.raises(ApiError) as err:
        pointing.fit(None, db, body)
    (problem,) = err.value.problems
    assert (err.value.status, problem.field, problem.code) == (422, "document", "pointing.one_source")
    assert problem.message.startswith("give exactly one of tpoint") and problem.message.endswith("got none")
    db.rollback.assert_called_once()  # the look-ups' transaction ended before the refusal
