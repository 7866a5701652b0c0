"""``starcal reduce FILE [--json]``: reduce an exchange-format file (docs/design.md §4).

Without ``--json`` a summary for people (:mod:`.summary`); with it the whole report.

``--option KEY=VALUE`` (repeatable) sets ``options.KEY`` over the file's own, VALUE read as
JSON when it is JSON (``mode=classic`` is text, ``pointing_model={"IE": -20}`` an object),
e.g. ``--option fit_pointing_terms=IE,CA,NPAE`` for the research-mode fit."""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

from ..errors import InputError


def register(sub) -> None:
    p = sub.add_parser("reduce", help="reduce a starcal-observations/1 file")
    p.add_argument("file", help="exchange-format JSON file ('-' for stdin)")
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    p.add_argument("--skip-bad", action="store_true",
                   help="reduce the valid sightings and list the skipped ones in the report")
    p.add_argument("--option", action="append", default=[], metavar="KEY=VALUE",
                   help="set options.KEY (VALUE as JSON, else text), e.g. mode=classic, "
                        "fit_pointing_terms=IE,CA,NPAE; repeatable")
    p.set_defaults(func=run)


_KEY = re.compile(r"^[a-z][a-z0-9_]*$")


def parse_options(items: list[str]) -> dict:
    """``["mode=classic", 'pointing_model={"IE": -20}']`` → options (InputError naming --option)."""
    out: dict = {}
    for item in items:
        key, sep, value = item.partition("=")
        key = key.strip()
        if not sep or not _KEY.match(key):
            raise InputError.of("reduce.option_syntax", "--option", item=item)
        try:
            out[key] = json.loads(value)
        except json.JSONDecodeError:
            out[key] = value
    return out


def run(args: argparse.Namespace) -> int:
    from ..config import get_settings
    from ..exchange import loads
    from ..reductions import ReductionContext, reduce_document
    from . import emit
    from .summary import summarize

    if args.file == "-":
        text = sys.stdin.read()
    else:
        path = Path(args.file)
        if not path.is_file():
            raise InputError.of("eop.no_such_file", "FILE", path=path)
        text = path.read_text(encoding="utf-8")
    doc = loads(text, skip_bad=args.skip_bad, options=parse_options(args.option))
    if args.skip_bad:
        doc.options = {**doc.options, "skip_bad_sightings": True}
    report = reduce_document(doc, ReductionContext(eop_dir=get_settings().eop_dir))
    emit(report, args.json, summarize(report))
    return 0

