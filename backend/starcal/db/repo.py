"""Repository functions: every read and write the API and the CLI make, one transaction each.

Conventions: functions take an open :class:`~sqlalchemy.orm.Session` and never commit
(the caller commits once per request, so nothing is half stored); writes call
:func:`audit` with before/after snapshots. ``actor`` is any object with ``user_id``,
``username`` and ``api_key_id`` attributes (``starcal.api.deps.Principal``) or None
for the system itself.

History queries for the review pages: :func:`list_sessions` (filters by instrument,
observer, site, campaign, method, status and date range) and :func:`list_reductions`
(the same filters, joined through the session, newest first).
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Sequence
from dataclasses import dataclass
from datetime import UTC, date, datetime, time, timedelta
from typing import Any

import numpy as np
from sqlalchemy import (
    Select,
    and_,
    func,
    or_,
    select,
)
from sqlalchemy.orm import Session

from . import models as m
from .audit import audit, create, list_audit, snapshot, update  # noqa: F401  (re-exported)
from .base import utcnow
from .security import hash_password, new_api_key
from .sightings import SIGHTING_COLUMNS, add_sightings, list_sightings, set_exclusion  # noqa: F401

_ONE_DAY = timedelta(days=1)

# --- users and station keys -------------------------------------------------------------


def get_user_by_name(db: Session, username: str) -> m.User | None:
    return db.scalar(select(m.User).where(m.User.username == username))


def create_user(db: Session, actor: Any, username: str, password: str, role: str,
                full_name: str = "") -> m.User:
    user = m.User(username=username, password_hash=hash_password(password), role=role,
                  full_name=full_name, active=True, created_at=utcnow())
    db.add(user)
    audit(db, actor, "create", user)
    return user


def create_api_key(db: Session, actor: Any, user: m.User, name: str,
                   scope: str = "ingest") -> tuple[m.ApiKey, str]:
    """A new station key acting as ``user`` with ``scope``; returns (row, the key shown once)."""
    key, prefix, digest = new_api_key()
    row = m.ApiKey(name=name, prefix=prefix, key_hash=digest, user_id=user.id, scope=scope,
                   created_by_id=getattr(actor, "user_id", None), created_at=utcnow())
    db.add(row)
    audit(db, actor, "create", row)
    return row, key


def api_key_by_prefix(db: Session, prefix: str) -> m.ApiKey | None:
    return db.scalar(select(m.ApiKey).where(m.ApiKey.prefix == prefix))


def revoke_api_key(db: Session, actor: Any, row: m.ApiKey) -> m.ApiKey:
    before = snapshot(row)
    if row.revoked_at is None:
        row.revoked_at = utcnow()
    audit(db, actor, "revoke", row, before)
    return row


# --- sessions and history ---------------------------------------------------------------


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


def list_reductions(db: Session, flt: HistoryFilter, latest_only: bool = False, limit: int = 100,
                    offset: int = 0) -> Sequence[tuple[m.Reduction, m.ObservationSession]]:
    """Stored reductions with their sessions, newest first (``latest_only``: one per session)."""
    r, s = m.Reduction, m.ObservationSession
    q = flt.apply(select(r, s).join(s, r.session_id == s.id))
    if latest_only:
        newest = select(r.session_id, func.max(r.version).label("v")).group_by(r.session_id).subquery()
        q = q.join(newest, and_(newest.c.session_id == r.session_id, newest.c.v == r.version))
    q = q.order_by(func.coalesce(s.started_at, s.created_at).desc(), r.id.desc())
    return [tuple(row) for row in db.execute(q.limit(limit).offset(offset)).unique().all()]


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


# --- reductions -------------------------------------------------------------------------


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


def next_reduction_version(db: Session, session_id: int) -> int:
    v = db.scalar(select(func.max(m.Reduction.version)).where(m.Reduction.session_id == session_id))
    return int(v or 0) + 1


def store_reduction(db: Session, actor: Any, session: m.ObservationSession, options: dict,
                    report: dict, sighting_ids: list[int]) -> m.Reduction:
    row = m.Reduction(
        session_id=session.id, version=next_reduction_version(db, session.id),
        method=session.method, options=options, provenance=report.get("provenance", {}),
        report=report, sighting_ids=sighting_ids,
        created_by_id=getattr(actor, "user_id", None), created_at=utcnow(),
    )
    db.add(row)
    db.flush()
    audit(db, actor, "create", row, after={"session_id": row.session_id, "version": row.version,
                                           "options": options, "sighting_ids": sighting_ids})
    return row


def session_reductions(db: Session, session_id: int) -> Sequence[m.Reduction]:
    return db.scalars(select(m.Reduction).where(m.Reduction.session_id == session_id)
                      .order_by(m.Reduction.version)).all()


# --- pointing models --------------------------------------------------------------------


def create_pointing_model(db: Session, actor: Any, instrument: m.Instrument, *, name: str,
                          terms: dict, errors: dict | None = None, sky_rms_arcsec: float | None = None,
                          n_points: int | None = None, source: str = "manual",
                          fit_report: dict | None = None) -> m.PointingModel:
    """Store a pointing model for ``instrument`` (terms validated by the model class).

    The audit entry holds every column but ``fit_report`` (kept in the row itself, unchanged)."""
    row = m.PointingModel(
        instrument_id=instrument.id, name=name, terms=terms, errors=errors,
        sky_rms_arcsec=sky_rms_arcsec, n_points=n_points, source=source, fit_report=fit_report,
        created_by_id=getattr(actor, "user_id", None), created_at=utcnow(),
    )
    db.add(row)
    db.flush()
    audit(db, actor, "create", row, after={**snapshot(row, exclude=("fit_report",)),
                                           "fit_report": None if fit_report is None else "stored"})
    return row


def list_pointing_models(db: Session, instrument_id: int) -> Sequence[m.PointingModel]:
    """The instrument's stored models, newest first."""
    pm = m.PointingModel
    return db.scalars(select(pm).where(pm.instrument_id == instrument_id)
                      .order_by(pm.created_at.desc(), pm.id.desc())).all()


# --- catalogs ---------------------------------------------------------------------------

DEFAULT_CATALOG_NAME = "hipparcos2"


def default_catalog_row(db: Session) -> m.StarCatalog | None:
    return db.scalar(select(m.StarCatalog).where(m.StarCatalog.is_default.is_(True)))


def store_catalog(db: Session, actor: Any, cat: Any, name: str, source_format: str,
                  is_default: bool = False, description: str | None = None) -> m.StarCatalog:
    """Insert a :class:`starcal.astro.catalog.Catalog` and its stars (one bulk insert)."""
    row = m.StarCatalog(name=name, description=description or cat.description,
                        source_format=source_format, is_default=is_default, n_stars=len(cat),
                        created_at=utcnow())
    db.add(row)
    db.flush()
    ra = np.degrees(cat.ra_rad)
    dec = np.degrees(cat.dec_rad)

    def f(x) -> float | None:
        x = float(x)
        return x if math.isfinite(x) else None

    stars = [
        {"catalog_id": row.id, "hip": int(cat.hip[i]), "name": str(cat.label[i] or "")[:100],
         "ra_deg": float(ra[i]), "dec_deg": float(dec[i]),
         "pmra_cosdec_masyr": float(cat.pmra_cosdec_masyr[i]), "pmdec_masyr": float(cat.pmdec_masyr[i]),
         "parallax_mas": float(cat.parallax_mas[i]), "rv_kms": float(cat.rv_kms[i]),
         "mag": f(cat.mag[i]), "epoch_jd_tt": float(cat.epoch_jd_tt[i])}
        for i in range(len(cat))
    ]
    for start in range(0, len(stars), 5000):
        db.execute(m.Star.__table__.insert(), stars[start:start + 5000])
    audit(db, actor, "create", row)
    return row


def ensure_default_catalog(db: Session, max_mag: float) -> m.StarCatalog:
    """Load the default Hipparcos-2 catalog into the database once (first start)."""
    row = default_catalog_row(db)
    if row is not None:
        return row
    from ..astro.stars import default_catalog

    return store_catalog(db, None, default_catalog(max_mag), DEFAULT_CATALOG_NAME, "hipparcos2",
                         is_default=True)


def catalog_from_db(db: Session, catalog_id: int) -> Any:
    """The stored catalog as a :class:`starcal.astro.catalog.Catalog` (for reductions)."""
    from ..astro.catalog import Catalog

    cat = db.get(m.StarCatalog, catalog_id)
    rows = db.execute(select(
        m.Star.hip, m.Star.ra_deg, m.Star.dec_deg, m.Star.pmra_cosdec_masyr, m.Star.pmdec_masyr,
        m.Star.parallax_mas, m.Star.rv_kms, m.Star.mag, m.Star.epoch_jd_tt, m.Star.name,
    ).where(m.Star.catalog_id == catalog_id).order_by(m.Star.id)).all()
    cols = list(zip(*rows, strict=True)) if rows else [()] * 10

    def arr(i: int, dtype=float) -> np.ndarray:
        return np.array([np.nan if v is None else v for v in cols[i]], dtype=dtype)

    return Catalog(
        name=cat.name, hip=arr(0, np.int64), ra_rad=np.radians(arr(1)), dec_rad=np.radians(arr(2)),
        pmra_cosdec_masyr=arr(3), pmdec_masyr=arr(4), parallax_mas=arr(5), rv_kms=arr(6),
        mag=arr(7), epoch_jd_tt=arr(8), label=np.array(cols[9], dtype=object),
        description=cat.description,
    )


def search_stars(db: Session, catalog_id: int, *, q: str | None = None, hip: int | None = None,
                 ra_min_deg: float | None = None, ra_max_deg: float | None = None,
                 dec_min_deg: float | None = None, dec_max_deg: float | None = None,
                 mag_max: float | None = None, limit: int = 50, offset: int = 0) -> Sequence[m.Star]:
    """Stars by name (substring, or any name the names table resolves), HIP or sky box.

    ``ra_min_deg > ra_max_deg`` is a box across 0h.
    """
    st = m.Star
    query = select(st).where(st.catalog_id == catalog_id)
    if hip is not None:
        query = query.where(st.hip == hip)
    if q:
        conds = [func.lower(st.name).contains(q.lower(), autoescape=True)]
        from ..astro.names import resolve_hip
        from ..errors import InputError

        with contextlib.suppress(InputError):
            conds.append(st.hip == resolve_hip(q, "q"))
        query = query.where(or_(*conds))
    if ra_min_deg is not None and ra_max_deg is not None and ra_min_deg > ra_max_deg:
        query = query.where(or_(st.ra_deg >= ra_min_deg, st.ra_deg <= ra_max_deg))
    else:
        if ra_min_deg is not None:
            query = query.where(st.ra_deg >= ra_min_deg)
        if ra_max_deg is not None:
            query = query.where(st.ra_deg <= ra_max_deg)
    if dec_min_deg is not None:
        query = query.where(st.dec_deg >= dec_min_deg)
    if dec_max_deg is not None:
        query = query.where(st.dec_deg <= dec_max_deg)
    if mag_max is not None:
        query = query.where(st.mag <= mag_max)
    query = query.order_by(st.mag.is_(None), st.mag, st.id).limit(limit).offset(offset)
    return db.scalars(query).all()

