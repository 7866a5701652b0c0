"""Run in a subprocess by test_method_registry.py: a toy method registered before StarCal's
modules are imported, with only its registry entry, its reducer and its report model, served
by the real app on a fresh SQLite database. Prints what the API answered as JSON.

The toy reducer: ``toy_offset_arcsec`` = mean elevation as read − 45°, in arcsec, and its
sample σ over the sightings not excluded; one ``items`` row per sighting.
"""

from __future__ import annotations

import json
import statistics
import sys
import tempfile
from pathlib import Path
from typing import Any, Literal

from starcal import methods
from starcal.reports.common import ReportBase


class ToyReport(ReportBase):
    method: Literal["toy_offset"]
    toy_offset_arcsec: float | None
    toy_sigma_arcsec: float | None = None
    n_items: int
    items: list[dict[str, Any]] = []


def toy_reduce(doc: Any, ctx: Any) -> dict:
    used = [s for s in doc.sightings if not s.excluded]
    offsets = [(s.elevation_deg - 45.0) * 3600.0 for s in used]
    return {"method": "toy_offset", "toy_offset_arcsec": statistics.fmean(offsets),
            "toy_sigma_arcsec": statistics.stdev(offsets) if len(offsets) > 1 else None,
            "n_items": len(used), "items": [{"target": s.target, "offset_arcsec": o}
                                            for s, o in zip(used, offsets, strict=True)],
            "warnings": [], "provenance": {"software": "toy"}}


methods.register(methods.MethodSpec(
    name="toy_offset", reducer=toy_reduce, report_model=ToyReport, kind="pointing",
    quantities=("toy_offset_arcsec", "toy_sigma_arcsec", "n_items"),
    series=(methods.PointingSeries("toy_offset", "toy_offset_arcsec", "toy_sigma_arcsec", "n_items"),),
    result_list="items", label_key="setup.method.toy_offset", label="Toy offset",
))

# only now the rest of StarCal (its value sets derive from the registry when imported)
from fastapi.testclient import TestClient  # noqa: E402
from starcal.api.app import create_app  # noqa: E402
from starcal.api.security import make_token  # noqa: E402
from starcal.config import Settings  # noqa: E402
from starcal.db import audit  # noqa: E402
from starcal.db import models as m  # noqa: E402
from starcal.db.base import Base  # noqa: E402
from starcal.db.session import Database  # noqa: E402


def main(elevations: list[list[float]]) -> dict:
    tmp = Path(tempfile.mkdtemp())
    url = f"sqlite:///{tmp / 'toy.db'}"
    db = Database(url)
    Base.metadata.create_all(db.engine)  # the check constraint from the registry: toy_offset allowed
    with db.session() as s:
        obs = audit.create(s, None, m.User(username="toy-observer", role="observer", password_hash="x"))
        ins = audit.create(s, None, m.Instrument(kind="theodolite", model="T", serial="TOY-1", owner=""))
        s.commit()
        obs_id, ins_id = obs.id, ins.id
    settings = Settings(data_dir=tmp, database_url=url, secret_key="toy-secret-key-0123456789abcdef",
                        warm_history_on_start=False)
    client = TestClient(create_app(settings, db), raise_server_exceptions=False)
    h = {"Authorization": "Bearer " + make_token(client.app.state.secret_key, obs_id, "toy-observer", 3600)}
    out: dict = {"reports": [], "sessions": []}
    for k, els in enumerate(elevations):
        sess = client.post("/api/v1/sessions", json={"method": "toy_offset", "instrument_id": ins_id,
                                                     "title": f"toy {k}"}, headers=h).json()
        sightings = [{"target": "Vega", "utc": f"2024-05-0{k + 1}T20:{i:02d}:00Z", "azimuth_deg": 90.0,
                      "elevation_deg": el, "client_id": f"toy-{k}-{i}"} for i, el in enumerate(els)]
        client.post(f"/api/v1/sessions/{sess['id']}/sightings", json=sightings, headers=h).raise_for_status()
        red = client.post(f"/api/v1/sessions/{sess['id']}/reduce", json={}, headers=h)
        out["reports"].append({"status": red.status_code, "body": red.json()})
        submit = client.patch(f"/api/v1/sessions/{sess['id']}", json={"status": "submitted"}, headers=h)
        submit.raise_for_status()
        out["sessions"].append(sess["id"])
    out["stateless"] = client.post("/api/v1/reductions", headers=h, json={
        "format": "starcal-observations/1", "method": "toy_offset",
        "sightings": [{"target": "Vega", "azimuth_deg": 90.0, "elevation_deg": 45.5}]}).json()
    out["history"] = client.get("/api/v1/history/pointing", headers=h).json()
    out["history_csv"] = client.get("/api/v1/exports/history.csv", headers=h).text
    out["results_csv"] = client.get(f"/api/v1/exports/sessions/{out['sessions'][0]}.csv?part=results",
                                    headers=h).text
    out["methods"] = client.get("/api/v1/methods", headers=h).json()
    out["schema"] = client.get("/api/v1/schemas/report").json()
    out["unknown"] = client.post("/api/v1/sessions", json={"method": "sextant"}, headers=h).json()
    return out


if __name__ == "__main__":
    print(json.dumps(main(json.loads(sys.argv[1]))))
