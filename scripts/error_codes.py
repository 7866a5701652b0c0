"""Write the "Error codes" table of docs/api.md from starcal.messages.MESSAGES.

    PYTHONPATH=backend python scripts/error_codes.py        # rewrite the section in place
    PYTHONPATH=backend python scripts/error_codes.py --check  # exit 1 when the doc differs

tests/api/test_error_codes.py runs the check.
"""

from __future__ import annotations

import sys
from pathlib import Path

from starcal.messages import MESSAGES, fields_of

DOC = Path(__file__).resolve().parents[1] / "docs" / "api.md"
START, END = "<!-- error-codes:start -->", "<!-- error-codes:end -->"


def table() -> str:
    rows = ["| code | English template | params |", "|---|---|---|"]
    for code in sorted(MESSAGES):
        template = MESSAGES[code].replace("|", "\\|").replace("\n", " ")
        params = ", ".join(f"`{name}`" for name in fields_of(MESSAGES[code])) or "—"
        rows.append(f"| `{code}` | {template} | {params} |")
    return "\n".join(rows)


def section_of(text: str) -> str:
    return text[text.index(START) + len(START):text.index(END)].strip("\n")


def main(argv: list[str]) -> int:
    text = DOC.read_text(encoding="utf-8")
    if "--check" in argv:
        return 0 if section_of(text) == table() else 1
    head, rest = text.split(START, 1)
    DOC.write_text(f"{head}{START}\n{table()}\n{END}{rest.split(END, 1)[1]}", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
