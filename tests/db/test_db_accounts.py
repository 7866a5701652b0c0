"""Account rules in the database layer and `starcal user` (SQLite and PostgreSQL): the last
admin, token generations, the SQLite file's mode, and the recovery CLI."""

from __future__ import annotations

import json
import os
import stat
import subprocess
import sys

import pytest
from sqlalchemy import select
from starcal.db import accounts, users
from starcal.db import models as m
from starcal.db.security import verify_password
from starcal.db.session import Database


def starcal_user(*args: str, url: str, stdin: str | None = None) -> subprocess.CompletedProcess:
    env = {**os.environ, "STARCAL_DATABASE_URL": url}
    return subprocess.run([sys.executable, "-m", "starcal.cli", "user", *args], input=stdin or "",
                          capture_output=True, text=True, timeout=180, env=env)


def test_recovery_cli_creates_resets_and_lists(database, db_url):
    r = starcal_user("create", "rescue", "--role", "admin", "--password-stdin", url=db_url,
                     stdin="rescue-pass-1\n")
    assert r.returncode == 0, r.stderr
    with database.session() as s:
        user = users.get_user_by_name(s, "rescue")
        assert user.role == "admin" and verify_password(user.password_hash, "rescue-pass-1")
        generation = user.token_generation
    r = starcal_user("passwd", "rescue", "--json", url=db_url)  # no tty, no stdin flag: generated
    assert r.returncode == 0, r.stderr
    new = json.loads(r.stdout)["password"]
    with database.session() as s:
        user = users.get_user_by_name(s, "rescue")
        assert verify_password(user.password_hash, new) and user.token_generation == generation + 1
        log = s.scalars(select(m.AuditEntry).where(m.AuditEntry.entity == "users",
                                                   m.AuditEntry.entity_id == user.id)).all()
        assert [a.username for a in log] == ["cli", "cli"]
    r = starcal_user("list", "--json", url=db_url)
    assert r.returncode == 0 and "rescue" in [u["username"] for u in json.loads(r.stdout)]


@pytest.mark.parametrize("args, stdin, words", [
    (("create", "rescue2", "--password-stdin"), "short\n", "password"),
    (("create", "bad name!", "--password-stdin"), "long-enough-1\n", "username"),
    (("create", "x", "--role", "emperor"), None, "invalid choice"),
    (("passwd", "nobody-at-all", "--password-stdin"), "long-enough-1\n", "no user"),
])
def test_recovery_cli_refuses_bad_input_with_exit_2(database, db_url, args, stdin, words):
    r = starcal_user(*args, url=db_url, stdin=stdin)
    assert r.returncode == 2 and words in r.stderr and r.stdout == "", r.stderr


def test_recovery_cli_refuses_an_existing_name(database, db_url):
    with database.session() as s:
        users.create_user(s, None, "taken", "taken-pass-1", "observer")
    r = starcal_user("create", "taken", "--password-stdin", url=db_url, stdin="other-pass-1\n")
    assert r.returncode == 2 and "exists" in r.stderr


def test_last_admin_rule_in_the_database_layer(database):
    with database.session() as s:
        for u in s.scalars(select(m.User).where(m.User.role == "admin")):
            u.active = False
        only = users.create_user(s, None, "only-admin", "only-admin-1", "admin")
        s.flush()
        with pytest.raises(accounts.LastAdminError):
            accounts.update_user(s, None, only, {"role": "observer"})
        with pytest.raises(accounts.LastAdminError):
            accounts.update_user(s, None, only, {"active": False})
        before = only.token_generation
        accounts.update_user(s, None, only, {"full_name": "Only"})
        assert only.token_generation == before  # nothing revoking changed
        accounts.update_user(s, None, only, {"password": "only-admin-2"})
        assert only.token_generation == before + 1


def test_sqlite_file_is_created_private(tmp_path):
    path = tmp_path / "new" / "starcal.sqlite3"
    db = Database(f"sqlite:///{path}")
    with db.session() as s:
        s.execute(select(1))
    db.dispose()
    assert stat.S_IMODE(path.stat().st_mode) == 0o600
