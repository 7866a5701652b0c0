"""The local spool: an SQLite file that keeps every sighting until the server has stored it.

Station software adds each frame to the spool first (one local transaction, fsynced), then
drains: the oldest unsent rows go to the server in order, in batches of one session, and
are marked sent only after the server answered. A crash or a dead server between the two
leaves them unsent, so they are sent again, and the server, which stores a ``client_id``
once per session, answers ``stored_now: false``: every frame arrives exactly once.

Table ``spool``: ``seq`` (the order of arrival), ``session_id``, ``client_id`` (unique with
the session: adding a frame twice keeps one row), ``body`` (the sighting, JSON),
``sent_at`` (UTC, null while pending), ``sighting_id`` (the server's id once sent).
"""

from __future__ import annotations

import json
import sqlite3
import threading
from collections.abc import Iterable
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path

from .http import StationClient, Unreachable

#: the server takes at most this many sightings per request
MAX_BATCH = 10_000
#: the first 16 bytes of every SQLite 3 file
SQLITE_MAGIC = b"SQLite format 3\x00"

_SCHEMA = """
CREATE TABLE IF NOT EXISTS spool (
    seq INTEGER PRIMARY KEY AUTOINCREMENT,
    session_id INTEGER NOT NULL,
    client_id TEXT NOT NULL,
    body TEXT NOT NULL,
    sent_at TEXT,
    sighting_id INTEGER,
    UNIQUE (session_id, client_id)
);
CREATE INDEX IF NOT EXISTS spool_pending ON spool (seq) WHERE sent_at IS NULL;
CREATE TABLE IF NOT EXISTS spool_meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
INSERT OR IGNORE INTO spool_meta VALUES ('format', 'starcal-spool/1');
"""


def is_spool_file(path: Path) -> bool:
    """True when ``path`` is an SQLite file (a spool, or something to refuse by its tables)."""
    try:
        with open(path, "rb") as f:
            return f.read(16) == SQLITE_MAGIC
    except OSError:
        return False


@dataclass
class DrainResult:
    """What one :meth:`Spool.drain` did."""

    sent: int = 0            #: rows the server acknowledged (stored now or already)
    stored_now: int = 0      #: of those, newly stored by the server
    already_stored: int = 0  #: of those, already on the server (a resend after a crash)
    requests: int = 0
    pending: int = 0         #: rows still waiting when the drain stopped
    unreachable: str | None = None  #: why it stopped early, when the server was unreachable

    def to_dict(self) -> dict:
        return dict(self.__dict__)


class Spool:
    """A spool file; safe to add from one thread while another drains."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        if self.path.exists() and not is_spool_file(self.path):
            raise ValueError(f"{self.path}: not an SQLite file, so not a StarCal spool")
        self._lock = threading.Lock()
        self._db = sqlite3.connect(self.path, check_same_thread=False, isolation_level=None)
        self._db.execute("PRAGMA journal_mode=WAL")
        self._db.execute("PRAGMA synchronous=FULL")  # a frame acknowledged locally survives power loss
        self._db.execute("PRAGMA busy_timeout=30000")
        tables = {r[0] for r in self._db.execute("SELECT name FROM sqlite_master WHERE type='table'")}
        if tables and "spool" not in tables:
            self._db.close()
            raise ValueError(f"{self.path}: an SQLite file without a 'spool' table: not a StarCal spool")
        with self._lock:
            self._db.executescript(_SCHEMA)

    def close(self) -> None:
        with self._lock:
            self._db.close()

    def __enter__(self) -> Spool:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def add(self, session_id: int, sightings: Iterable[dict]) -> int:
        """Keep ``sightings`` (each with a ``client_id``) for ``session_id``, in order, in one
        transaction; a ``client_id`` already in the spool for that session is kept once.
        Returns how many rows are new."""
        rows = []
        for i, s in enumerate(sightings):
            cid = s.get("client_id") if isinstance(s, dict) else None
            if not isinstance(cid, str) or not cid:
                raise ValueError(f"sightings[{i}].client_id: every spooled sighting needs a client_id "
                                 "(use starcal.client.client_id(station, record_id))")
            rows.append((int(session_id), cid, json.dumps(s, ensure_ascii=False, allow_nan=False)))
        with self._lock:
            before = self._db.total_changes
            self._db.execute("BEGIN IMMEDIATE")
            try:
                self._db.executemany(
                    "INSERT OR IGNORE INTO spool (session_id, client_id, body) VALUES (?, ?, ?)", rows)
                self._db.execute("COMMIT")
            except BaseException:
                self._db.execute("ROLLBACK")
                raise
            return self._db.total_changes - before

    def pending(self) -> int:
        with self._lock:
            return self._db.execute("SELECT count(*) FROM spool WHERE sent_at IS NULL").fetchone()[0]

    def count(self) -> int:
        with self._lock:
            return self._db.execute("SELECT count(*) FROM spool").fetchone()[0]

    def _next_batch(self, batch: int) -> tuple[int | None, list[tuple[int, str]]]:
        """The oldest pending rows of one session: (session_id, [(seq, body)])."""
        with self._lock:
            rows = self._db.execute(
                "SELECT seq, session_id, body FROM spool WHERE sent_at IS NULL ORDER BY seq LIMIT ?",
                (batch,)).fetchall()
        if not rows:
            return None, []
        sid = rows[0][1]
        out = []
        for seq, s, body in rows:
            if s != sid:
                break
            out.append((seq, body))
        return sid, out

    def _mark_sent(self, seqs: list[int], ids: list[int | None]) -> None:
        now = datetime.now(UTC).isoformat(timespec="microseconds").replace("+00:00", "Z")
        with self._lock:
            self._db.execute("BEGIN IMMEDIATE")
            try:
                self._db.executemany("UPDATE spool SET sent_at = ?, sighting_id = ? WHERE seq = ?",
                                     [(now, i, q) for q, i in zip(seqs, ids, strict=True)])
                self._db.execute("COMMIT")
            except BaseException:
                self._db.execute("ROLLBACK")
                raise

    def drain(self, client: StationClient, batch: int = 1000) -> DrainResult:
        """Send every pending row, oldest first, ``batch`` per request (≤ 10,000).

        Stops early, rows kept, when the server stays unreachable through the client's
        retries (``unreachable`` says why); a refusal (:class:`~.http.Refused`, 4xx) is
        raised with the rows kept, its field paths relative to the batch.
        """
        if not 1 <= batch <= MAX_BATCH:
            raise ValueError(f"batch: give 1..{MAX_BATCH} sightings per request")
        out = DrainResult()
        while True:
            sid, rows = self._next_batch(batch)
            if sid is None:  # nothing pending
                break
            try:
                stored = client.post_sightings(sid, [json.loads(b) for _, b in rows])
            except Unreachable as exc:
                out.unreachable = str(exc)
                break
            out.requests += 1
            if len(stored) != len(rows):
                raise RuntimeError(f"the server answered {len(stored)} records for {len(rows)} sightings")
            self._mark_sent([q for q, _ in rows], [r.get("id") for r in stored])
            now = sum(1 for r in stored if r.get("stored_now"))
            out.sent += len(rows)
            out.stored_now += now
            out.already_stored += len(rows) - now
        out.pending = self.pending()
        return out
