"""Constants the issue found repeated are declared once: the validated ranges in
`starcal/ranges.py` (the height range was written out in 11 places), the rule sets'
`difference_limit` formula in `starcal/standards/checker.py`. (The reducer dispatch through the
method registry is tests/core/reductions/test_reduce_dispatch.py's.)"""

from __future__ import annotations

import re

from ops_support import REPO

PACKAGE = REPO / "backend" / "starcal"


def _sources() -> dict[str, str]:
    return {p.relative_to(PACKAGE).as_posix(): p.read_text(encoding="utf-8") for p in PACKAGE.rglob("*.py")}


def test_the_height_range_is_written_only_in_ranges():
    # -500 and 9000 as numbers (not inside longer ones such as 90000 or 0.9000)
    height = re.compile(r"(?<![\d.])(-500|9000)(\.0*)?(?![\d.])")
    found = sorted(name for name, text in _sources().items() if height.search(text))
    assert found == ["ranges.py"]


def test_difference_limit_is_defined_once():
    found = [name for name, text in _sources().items() if re.search(r"^def difference_limit\(", text, re.M)]
    assert found == ["standards/checker.py"]

