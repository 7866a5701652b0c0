"""``starcal``: the command line. One module per command group, each with ``register``.

Errors StarCal understands (:class:`~starcal.errors.InputError`) end the program with
exit status 2 and a message naming the argument or field; nothing is printed to stdout.
"""

from __future__ import annotations

import argparse
import importlib
import json
import sys

from ..errors import InputError

#: command modules (starcal.cli.<name>), each defining ``register(subparsers)``
COMMANDS = ("serve", "observe", "eop", "catalog", "reduce", "pointing", "personal_equation", "backup")


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # argparse's default exit is 2 as well
        self.print_usage(sys.stderr)
        self.exit(2, f"starcal: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="starcal", description="Calibrate instruments against the stars.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name in COMMANDS:
        importlib.import_module(f"{__name__}.{name}").register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except InputError as exc:
        as_json = getattr(args, "json", False)
        if as_json:
            print(json.dumps({"error": exc.to_dict()["detail"]}, ensure_ascii=False), file=sys.stderr)
        for p in exc.problems:
            where = f"{p.field}: " if p.field else ""
            print(f"starcal: error: {where}{p.message}", file=sys.stderr)
        return 2


def emit(obj, as_json: bool, text: str | None = None) -> None:
    """Print ``obj`` as JSON (``--json``) or ``text`` for people."""
    if as_json or text is None:
        print(json.dumps(obj, ensure_ascii=False, indent=2, allow_nan=False))
    else:
        print(text)
