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


#: -500 and 9000 as numbers (not inside longer ones such as 90000 or 0.9000)
HEIGHT_LITERAL = re.compile(r"(?<!\d)(?<!\d\.)(-500|9000)(\.0+)?(?!\d|\.\d)")


def test_the_height_range_is_written_only_in_ranges():
    """No check writes the height range out: only ranges.py declares it (and the message
    catalog quotes it in its texts, checked against the declaration below)."""
    found = sorted(name for name, text in _sources().items() if HEIGHT_LITERAL.search(text))
    assert found == ["messages.py", "ranges.py"]


def test_the_messages_quote_the_declared_height_range():
    from starcal.messages import MESSAGES
    from starcal.ranges import HEIGHT_M_RANGE

    quoting = {code: text for code, text in MESSAGES.items() if HEIGHT_LITERAL.search(text)}
    assert set(quoting) == {"planning.height", "tpoint_file.height"}
    assert f"[{HEIGHT_M_RANGE.min:g}, {HEIGHT_M_RANGE.max:g}]" in quoting["planning.height"]
    assert f"({HEIGHT_M_RANGE})" in quoting["tpoint_file.height"]


def test_difference_limit_is_defined_once():
    found = [name for name, text in _sources().items() if re.search(r"^def difference_limit\(", text, re.M)]
    assert found == ["standards/checker.py"]

