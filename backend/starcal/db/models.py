"""The tables (SQLAlchemy 2 declarative). Units in column names; angles in degrees at rest.

Invariants the API relies on:

- a sighting row keeps the reading exactly as entered (``raw`` holds the JSON sent);
  exclusion is a flag with reason, author and time, never an edit of the reading;
- ``(session_id, client_id)`` is unique, so retries of the same sighting store nothing;
- a reduction is a numbered version per session: options, provenance, report and the
  ids of the sightings it used;
- every write leaves an :class:`AuditEntry` (who, what, when, before/after);
- a deleted register row's id is never given to a new row (``NEVER_REUSE_IDS``);
- a stored :class:`PointingModel` holds only known TPOINT terms with finite arcsec values
  (checked when the attributes are set, whoever writes the row).
"""

from __future__ import annotations

from datetime import date, datetime
from typing import Any

from sqlalchemy import (
    JSON,
    Boolean,
    CheckConstraint,
    Date,
    Double,
    ForeignKey,
    Index,
    Integer,
    String,
    Text,
    UniqueConstraint,
)
from sqlalchemy.orm import Mapped, mapped_column, relationship, validates

from .. import methods
from .base import Base, UTCDateTime, utcnow

ROLES = ("observer", "supervisor", "admin")
INSTRUMENT_KINDS = ("phototheodolite", "total_station", "theodolite", "telescope", "other")
METHODS = methods.names()  # the registry's (:mod:`starcal.methods`)
SESSION_STATUSES = ("draft", "submitted", "approved", "returned")
CAMPAIGN_PHASES = ("pre", "post")
API_KEY_SCOPES = ("ingest", "read", "account")


#: register tables (deletable rows, :mod:`.registers`): SQLite's AUTOINCREMENT (sqlite_sequence)
#: never gives a deleted id again, as PostgreSQL's sequences never do; without it SQLite numbers
#: a new row max(rowid) + 1, so deleting the newest row would hand its id to the next one and a
#: field device's cached id, or the audit trail, would name another record (migration 0010)
NEVER_REUSE_IDS = {"sqlite_autoincrement": True}


def _in(column: str, values: tuple[str, ...]) -> str:
    return f"{column} IN ({', '.join(repr(v) for v in values)})"


class User(Base):
    __tablename__ = "users"
    __table_args__ = (CheckConstraint(_in("role", ROLES), name="role"),)

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    username: Mapped[str] = mapped_column(String(64), unique=True)
    full_name: Mapped[str] = mapped_column(String(200), default="")
    role: Mapped[str] = mapped_column(String(16))
    password_hash: Mapped[str] = mapped_column(String(255))  # argon2id
    active: Mapped[bool] = mapped_column(Boolean, default=True)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime, default=utcnow)
    #: bumped by logout, password change, role change, (de)activation: older tokens stop working
    token_generation: Mapped[int] = mapped_column(Integer, default=0, server_default="0")


class ApiKey(Base):
    """A station key: ``prefix`` is public, only the SHA-256 of the whole key is stored."""

    __tablename__ = "api_keys"
    __table_args__ = (CheckConstraint(_in("scope", API_KEY_SCOPES), name="scope"),)

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    name: Mapped[str] = mapped_column(String(100))
    prefix: Mapped[str] = mapped_column(String(16), unique=True)
    key_hash: Mapped[str] = mapped_column(String(64))
    user_id: Mapped[int] = mapped_column(ForeignKey("users.id"))  # acts as this account
    created_by_id: Mapped[int | None] = mapped_column(ForeignKey("users.id"))
    created_at: Mapped[datetime] = mapped_column(UTCDateTime, default=utcnow)
    last_used_at: Mapped[datetime | None] = mapped_column(UTCDateTime)
    revoked_at: Mapped[datetime | None] = mapped_column(UTCDateTime)
    #: what the key may do within its account's rights (starcal.api.scopes): ``ingest``,
    #: ``read`` or ``account`` (keys made before scopes existed keep their account's rights)
    scope: Mapped[str] = mapped_column(String(16), default="ingest", server_default="account")

    user: Mapped[User] = relationship(foreign_keys=[user_id], lazy="joined")


class Instrument(Base):
    __tablename__ = "instruments"
    __table_args__ = (CheckConstraint(_in("kind", INSTRUMENT_KINDS), name="kind"), NEVER_REUSE_IDS)

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    kind: Mapped[str] = mapped_column(String(32))
    model: Mapped[str] = mapped_column(String(200), default="")
    serial: Mapped[str] = mapped_column(String(100), unique=True)
    owner: Mapped[str] = mapped_column(String(200), default="")
    notes: Mapped[str] = mapped_column(Text, default="")
    # the tracking camera, for miss distances: {rotation_deg, plate_scale_arcsec_per_px, field_of_view_*}
    camera: Mapped[dict | None] = mapped_column(JSON, nullable=True)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime, default=utcnow)
    # the instrument's own specification (null: none set); history's "in specification"
    arc_pointing_error_max_arcsec: Mapped[float | None] = mapped_column(Double)  # |Δ| ≤
    arc_sigma_max_arcsec: Mapped[float | None] = mapped_column(Double)  # σ of the pairs ≤
    ta_daz_cos_el_rms_max_arcsec: Mapped[float | None] = mapped_column(Double)  # RMS of ΔA·cosE ≤
    ta_del_rms_max_arcsec: Mapped[float | None] = mapped_column(Double)  # RMS of ΔE ≤
    pe_rule_set: Mapped[str | None] = mapped_column(String(100))  # e.g. "GB/T 17943-2000"
    pe_grade: Mapped[int | None] = mapped_column(Integer)  # 1 | 2 of that rule set


class Site(Base):
    __tablename__ = "sites"
    __table_args__ = NEVER_REUSE_IDS

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    name: Mapped[str] = mapped_column(String(200), unique=True)
    latitude_deg: Mapped[float] = mapped_column(Double)
    longitude_deg: Mapped[float] = mapped_column(Double)  # east +
    height_m: Mapped[float] = mapped_column(Double, default=0.0)
    approximate: Mapped[bool] = mapped_column(Boolean, default=False)
    notes: Mapped[str] = mapped_column(Text, default="")
    created_at: Mapped[datetime] = mapped_column(UTCDateTime, default=utcnow)


class BasePoint(Base):
    """A base point: known φ, λ with their σ (seed 001, table 1).

    Astronomical coordinates, or geodetic (GNSS) ones with the deflection of the vertical
    (ξ, η) that converts them (reductions.deflection): both deflection columns or neither.
    """

    __tablename__ = "base_points"
    __table_args__ = NEVER_REUSE_IDS

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    name: Mapped[str] = mapped_column(String(200), unique=True)
    site_id: Mapped[int | None] = mapped_column(ForeignKey("sites.id"))
    latitude_deg: Mapped[float] = mapped_column(Double)
    longitude_deg: Mapped[float] = mapped_column(Double)
    height_m: Mapped[float] = mapped_column(Double, default=0.0)
    sigma_latitude_arcsec: Mapped[float | None] = mapped_column(Double)
    sigma_longitude_s: Mapped[float | None] = mapped_column(Double)
    deflection_xi_arcsec: Mapped[float | None] = mapped_column(Double)
    deflection_eta_arcsec: Mapped[float | None] = mapped_column(Double)
    source: Mapped[str] = mapped_column(Text, default="")
    created_at: Mapped[datetime] = mapped_column(UTCDateTime, default=utcnow)


class StarCatalog(Base):
    __tablename__ = "catalogs"
    __table_args__ = NEVER_REUSE_IDS

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    name: Mapped[str] = mapped_column(String(100), unique=True)
    description: Mapped[str] = mapped_column(Text, default="")
    source_format: Mapped[str] = mapped_column(String(16))  # hipparcos2 | csv | os-bsc
    is_default: Mapped[bool] = mapped_column(Boolean, default=False)
    n_stars: Mapped[int] = mapped_column(Integer, default=0)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime, default=utcnow)


class Star(Base):
    """One catalog star, ICRS at ``epoch_jd_tt`` (angles in degrees, proper motions in mas/yr)."""

    __tablename__ = "stars"
    __table_args__ = (
        Index("ix_stars_catalog_hip", "catalog_id", "hip"),
        Index("ix_stars_catalog_dec", "catalog_id", "dec_deg"),
    )

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    catalog_id: Mapped[int] = mapped_column(ForeignKey("catalogs.id", ondelete="CASCADE"))
    hip: Mapped[int] = mapped_column(Integer, default=0)  # 0: no HIP number
    name: Mapped[str] = mapped_column(String(100), default="")
    ra_deg: Mapped[float] = mapped_column(Double)
    dec_deg: Mapped[float] = mapped_column(Double)
    pmra_cosdec_masyr: Mapped[float] = mapped_column(Double, default=0.0)
    pmdec_masyr: Mapped[float] = mapped_column(Double, default=0.0)
    parallax_mas: Mapped[float] = mapped_column(Double, default=0.0)
    rv_kms: Mapped[float] = mapped_column(Double, default=0.0)
    mag: Mapped[float | None] = mapped_column(Double)
    epoch_jd_tt: Mapped[float] = mapped_column(Double)


class EopUpload(Base):
    """An uploaded IERS file (finals2000A / Bulletin A); the one activated last is in use."""

    __tablename__ = "eop_uploads"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    filename: Mapped[str] = mapped_column(String(200))
    sha256: Mapped[str] = mapped_column(String(64))
    content: Mapped[str] = mapped_column(Text)
    description: Mapped[str] = mapped_column(Text, default="")
    mjd_first: Mapped[float] = mapped_column(Double)
    mjd_last: Mapped[float] = mapped_column(Double)
    #: the last day with measured UT1−UTC and polar motion, the first with a predicted one
    #: (astro/eop.measured_and_predicted; null: none of that kind, or not readable at migration 0009)
    measured_until_mjd: Mapped[float | None] = mapped_column(Double)
    predicted_from_mjd: Mapped[float | None] = mapped_column(Double)
    uploaded_by_id: Mapped[int | None] = mapped_column(ForeignKey("users.id"))
    created_at: Mapped[datetime] = mapped_column(UTCDateTime, default=utcnow)
    #: the upload activated last is the one every reduction uses (db/eop_store.py)
    activated_at: Mapped[datetime | None] = mapped_column(UTCDateTime)


class Campaign(Base):
    """A field campaign bracketed by personal-equation calibrations at a base point (docs/design.md §1e)."""

    __tablename__ = "campaigns"
    __table_args__ = NEVER_REUSE_IDS

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    name: Mapped[str] = mapped_column(String(200), unique=True)
    observer_id: Mapped[int | None] = mapped_column(ForeignKey("users.id"))
    instrument_id: Mapped[int | None] = mapped_column(ForeignKey("instruments.id"))
    base_point_id: Mapped[int | None] = mapped_column(ForeignKey("base_points.id"))
    starts_on: Mapped[date | None] = mapped_column(Date)
    ends_on: Mapped[date | None] = mapped_column(Date)
    notes: Mapped[str] = mapped_column(Text, default="")
    created_by_id: Mapped[int | None] = mapped_column(ForeignKey("users.id"))
    created_at: Mapped[datetime] = mapped_column(UTCDateTime, default=utcnow)


class ObservationSession(Base):
    """One night's (or one calibration's) sightings with one instrument by one observer."""

    __tablename__ = "sessions"
    __table_args__ = (
        CheckConstraint(_in("method", METHODS), name="method"),
        CheckConstraint(_in("status", SESSION_STATUSES), name="status"),
        CheckConstraint("campaign_phase IS NULL OR " + _in("campaign_phase", CAMPAIGN_PHASES),
                        name="campaign_phase"),
        Index("ix_sessions_history", "instrument_id", "observer_id", "started_at"),
    )

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    title: Mapped[str] = mapped_column(String(200), default="")
    method: Mapped[str] = mapped_column(String(32))
    status: Mapped[str] = mapped_column(String(16), default="draft")
    observer_id: Mapped[int] = mapped_column(ForeignKey("users.id"))
    instrument_id: Mapped[int | None] = mapped_column(ForeignKey("instruments.id"))
    site_id: Mapped[int | None] = mapped_column(ForeignKey("sites.id"))
    base_point_id: Mapped[int | None] = mapped_column(ForeignKey("base_points.id"))
    catalog_id: Mapped[int | None] = mapped_column(ForeignKey("catalogs.id"))
    campaign_id: Mapped[int | None] = mapped_column(ForeignKey("campaigns.id"))
    campaign_phase: Mapped[str | None] = mapped_column(String(8))
    #: inline site for station software without a registered site ({latitude_deg, ...})
    site: Mapped[dict | None] = mapped_column(JSON)
    eop: Mapped[dict | None] = mapped_column(JSON)  # {dut1_s, xp_arcsec, yp_arcsec} override
    options: Mapped[dict] = mapped_column(JSON, default=dict)
    # default meteo for sightings that carry none
    temperature_c: Mapped[float | None] = mapped_column(Double)
    pressure_hpa: Mapped[float | None] = mapped_column(Double)
    relative_humidity: Mapped[float | None] = mapped_column(Double)
    wavelength_um: Mapped[float | None] = mapped_column(Double)
    notes: Mapped[str] = mapped_column(Text, default="")
    started_at: Mapped[datetime | None] = mapped_column(UTCDateTime)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime, default=utcnow)
    updated_at: Mapped[datetime] = mapped_column(UTCDateTime, default=utcnow, onupdate=utcnow)
    submitted_at: Mapped[datetime | None] = mapped_column(UTCDateTime)
    reviewed_by_id: Mapped[int | None] = mapped_column(ForeignKey("users.id"))
    reviewed_at: Mapped[datetime | None] = mapped_column(UTCDateTime)
    review_comment: Mapped[str] = mapped_column(Text, default="")
    #: what was approved: the reduction version and the SHA-256 of its canonical report JSON
    approved_reduction_version: Mapped[int | None] = mapped_column(Integer)
    approved_report_sha256: Mapped[str | None] = mapped_column(String(64))
    #: the register as it stood at submission (site, base point, catalog, EOP, options);
    #: the session's document reads it while submitted or approved (db/lifecycle.py)
    frozen_context: Mapped[dict | None] = mapped_column(JSON)

    observer_user: Mapped[User] = relationship(foreign_keys=[observer_id], lazy="joined")


class Sighting(Base):
    __tablename__ = "sightings"
    # the unique index also serves every lookup by session (its leading column): no second
    # index on session_id alone (dropped in migration 0003)
    __table_args__ = (UniqueConstraint("session_id", "client_id"),)

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    session_id: Mapped[int] = mapped_column(ForeignKey("sessions.id", ondelete="CASCADE"))
    client_id: Mapped[str | None] = mapped_column(String(64))
    target: Mapped[str] = mapped_column(String(64))
    utc: Mapped[datetime | None] = mapped_column(UTCDateTime)
    azimuth_deg: Mapped[float] = mapped_column(Double)
    elevation_deg: Mapped[float] = mapped_column(Double)  # as read: refracted
    temperature_c: Mapped[float | None] = mapped_column(Double)
    pressure_hpa: Mapped[float | None] = mapped_column(Double)
    relative_humidity: Mapped[float | None] = mapped_column(Double)
    wavelength_um: Mapped[float | None] = mapped_column(Double)
    face: Mapped[str | None] = mapped_column(String(1))
    group_label: Mapped[str | None] = mapped_column(String(32))
    pair_label: Mapped[str | None] = mapped_column(String(32))
    raw: Mapped[dict] = mapped_column(JSON)  # the sighting exactly as sent
    created_by_id: Mapped[int | None] = mapped_column(ForeignKey("users.id"))
    created_at: Mapped[datetime] = mapped_column(UTCDateTime, default=utcnow)
    excluded: Mapped[bool] = mapped_column(Boolean, default=False)
    exclusion_reason: Mapped[str | None] = mapped_column(Text)
    excluded_by_id: Mapped[int | None] = mapped_column(ForeignKey("users.id"))
    excluded_at: Mapped[datetime | None] = mapped_column(UTCDateTime)


class Reduction(Base):
    __tablename__ = "reductions"
    __table_args__ = (UniqueConstraint("session_id", "version"),)

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    session_id: Mapped[int] = mapped_column(ForeignKey("sessions.id", ondelete="CASCADE"))
    version: Mapped[int] = mapped_column(Integer)
    method: Mapped[str] = mapped_column(String(32))
    options: Mapped[dict] = mapped_column(JSON, default=dict)
    provenance: Mapped[dict] = mapped_column(JSON, default=dict)
    report: Mapped[dict] = mapped_column(JSON)
    sighting_ids: Mapped[list] = mapped_column(JSON)
    created_by_id: Mapped[int | None] = mapped_column(ForeignKey("users.id"))
    created_at: Mapped[datetime] = mapped_column(UTCDateTime, default=utcnow)


class PointingModel(Base):
    """A TPOINT-style pointing model kept for an instrument (docs/design.md §1c; docs/pointing_model.md).

    ``terms`` {term: arcsec} is what ``correct_readings`` and ``options.pointing_model``
    take; ``errors`` {term: sigma_arcsec | null}; ``fit_report`` the whole report of
    ``POST /api/v1/pointing/fit`` when the model came from a fit (null when typed in).
    """

    __tablename__ = "pointing_models"
    __table_args__ = (Index("ix_pointing_models_instrument", "instrument_id", "created_at"),)

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    instrument_id: Mapped[int] = mapped_column(ForeignKey("instruments.id"))
    name: Mapped[str] = mapped_column(String(200))
    terms: Mapped[dict] = mapped_column(JSON)  # {term: arcsec}
    errors: Mapped[dict | None] = mapped_column(JSON)  # {term: sigma_arcsec | null}
    sky_rms_arcsec: Mapped[float | None] = mapped_column(Double)
    n_points: Mapped[int | None] = mapped_column(Integer)
    source: Mapped[str] = mapped_column(Text, default="")  # "tpoint file", "session 12", "manual"
    fit_report: Mapped[dict | None] = mapped_column(JSON)
    created_by_id: Mapped[int | None] = mapped_column(ForeignKey("users.id"))
    created_at: Mapped[datetime] = mapped_column(UTCDateTime, default=utcnow)

    @validates("terms")
    def _valid_terms(self, key: str, value: Any) -> dict[str, float]:
        from ..reductions.pointing_session import check_model

        return check_model(value, "terms")

    @validates("errors")
    def _valid_errors(self, key: str, value: Any) -> dict[str, float | None] | None:
        from ..reductions.pointing_session import check_errors

        return check_errors(value, "errors")


class AuditEntry(Base):
    __tablename__ = "audit_log"
    __table_args__ = (Index("ix_audit_log_entity", "entity", "entity_id"),)

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    at: Mapped[datetime] = mapped_column(UTCDateTime, default=utcnow)
    user_id: Mapped[int | None] = mapped_column(ForeignKey("users.id"))
    username: Mapped[str] = mapped_column(String(64), default="")
    api_key_id: Mapped[int | None] = mapped_column(ForeignKey("api_keys.id"))
    action: Mapped[str] = mapped_column(String(32))  # create | update | delete | ...
    entity: Mapped[str] = mapped_column(String(32))  # table name
    entity_id: Mapped[int | None] = mapped_column(Integer)
    before: Mapped[dict[str, Any] | None] = mapped_column(JSON)
    after: Mapped[dict[str, Any] | None] = mapped_column(JSON)
