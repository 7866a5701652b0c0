"""The station's view: records keyed by the station's own ids, spooled, then flushed."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

from .http import Backoff, StationClient
from .ids import client_id
from .spool import DrainResult, Spool


class Station:
    """A station: its name (which, with each record id, makes the ``client_id``), a client
    and a spool file."""

    def __init__(self, server: str, api_key: str, *, station: str, spool: str | Path,
                 backoff: Backoff | None = None, client: StationClient | None = None):
        self.name = station
        client_id(station, 0)  # refuses an empty station name now, not at the first frame
        self.client = client or StationClient(server, api_key, backoff=backoff)
        self.spool = Spool(spool)

    def close(self) -> None:
        self.spool.close()
        self.client.close()

    def __enter__(self) -> Station:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def add(self, session_id: int, records: Iterable[tuple[str | int, dict]]) -> int:
        """Spool ``(record_id, sighting)`` pairs; each sighting gets its deterministic ``client_id``
        (a sighting that carries another one is refused). Returns how many are new."""
        rows = []
        for i, (rid, s) in enumerate(records):
            cid = client_id(self.name, rid)
            if s.get("client_id") not in (None, cid):
                raise ValueError(f"records[{i}].client_id: {s['client_id']!r} is not this record's id "
                                 f"{cid!r}; leave client_id out, the station client sets it")
            rows.append({**s, "client_id": cid})
        return self.spool.add(session_id, rows)

    def flush(self, batch: int = 1000) -> DrainResult:
        """Drain the spool (see :meth:`Spool.drain`)."""
        return self.spool.drain(self.client, batch)
