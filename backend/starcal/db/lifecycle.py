"""A session's record lifecycle: the context frozen at submission, what an approval may pin,
and who may not approve (four eyes).

- :func:`capture_context`: the site, base point, catalog, Earth-orientation source and
  options as they stand when the session is submitted; :func:`~starcal.db.sessions.session_document`
  reads this snapshot while it is set, so later edits of the register change nothing.
- :func:`register_changed`: whether the register has moved on since the snapshot.
- :func:`approvable_reduction`: the newest stored reduction, if it used exactly the
  session's current (non-excluded) sightings.
- :func:`four_eyes_conflicts`: why ``user_id`` may not approve the session (their own
  session; sightings or the session recorded through a station key they made for
  someone else).
"""

from __future__ import annotations

from typing import Any

from sqlalchemy import and_, or_, select
from sqlalchemy.orm import Session

from . import models as m
from .base import utcnow
from .eop_store import active_upload, upload_ref
from .sessions import instrument_camera

_SITE_FIELDS = ("name", "latitude_deg", "longitude_deg", "height_m", "approximate")
_BASE_POINT_FIELDS = ("name", "latitude_deg", "longitude_deg", "height_m", "sigma_latitude_arcsec",
                      "sigma_longitude_s")


def _site(db: Session, site_id: int | None) -> dict | None:
    row = db.get(m.Site, site_id) if site_id is not None else None
    return None if row is None else {k: getattr(row, k) for k in _SITE_FIELDS}


def _base_point(db: Session, base_point_id: int | None) -> dict | None:
    row = db.get(m.BasePoint, base_point_id) if base_point_id is not None else None
    if row is None:
        return None
    out = {k: getattr(row, k) for k in _BASE_POINT_FIELDS}
    if row.deflection_xi_arcsec is not None:  # a geodetic base point (absent: astronomical, as before)
        out["deflection_xi_arcsec"] = row.deflection_xi_arcsec
        out["deflection_eta_arcsec"] = row.deflection_eta_arcsec
    return out


def capture_context(db: Session, s: m.ObservationSession, changes: dict[str, Any] | None = None) -> dict:
    """The session's context now (``changes``: field values about to be written with it)."""
    changes = changes or {}

    def field(key: str) -> Any:
        return changes[key] if key in changes else getattr(s, key)

    catalog_id = field("catalog_id")
    catalog = db.get(m.StarCatalog, catalog_id) if catalog_id is not None else None
    upload = active_upload(db)
    return {
        "captured_at": utcnow().isoformat(),
        "site_id": field("site_id"),
        "site": _site(db, field("site_id")) if field("site_id") is not None else field("site"),
        "base_point_id": field("base_point_id"),
        "base_point": _base_point(db, field("base_point_id")),
        "catalog_id": catalog_id,
        "catalog": None if catalog is None else {"name": catalog.name, "n_stars": catalog.n_stars},
        "eop": field("eop"),
        "eop_upload": upload_ref(upload),
        "options": dict(field("options") or {}),
        "camera": instrument_camera(db, field("instrument_id")),
    }


def register_changed(db: Session, s: m.ObservationSession) -> bool:
    """True when the registered site or base point differs from the frozen snapshot."""
    ctx = s.frozen_context
    if not ctx:
        return False
    if ctx.get("site_id") is not None and _site(db, ctx["site_id"]) != ctx.get("site"):
        return True
    return ctx.get("base_point_id") is not None and \
        _base_point(db, ctx["base_point_id"]) != ctx.get("base_point")


def approvable_reduction(db: Session, s: m.ObservationSession) -> tuple[m.Reduction | None, str]:
    """(the newest reduction, "") when it used the current sightings; else (None, why)."""
    newest = db.scalar(select(m.Reduction).where(m.Reduction.session_id == s.id)
                       .order_by(m.Reduction.version.desc()).limit(1))
    if newest is None:
        return None, "the session has no stored reduction"
    used = db.scalars(select(m.Sighting.id).where(m.Sighting.session_id == s.id,
                                                  m.Sighting.excluded.is_(False))
                      .order_by(m.Sighting.id)).all()
    if sorted(newest.sighting_ids) != list(used):
        return None, (f"reduction version {newest.version} did not use the session's current "
                      "sightings (an exclusion changed since)")
    return newest, ""


def station_keys_used(db: Session, s: m.ObservationSession) -> list[m.ApiKey]:
    """The station keys the session or any of its sightings was recorded through."""
    A = m.AuditEntry
    sighting_ids = select(m.Sighting.id).where(m.Sighting.session_id == s.id)
    key_ids = select(A.api_key_id).where(A.api_key_id.is_not(None), A.action == "create", or_(
        and_(A.entity == "sessions", A.entity_id == s.id),
        and_(A.entity == "sightings", A.entity_id.in_(sighting_ids)),
    )).distinct()
    return list(db.scalars(select(m.ApiKey).where(m.ApiKey.id.in_(key_ids)).order_by(m.ApiKey.id)))


def four_eyes_conflicts(db: Session, s: m.ObservationSession, user_id: int) -> list[str]:
    """Why ``user_id`` may not approve ``s`` (empty: they may)."""
    out = []
    if s.observer_id == user_id:
        out.append("this is your own session")
    for key in station_keys_used(db, s):
        if key.created_by_id == user_id and key.user_id != user_id:
            out.append(f"it was recorded through station key {key.prefix!r} ({key.name}), "
                       "which you created for another account")
    return out
