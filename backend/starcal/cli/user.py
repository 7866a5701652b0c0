"""``starcal user create|passwd|list``: accounts straight in the database (recovery).

Works on STARCAL_DATABASE_URL (default: SQLite in STARCAL_DATA_DIR) without the server,
e.g. when every admin password is lost. A password is read from stdin with
``--password-stdin`` (one line), else asked for on a terminal, else generated and printed
once. ``passwd`` ends every token of the account; every change is audited as ``cli``.
"""

from __future__ import annotations

import argparse
import getpass
import sys
from dataclasses import dataclass

ROLES = ("observer", "supervisor", "admin")


@dataclass(frozen=True)
class _Cli:
    """The audit log's actor for changes made here."""

    user_id: None = None
    username: str = "cli"
    api_key_id: None = None


def register(sub) -> None:
    p = sub.add_parser("user", help="accounts in the database: create, set a password, list")
    user_sub = p.add_subparsers(dest="user_command", required=True)
    create = user_sub.add_parser("create", help="create an account")
    create.add_argument("username")
    create.add_argument("--role", choices=ROLES, default="observer")
    create.add_argument("--full-name", default="")
    create.add_argument("--password-stdin", action="store_true", help="read the password from stdin")
    create.add_argument("--json", action="store_true")
    create.set_defaults(func=run_create)
    passwd = user_sub.add_parser("passwd", help="set an account's password (ends its tokens)")
    passwd.add_argument("username")
    passwd.add_argument("--password-stdin", action="store_true", help="read the password from stdin")
    passwd.add_argument("--json", action="store_true")
    passwd.set_defaults(func=run_passwd)
    listing = user_sub.add_parser("list", help="list the accounts")
    listing.add_argument("--json", action="store_true")
    listing.set_defaults(func=run_list)


def _database():
    from ..config import get_settings
    from ..db.migrate import upgrade
    from ..db.session import Database

    settings = get_settings()
    url = settings.effective_database_url
    upgrade(url)
    return Database(url)


def _password(args: argparse.Namespace) -> tuple[str, bool]:
    """(password, generated?)"""
    from ..db.security import generate_password

    if args.password_stdin:
        return sys.stdin.readline().rstrip("\r\n"), False
    if sys.stdin.isatty():
        first = getpass.getpass("new password: ")
        if first != getpass.getpass("again: "):
            from ..errors import InputError

            raise InputError("the two passwords differ", "password")
        return first, False
    return generate_password(), True


def _row(user) -> dict:
    return {"id": user.id, "username": user.username, "full_name": user.full_name,
            "role": user.role, "active": bool(user.active)}


def _report(out: dict, text: str, password: str, generated: bool, as_json: bool) -> int:
    """Print the account (a generated password once, in both formats); exit 0."""
    from . import emit

    if generated:
        out["password"] = password
        text += f"\n  password (shown only now): {password}"
    emit(out, as_json, text)
    return 0


def run_create(args: argparse.Namespace) -> int:
    from ..db import accounts, users
    from ..errors import InputError

    accounts.check_new_credentials(args.username, None)
    password, generated = _password(args)
    accounts.check_new_credentials(None, password)
    db = _database()
    try:
        with db.session() as s:
            if users.get_user_by_name(s, args.username) is not None:
                raise InputError(f"user {args.username!r} exists: use `starcal user passwd`",
                                 "username")
            user = users.create_user(s, _Cli(), args.username, password, args.role, args.full_name)
            s.flush()
            out = _row(user)
    finally:
        db.dispose()
    return _report(out, f"created {args.role} {args.username!r} (id {out['id']})", password, generated,
                   args.json)


def run_passwd(args: argparse.Namespace) -> int:
    from ..db import accounts, users
    from ..errors import InputError

    db = _database()
    try:
        with db.session() as s:
            user = users.get_user_by_name(s, args.username)
            if user is None:
                raise InputError(f"no user {args.username!r}: see `starcal user list`", "username")
            password, generated = _password(args)
            accounts.check_new_credentials(None, password)
            accounts.update_user(s, _Cli(), user, {"password": password})
            out = _row(user)
    finally:
        db.dispose()
    return _report(out, f"new password set for {args.username!r}; its earlier tokens no longer work",
                   password, generated, args.json)


def run_list(args: argparse.Namespace) -> int:
    from sqlalchemy import select

    from ..db import models as m
    from . import emit

    db = _database()
    try:
        with db.session() as s:
            rows = [_row(u) for u in s.scalars(select(m.User).order_by(m.User.id))]
    finally:
        db.dispose()
    lines = [f"{r['id']:>4}  {r['username']:<24} {r['role']:<10} "
             f"{'active' if r['active'] else 'disabled'}  {r['full_name']}" for r in rows]
    emit(rows, args.json, "\n".join(lines) or "no accounts")
    return 0
