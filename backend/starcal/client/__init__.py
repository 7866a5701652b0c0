"""Client library for station software: station-key auth, deterministic client ids, retries
with backoff, and an SQLite spool drained in order, exactly once (docs/station_software.md).

    from starcal.client import Station
    with Station("http://starcal:8000", key, station="PT-3", spool="pt3.spool") as st:
        st.add(session_id, [(frame_no, {"target": "Vega", "utc": ..., "azimuth_deg": ...,
                                        "elevation_deg": ...})])
        st.flush()            # sends what the server has not stored yet; safe to repeat

Only the standard library and httpx: nothing of the server is imported.
"""

from __future__ import annotations

from .http import Backoff, ClientError, Refused, StationClient, Unreachable
from .ids import NAMESPACE, client_id
from .spool import DrainResult, Spool
from .station import Station

__all__ = ["NAMESPACE", "Backoff", "ClientError", "DrainResult", "Refused", "Spool", "Station",
           "StationClient", "Unreachable", "client_id"]
