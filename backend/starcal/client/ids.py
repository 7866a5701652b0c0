"""Deterministic client ids: the same station record always gets the same ``client_id``.

``client_id = UUIDv5(NAMESPACE, "<station>:<record id>")`` (RFC 9562 §5.5, SHA-1 name-based),
so a record resent after a crash, a restart or a reinstall of the station software is
recognised by the server (``client_id`` is unique within a session) and stored once.
"""

from __future__ import annotations

import uuid

#: StarCal's namespace for station records: UUIDv5(NAMESPACE_URL, "urn:starcal:station-record")
NAMESPACE = uuid.uuid5(uuid.NAMESPACE_URL, "urn:starcal:station-record")


def client_id(station: str, record_id: str | int) -> str:
    """The ``client_id`` of record ``record_id`` of ``station`` (both taken exactly as given)."""
    station = str(station)
    if not station.strip():
        raise ValueError("station: give the station's name (e.g. 'PT-3'); client ids are made from it")
    if isinstance(record_id, bool) or str(record_id) == "":
        raise ValueError("record_id: give the station's own id of the record (a number or text)")
    return str(uuid.uuid5(NAMESPACE, f"{station}:{record_id}"))
