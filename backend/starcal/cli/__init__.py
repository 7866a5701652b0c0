"""``starcal``: the command line. One module per command group, each with ``register``.

Exit status, for every command: 0 done; 2 a usage or input error (bad arguments, an
unreadable or invalid file, a port already in use — :class:`~starcal.errors.InputError`), with
a message on stderr naming the argument or field and nothing on stdout; 141 (128 + SIGPIPE,
as other Unix tools) when the reader of the output went away, e.g. ``| head``, silently; 1 an
unexpected failure (a bug: the traceback is printed).

Text output (without ``--json``) rounds numbers for people (:mod:`.text`); ``--json`` keeps
full precision. To add a command, write ``starcal/cli/<name>.py`` with
``register(subparsers)`` and add its name to :data:`COMMANDS`.
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import sys
from typing import NoReturn

from .. import __version__
from ..errors import InputError, Problem

#: command modules (starcal.cli.<name>), each defining ``register(subparsers)``
COMMANDS = ("serve", "observe", "eop", "catalog", "reduce", "pointing", "personal_equation", "backup",
            "user", "push")


def refused_problem(item: dict, where: str | None, status: int) -> Problem:
    """One item of a server's refusal: its code and params nested (``client.refused``) when this
    client knows the code and they give the server's own text, else that text as a detail."""
    from ..messages import MESSAGES, render

    code, params, message = item.get("code"), item.get("params"), str(item.get("message") or "")
    if isinstance(code, str) and code in MESSAGES and isinstance(params, dict):
        try:
            same = render(code, params) == message
        except (KeyError, IndexError, TypeError, ValueError):  # params of another version
            same = False
        if same:
            return Problem.of("client.refused", where, problem={"code": code, "params": params},
                              status=status)
    return Problem.of("client.refused_text", where, detail=message, status=status)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # argparse's default exit is 2 as well
        self.print_usage(sys.stderr)
        self.exit(2, f"starcal: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="starcal", description="Calibrate instruments against the stars.")
    parser.add_argument("--version", action="version", version=f"starcal {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name in COMMANDS:
        importlib.import_module(f"{__name__}.{name}").register(sub)
    return parser


#: exit status when stdout's reader has gone (128 + SIGPIPE)
EXIT_BROKEN_PIPE = 141


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        rc = int(args.func(args) or 0)
        sys.stdout.flush()  # a closed pipe shows here, not at interpreter exit
        return rc
    except BrokenPipeError:
        _silence_stdout()
        return EXIT_BROKEN_PIPE
    except InputError as exc:
        as_json = getattr(args, "json", False)
        if as_json:
            print(json.dumps({"error": exc.to_dict()["detail"]}, ensure_ascii=False), file=sys.stderr)
        for p in exc.problems:
            where = f"{p.field}: " if p.field else ""
            print(f"starcal: error: {where}{p.message}", file=sys.stderr)
        return 2


def _silence_stdout() -> None:
    """After a broken pipe: point stdout at /dev/null so Python's final flush stays quiet."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):  # stdout without a file descriptor (tests capture it)
        pass


def emit(obj, as_json: bool, text: str | None = None) -> None:
    """Print ``obj`` as JSON (``--json``) or ``text`` for people."""
    if as_json or text is None:
        print(json.dumps(obj, ensure_ascii=False, indent=2, allow_nan=False))
    else:
        print(text)
