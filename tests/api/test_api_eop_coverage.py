"""What an IERS upload measures and predicts, stored at upload (SQLite and PostgreSQL).

``measured_until_mjd`` / ``predicted_from_mjd`` of ``POST /api/v1/eop`` and ``GET /api/v1/eop``
equal what the file's own flag columns say (readme.finals2000A: polar motion flag in column 17,
UT1−UTC flag in column 58, ``I`` measured, ``P`` predicted) and what astropy's reader finds
(``predictive_index``); the description and the reduction provenance state the same days.
"""

from __future__ import annotations

from pathlib import Path

from astropy.time import Time
from astropy.utils import iers
from generators.arc_truth import make_night

LINES = Path(iers.IERS_A_FILE).read_text().splitlines()


def by_columns(text: str) -> tuple[float, float]:
    """(last MJD with both flags I, first MJD with either flag P), read off the fixed columns."""
    rows = [(float(line[7:15]), line[16:17], line[57:58]) for line in text.splitlines()
            if line.strip() and line[57:58].strip()]
    measured = [mjd for mjd, pm, ut1 in rows if pm == "I" and ut1 == "I"]
    predicted = [mjd for mjd, pm, ut1 in rows if "P" in (pm, ut1)]
    return max(measured), min(predicted)


def by_astropy(text: str, tmp_path: Path) -> tuple[float, float]:
    path = tmp_path / "finals2000A.test"
    path.write_text(text)
    table = iers.IERS_A.open(str(path))
    first_predicted = table.meta["predictive_index"]
    return float(table["MJD"][first_predicted - 1].value), float(table["MJD"][first_predicted].value)


def iso(mjd: float) -> str:
    return Time(mjd, format="mjd", scale="utc").strftime("%Y-%m-%d")


def recent(shift_ut1_prediction: bool = False) -> str:
    """The bundled table's last 800 rows; optionally UT1−UTC predicted one day before polar motion."""
    lines = [line for line in LINES if line[57:58].strip()][-2400:]  # from 2021 (the test night: 2022)
    if shift_ut1_prediction:
        first_p = next(i for i, line in enumerate(lines) if line[57:58] == "P")
        line = lines[first_p - 1]
        lines[first_p - 1] = line[:57] + "P" + line[58:]
    return "\n".join(lines) + "\n"


def test_the_upload_states_what_is_measured_and_predicted(api, tmp_path):
    text = recent()
    until, since = by_columns(text)
    assert (until, since) == by_astropy(text, tmp_path) and since == until + 1
    r = api.client.post("/api/v1/eop", json={"filename": "finals2000A.data", "content": text},
                        headers=api.h("supervisor"))
    assert r.status_code == 201, r.text
    up = r.json()
    assert up["measured_until_mjd"] == until and up["predicted_from_mjd"] == since
    assert f"measured until {iso(until)}, predicted from {iso(since)}" in up["description"]
    listed = api.client.get("/api/v1/eop", headers=api.h("observer")).json()
    (listed,) = [u for u in listed if u["id"] == up["id"]]
    assert listed["measured_until_mjd"] == until and listed["predicted_from_mjd"] == since
    # a reduction of a night the upload covers names it, and the same days, in its provenance
    night = make_night(8, n_pairs=4)
    night_mjd = Time(night.doc["sightings"][0]["utc"].rstrip("Z"), scale="utc").mjd
    assert float(text[7:15]) < night_mjd < until
    r = api.client.post("/api/v1/reductions", json=night.doc, headers=api.h("observer"))
    assert r.status_code == 200, r.text
    prov = r.json()["provenance"]
    assert prov["eop_upload"]["id"] == up["id"] and prov["eop"]["source"] == "user"
    assert f"measured until {iso(until)}, predicted from {iso(since)}" in prov["eop"]["sources"][0]
    assert prov["eop"]["predicted"] is False  # the night lies in the measured part


def test_ut1_predicted_before_polar_motion(api, tmp_path):
    text = recent(shift_ut1_prediction=True)
    until, since = by_columns(text)
    assert (until, since) == by_astropy(text, tmp_path)
    plain_until, plain_since = by_columns(recent())
    assert (until, since) == (plain_until - 1, plain_since - 1)
    r = api.client.post("/api/v1/eop", json={"filename": "finals-early.data", "content": text},
                        headers=api.h("supervisor"))
    assert r.status_code == 201, r.text
    assert (r.json()["measured_until_mjd"], r.json()["predicted_from_mjd"]) == (until, since)
