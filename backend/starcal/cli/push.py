"""``starcal push FILE --server URL``: send an exchange-format file, or drain a spool, with
the station key in ``STARCAL_API_KEY``.

An exchange file goes into ``--session ID`` (or a new session, ``--create-session``, made
from the file's method, site, EOP and options). Sightings without a ``client_id`` get
``UUIDv5(station, "<file SHA-256>/<index>")`` (``--station``, default ``file``), so pushing
the same file again stores nothing twice. With ``--spool PATH`` the file goes into that
spool first: if the server is unreachable the sightings wait there for ``starcal push PATH``.
A spool file (SQLite) as FILE is drained in order. Exit 0: all sent; 1: server unreachable
(nothing lost: push again); 2: bad usage, bad input or a refusal by the server.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import sys
from pathlib import Path

from ..errors import InputError, Problem
from . import refused_problem

ENV_KEY = "STARCAL_API_KEY"


def register(sub) -> None:
    p = sub.add_parser("push", help="send an exchange file or a spool to a StarCal server (station key)")
    p.add_argument("file", help="exchange-format JSON file, or a station spool (SQLite) to drain")
    p.add_argument("--server", required=True, help="StarCal server, e.g. http://starcal:8000")
    p.add_argument("--session", type=int, default=None, help="session id to store the file's sightings in")
    p.add_argument("--create-session", action="store_true",
                   help="create a session from the file (method, site, eop, options) and store into it")
    p.add_argument("--station", default="file",
                   help="station name for the client ids of sightings without one (default 'file')")
    p.add_argument("--spool", type=Path, default=None,
                   help="keep the file's sightings in this spool first (drained by a later push)")
    p.add_argument("--batch", type=int, default=1000, help="sightings per request, 1..10000 (default 1000)")
    p.add_argument("--attempts", type=int, default=8, help="tries per request before giving up (default 8)")
    p.add_argument("--json", action="store_true", help="print the outcome as JSON")
    p.set_defaults(func=run)


def _key() -> str:
    key = os.environ.get(ENV_KEY, "").strip()
    if not key:
        raise InputError.of("push.no_key", ENV_KEY, env_key=ENV_KEY)
    return key


def _server(url: str) -> str:
    if not url.startswith(("http://", "https://")):
        raise InputError.of("push.server_url", "--server", url=url)
    return url


def _refused(exc, where: str) -> InputError:
    """A server refusal as an InputError (exit 2), its fields kept."""
    problems = [refused_problem(d, d.get("field") or where, exc.status)
                for d in exc.detail] or [Problem.of("client.error", where, detail=str(exc))]
    return InputError.collect(problems)


def _file_sightings(path: Path, args: argparse.Namespace) -> tuple[dict, list[dict]]:
    """The document and its sightings, each with its client_id (validated as the server would)."""
    from ..client import client_id
    from ..exchange import loads

    data = path.read_bytes()
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise InputError.of("push.not_json", "FILE", path=path) from None
    doc = loads(text)  # every bad field named, exit 2
    raw = json.loads(text)  # valid now: the sightings are sent exactly as written
    digest = hashlib.sha256(data).hexdigest()
    rows = [{**s, "client_id": s.get("client_id") or client_id(args.station, f"{digest}/{i}")}
            for i, s in enumerate(raw["sightings"])]
    return doc.model_dump(mode="json", exclude_none=True), rows


def run(args: argparse.Namespace) -> int:
    from ..client import Backoff, Refused, StationClient, Unreachable
    from ..client.spool import MAX_BATCH, is_spool_file
    from . import emit

    if not 1 <= args.batch <= MAX_BATCH:
        raise InputError.of("push.batch", "--batch", max_batch=MAX_BATCH)
    if args.attempts < 1:
        raise InputError.of("push.attempts", "--attempts")
    path = Path(args.file)
    if not path.is_file():
        raise InputError.of("eop.no_such_file", "FILE", path=path)
    client = StationClient(_server(args.server), _key(), backoff=Backoff(attempts=args.attempts))
    out: dict = {"server": client.server}
    try:
        if is_spool_file(path):
            if args.session is not None or args.create_session or args.spool is not None:
                raise InputError.of("push.spool_session", "FILE")
            spool = _open_spool(path, "FILE")
        else:
            if (args.session is None) == (not args.create_session):
                raise InputError.of("push.session_needed", "--session")
            doc, rows = _file_sightings(path, args)
            session_id = args.session
            if args.create_session:
                body = {k: doc[k] for k in ("method", "site", "eop", "options") if doc.get(k)}
                body["title"] = f"pushed {path.name}"
                try:
                    session_id = client.create_session(body)["id"]
                except Refused as exc:
                    raise _refused(exc, "--create-session") from None
                except Unreachable as exc:
                    print(f"starcal: error: server unreachable, no session created: {exc}", file=sys.stderr)
                    return 1
                out["created_session"] = True
            out["session_id"] = session_id
            spool = _open_spool(args.spool, "--spool") if args.spool else _open_spool(":memory:", "")
            spool.add(session_id, rows)
        with spool:
            try:
                result = spool.drain(client, args.batch)
            except Refused as exc:
                err = _refused(exc, "sightings")
                if out.get("created_session"):
                    err.problems.append(Problem.of("push.created_empty",
                                                   "--create-session",
                                                   session_id=out['session_id']))
                raise err from None
    finally:
        client.close()
    out.update(result.to_dict())
    text = (f"starcal push: {result.sent} sent ({result.stored_now} stored now, "
            f"{result.already_stored} already stored) in {result.requests} requests; "
            f"{result.pending} pending")
    if result.unreachable:
        kept = f"kept in {args.spool or path}" if (args.spool or is_spool_file(path)) else \
            "nothing was lost: push the file again (its client ids do not change)"
        print(f"starcal: error: server unreachable: {result.unreachable}; {result.pending} sightings "
              f"not sent, {kept}", file=sys.stderr)
        emit(out, args.json, text)
        return 1
    emit(out, args.json, text)
    return 0


def _open_spool(path, field: str):
    from ..client import Spool

    try:
        return Spool(path)
    except (ValueError, OSError) as exc:
        raise InputError.of("client.error", field, detail=str(exc)) from None
