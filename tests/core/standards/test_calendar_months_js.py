"""The review page's calibration expiry (frontend/review/historyview.js ``addCalendarMonths``)
against the server's calendar months (starcal.standards.months), in node, on 400 random
instants including month ends and 29 February."""

from __future__ import annotations

import json
import shutil
import subprocess
from datetime import UTC, datetime, timedelta
from pathlib import Path

import numpy as np
import pytest
from starcal.standards.months import add_months

MODULE = Path(__file__).resolve().parents[3] / "frontend" / "review" / "historyview.js"
SCRIPT = """
const cases = JSON.parse(process.argv[1]);
import(process.argv[2]).then((m) => {
  console.log(JSON.stringify(cases.map(([iso, months]) => m.addCalendarMonths(iso, months))));
});
"""


def test_review_page_expiry_is_the_servers_calendar_months():
    node = shutil.which("node")
    if node is None:
        pytest.fail("node not found: the review pages' JS is tested with node (20+)")
    rng = np.random.default_rng(17)
    start = datetime(1999, 12, 1, tzinfo=UTC)
    instants = [start + timedelta(seconds=float(s)) for s in rng.uniform(0, 40 * 365.25 * 86400, 360)]
    instants += [datetime(y, m, d, 23, 59, tzinfo=UTC)
                 for y, m, d in [(2024, 1, 31), (2024, 2, 29), (2023, 3, 31), (2024, 12, 31)] * 10]
    cases = [(t.isoformat().replace("+00:00", "Z"), int(k))
             for t, k in zip(instants, rng.integers(1, 37, len(instants)), strict=True)]
    out = subprocess.run([node, "--input-type=module", "-e", SCRIPT, json.dumps(cases), MODULE.as_uri()],
                         capture_output=True, text=True, timeout=60, check=True).stdout
    got = json.loads(out)
    want = [add_months(t, int(k)).date().isoformat() for t, (_, k) in zip(instants, cases, strict=True)]
    assert got == want
