"""`reduce_document` on a decoded dict: the shared entry point of the CLI and the API."""

from __future__ import annotations

import copy

import pytest
from generators.arc_truth import make_night
from starcal.errors import InputError
from starcal.reductions import reduce_document


@pytest.fixture(scope="module")
def night():
    return make_night(81, n_pairs=4, options={"pairing": "preceding"})


def test_dict_with_skip_option_skips_unparseable_sightings(night):
    doc = copy.deepcopy(night.doc)
    doc["sightings"][3]["azimuth_deg"] = "north-ish"
    with pytest.raises(InputError) as info:
        reduce_document(doc)
    assert info.value.problems[0].field == "sightings[3].azimuth_deg"
    doc["options"] = {**doc.get("options", {}), "skip_bad_sightings": True}
    report = reduce_document(doc)
    assert [s["sighting"] for s in report["skipped"]] == [3]
    assert report["n_pairs"] == 3


def test_unknown_method_is_named():
    with pytest.raises(InputError) as info:
        reduce_document({"format": "starcal-observations/1", "method": "sextant",
                         "sightings": [{"target": "Polaris", "azimuth_deg": 0, "elevation_deg": 40}]})
    assert info.value.problems[0].field == "method"
