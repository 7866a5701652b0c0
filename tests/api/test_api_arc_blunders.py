"""A session with a wrong-star sighting: the stored reduction rejects and names it (REST).

The night comes from the independent atco13 generator: one star sighting reads a catalog
neighbour 1–4° away under the planned name (generators/arc_truth.py, ``blunders``).
"""

from __future__ import annotations

import numpy as np
import pytest
from generators.arc_truth import make_night

BASE = "/api/v1/sessions"


def test_stored_reduction_lists_the_rejection_and_keeps_it_out_of_delta(api):
    night = make_night(21, n_pairs=8, blunders=("star",))
    blunder = night.blunders["star"]
    r = api.client.post(BASE, json={"method": "arc_length", "title": "blunder night",
                                    "site": blunder.doc["site"]}, headers=api.h("observer"))
    assert r.status_code == 201, r.text
    url = f"{BASE}/{r.json()['id']}"
    sent = [{**s, "client_id": f"blunder-{i}"} for i, s in enumerate(blunder.doc["sightings"])]
    api.client.post(f"{url}/sightings", json=sent, headers=api.h("observer")).raise_for_status()
    stored = api.client.post(f"{url}/reduce", json={}, headers=api.h("observer"))
    assert stored.status_code == 201, stored.text
    report = stored.json()["report"]
    (entry,) = report["rejected"]
    assert set(entry) == {"index", "target", "residual_arcsec", "reason", "identified_as"}
    assert entry["index"] == blunder.index and entry["identified_as"]["hip"] == blunder.hip
    assert set(entry["identified_as"]) == {"hip", "name", "residual_arcsec"}
    assert report["n_pairs"] == 7 and report["n_rejected_pairs"] == 1
    diff = [p["d_minus_k_arcsec"] for p in report["pairs"]]
    assert report["pointing_error_arcsec"] == pytest.approx(np.mean(diff), abs=1e-9)
    stateless = api.client.post("/api/v1/reductions", json=blunder.doc, headers=api.h("observer"))
    assert stateless.json()["rejected"] == report["rejected"]
