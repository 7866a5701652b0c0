"""Earth-orientation uploads kept in the database: the one store every process reads.

``POST /api/v1/eop`` and ``starcal eop load`` both call :func:`store_upload` (checked by
:mod:`starcal.astro.eop_checks` and by astropy's own reader first). The upload activated last
is in use (:func:`active_upload`); an admin may activate an earlier one (:func:`activate`).
A process reads the active upload's text from the database and keeps it as a file in
``<eop cache>/<upload id>/`` (:func:`materialize`), so every app process on one database
reduces with the same table whatever was installed in its own data directory.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from sqlalchemy import select
from sqlalchemy.orm import Session, defer

from ..astro.eop_checks import EopFileSummary, check_finals
from ..errors import InputError
from . import models as m
from .audit import Actor
from .base import utcnow


def active_upload(db: Session) -> m.EopUpload | None:
    """The upload in use: the one activated last (None: the bundled table only).

    The text itself is loaded only when read (:func:`materialize` on a first use)."""
    E = m.EopUpload
    return db.scalar(select(E).options(defer(E.content)).where(E.activated_at.is_not(None))
                     .order_by(E.activated_at.desc(), E.id.desc()).limit(1))


@dataclass(frozen=True)
class CheckedFile:
    """A plausible IERS text: its summary, description and measured / predicted split."""

    summary: EopFileSummary
    description: str
    measured_until_mjd: float | None
    predicted_from_mjd: float | None


def checked(filename: str, content: str, field: str = "content") -> CheckedFile:
    """Refuse a text astropy cannot read or that is implausible (the line named); else what it
    holds, the measured / predicted split as astropy reads it (:func:`measured_and_predicted`)."""
    from ..astro.eop import coverage_text, measured_and_predicted, read_iers_file

    summary = check_finals(content, field)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "finals2000A.data"
        path.write_text(content, encoding="utf-8")
        try:
            table = read_iers_file(path)
        except InputError as exc:
            p = exc.problems[0]  # the temporary file's path → the uploaded file's name
            raise InputError.of(p.code, field, **{k: v.replace(str(path), filename) if isinstance(v,
                                                                                                  str) else v
                                                  for k, v in p.params.items()}) from None
    until, since = measured_and_predicted(table)
    description = (f"IERS file {filename}: {summary.n_rows} rows, {_iso(summary.mjd_first)} to "
                   f"{_iso(summary.mjd_last)}, {coverage_text(until, since)}")
    return CheckedFile(summary, description, until, since)


def _iso(mjd: float | None) -> str:
    from astropy.time import Time

    return "-" if mjd is None else Time(mjd, format="mjd", scale="utc").strftime("%Y-%m-%d")


def receive(db: Session, actor: Actor | None, filename: str, content: str,
            field: str = "content") -> m.EopUpload:
    """Check an IERS text (:func:`checked`) and store it as the upload in use."""
    c = checked(filename, content, field)
    return store_upload(db, actor, filename, content, c.description, c.summary.mjd_first,
                        c.summary.mjd_last, measured_until_mjd=c.measured_until_mjd,
                        predicted_from_mjd=c.predicted_from_mjd)


def upload_ref(row: m.EopUpload | None) -> dict | None:
    """How reports and frozen contexts name an upload: id, file name, SHA-256."""
    if row is None:
        return None
    return {"id": row.id, "filename": row.filename, "sha256": row.sha256}


def store_upload(db: Session, actor: Actor | None, filename: str, content: str, description: str,
                 mjd_first: float, mjd_last: float, *, measured_until_mjd: float | None = None,
                 predicted_from_mjd: float | None = None) -> m.EopUpload:
    """Store a checked IERS text and make it the one in use (audited)."""
    now = utcnow()
    row = m.EopUpload(filename=filename, sha256=hashlib.sha256(content.encode("utf-8")).hexdigest(),
                      content=content, description=description, mjd_first=mjd_first,
                      mjd_last=mjd_last, measured_until_mjd=measured_until_mjd,
                      predicted_from_mjd=predicted_from_mjd, uploaded_by_id=getattr(actor, "user_id", None),
                      created_at=now, activated_at=now)
    db.add(row)
    db.flush()
    from .audit import audit

    audit(db, actor, "create", row)
    return row


def activate(db: Session, actor: Actor | None, row: m.EopUpload) -> m.EopUpload:
    """Put an earlier upload back in use (a rollback), audited with the one it replaces."""
    from .audit import audit, snapshot

    before = upload_ref(active_upload(db))
    row.activated_at = utcnow()
    db.flush()
    audit(db, actor, "activate", row, before={"active": before}, after=snapshot(row))
    return row


def materialize(row: m.EopUpload, cache_dir: Path) -> Path:
    """A directory holding ``row`` as the user IERS table :mod:`starcal.astro.eop` reads."""
    from ..astro.eop import USER_FILE_NAME, USER_META_NAME

    target = cache_dir / str(row.id)
    table = target / USER_FILE_NAME
    if table.exists():
        return target
    target.mkdir(parents=True, exist_ok=True)
    meta = {"original_name": f"{row.filename} (upload {row.id}, sha256 {row.sha256[:12]})",
            "loaded_utc": row.created_at.strftime("%Y-%m-%dT%H:%M:%SZ")}
    (target / USER_META_NAME).write_text(json.dumps(meta))
    tmp = target / f"{USER_FILE_NAME}.{os.getpid()}.tmp"
    tmp.write_text(row.content, encoding="utf-8")
    tmp.replace(table)
    return target


def install(row: m.EopUpload, eop_dir: Path) -> None:
    """Also install ``row`` as the user table of ``eop_dir``, for the offline commands
    (``starcal reduce``, ``starcal eop show``) that read no database."""
    from ..astro.eop import USER_FILE_NAME, install_user_file

    source = materialize(row, eop_dir / "uploads") / USER_FILE_NAME
    install_user_file(source, eop_dir, original_name=f"{row.filename} (upload {row.id}, sha256 "
                                                     f"{row.sha256[:12]})")


def list_uploads(db: Session) -> Sequence[m.EopUpload]:
    """Every upload without its file content, newest first."""
    return db.scalars(select(m.EopUpload).options(defer(m.EopUpload.content))
                      .order_by(m.EopUpload.id.desc())).all()
