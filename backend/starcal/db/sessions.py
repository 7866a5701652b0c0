"""Observation sessions: the listing with its filters, counts, and the exchange document of a
stored session (what a reduction is given)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from datetime import UTC, date, datetime, time, timedelta
from typing import Any

from sqlalchemy import Select, func, select
from sqlalchemy.orm import Session

from . import models as m

_ONE_DAY = timedelta(days=1)


def get_session(db: Session, session_id: int) -> m.ObservationSession | None:
    return db.get(m.ObservationSession, session_id)


def session_ids_of_campaign(db: Session, campaign_id: int) -> list[int]:
    S = m.ObservationSession
    return list(db.scalars(select(S.id).where(S.campaign_id == campaign_id).order_by(S.id)))


@dataclass
class HistoryFilter:
    """Filters shared by the session and reduction history queries (dates are UTC days)."""

    instrument_id: int | None = None
    observer_id: int | None = None
    site_id: int | None = None
    campaign_id: int | None = None
    method: str | None = None
    status: str | None = None
    date_from: date | None = None
    date_to: date | None = None

    def apply(self, q: Select) -> Select:
        s = m.ObservationSession
        for col, value in (
            (s.instrument_id, self.instrument_id), (s.observer_id, self.observer_id),
            (s.site_id, self.site_id), (s.campaign_id, self.campaign_id),
            (s.method, self.method), (s.status, self.status),
        ):
            if value is not None:
                q = q.where(col == value)
        when = func.coalesce(s.started_at, s.created_at)
        if self.date_from is not None:
            q = q.where(when >= datetime.combine(self.date_from, time(0), UTC))
        if self.date_to is not None:
            q = q.where(when < datetime.combine(self.date_to, time(0), UTC) + _ONE_DAY)
        return q


def list_sessions(db: Session, flt: HistoryFilter, limit: int = 100,
                  offset: int = 0) -> Sequence[m.ObservationSession]:
    s = m.ObservationSession
    q = flt.apply(select(s)).order_by(func.coalesce(s.started_at, s.created_at).desc(), s.id.desc())
    return db.scalars(q.limit(limit).offset(offset)).unique().all()


def session_counts(db: Session, session_ids: Sequence[int]) -> dict[int, tuple[int, int]]:
    """{session_id: (n_sightings, n_reductions)}."""
    if not session_ids:
        return {}
    out = {i: (0, 0) for i in session_ids}
    for sid, n in db.execute(select(m.Sighting.session_id, func.count()).where(
            m.Sighting.session_id.in_(session_ids)).group_by(m.Sighting.session_id)):
        out[sid] = (n, out[sid][1])
    for sid, n in db.execute(select(m.Reduction.session_id, func.count()).where(
            m.Reduction.session_id.in_(session_ids)).group_by(m.Reduction.session_id)):
        out[sid] = (out[sid][0], n)
    return out




def _known_from_base_point(doc: dict[str, Any], bp: dict[str, Any]) -> None:
    """``known_*`` from a base point; a geodetic one's deflection of the vertical goes into the
    site block, where the reduction reads it (a site stating its own deflection keeps it)."""
    doc["known_latitude_deg"] = bp["latitude_deg"]
    doc["known_longitude_deg"] = bp["longitude_deg"]
    if bp.get("deflection_xi_arcsec") is not None and "site" in doc:
        doc["site"].setdefault("deflection_xi_arcsec", bp["deflection_xi_arcsec"])
        doc["site"].setdefault("deflection_eta_arcsec", bp["deflection_eta_arcsec"])


def instrument_camera(db: Session, instrument_id: int | None) -> dict | None:
    """The instrument's tracking camera (for miss distances), None without one."""
    row = db.get(m.Instrument, instrument_id) if instrument_id is not None else None
    return dict(row.camera) if row is not None and row.camera else None


def session_document(db: Session, session: m.ObservationSession,
                     sightings: Sequence[m.Sighting], options: dict | None = None) -> dict:
    """The exchange document (docs/design.md §4) of a stored session: what ``reduce`` is given.

    A base point's coordinates become ``known_*``; a geodetic base point's deflection of the
    vertical goes into the site block (``site.deflection_*``), where the reduction reads it.
    Each sighting is its stored raw JSON with the exclusion flag of the row; the session's
    default meteo fills readings that carry none. A submitted or approved session's site,
    base point, EOP override, options and the instrument's camera (``camera``, for miss
    distances) come from the context frozen at submission
    (``frozen_context``), not from the register as it is now.
    """
    doc: dict[str, Any] = {"format": "starcal-observations/1", "method": session.method}
    frozen = session.frozen_context
    if frozen:
        if frozen.get("site"):
            site = frozen["site"]
            doc["site"] = {k: site[k] for k in ("latitude_deg", "longitude_deg", "height_m",
                                                "approximate") if k in site} \
                if frozen.get("site_id") is not None else dict(site)
        if frozen.get("base_point"):
            _known_from_base_point(doc, frozen["base_point"])
        if frozen.get("eop"):
            doc["eop"] = dict(frozen["eop"])
        doc["options"] = {**(frozen.get("options") or {}), **(options or {})}
    elif session.site_id is not None:
        site = db.get(m.Site, session.site_id)
        doc["site"] = {"latitude_deg": site.latitude_deg, "longitude_deg": site.longitude_deg,
                       "height_m": site.height_m, "approximate": site.approximate}
    elif session.site:
        doc["site"] = dict(session.site)
    if not frozen:
        if session.base_point_id is not None:
            bp = db.get(m.BasePoint, session.base_point_id)
            _known_from_base_point(doc, {k: getattr(bp, k) for k in (
                "latitude_deg", "longitude_deg", "deflection_xi_arcsec", "deflection_eta_arcsec")})
        if session.eop:
            doc["eop"] = dict(session.eop)
        doc["options"] = {**(session.options or {}), **(options or {})}
    camera = frozen.get("camera") if frozen else instrument_camera(db, session.instrument_id)
    if camera:
        doc["camera"] = dict(camera)  # the instrument's tracking camera, for miss distances
    defaults = {k: getattr(session, k) for k in
                ("temperature_c", "pressure_hpa", "relative_humidity", "wavelength_um")}
    rows = []
    for s in sightings:
        raw = {k: v for k, v in s.raw.items() if k not in ("excluded", "exclusion_reason")}
        for k, v in defaults.items():
            if raw.get(k) is None and v is not None:
                raw[k] = v
        raw["excluded"] = s.excluded
        if s.excluded and s.exclusion_reason:
            raw["exclusion_reason"] = s.exclusion_reason
        rows.append(raw)
    doc["sightings"] = rows
    return doc

