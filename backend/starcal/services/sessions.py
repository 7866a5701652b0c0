"""Observation sessions, their sightings and their stored reduction versions.

Rules: observers write their own sessions, supervisors any; only supervisors approve or
return a submitted session; an approved session (sightings, reductions) is immutable (409).
Status: draft → submitted → approved | returned; returned → submitted (or draft) again
(:data:`TRANSITIONS`).
"""

from __future__ import annotations

from operator import attrgetter, itemgetter
from typing import Any

from pydantic import TypeAdapter, ValidationError
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from ..canonical import sha256_of
from ..db import audit as audit_log
from ..db import catalogs, lifecycle, reductions, sightings
from ..db import models as m
from ..db import sessions as store
from ..db.base import utcnow
from ..db.registers import get_row
from ..errors import InputError, Problem
from ..exchange import Document, SightingIn, problems_from_validation
from ..schemas import ReductionOut, SessionOut, SightingOut
from . import pointing_models
from .common import check_references, commit, get_or_404
from .context import reduction_context, run_reduction
from .errors import ApiError, conflict, forbidden

#: how many sightings one request may carry
MAX_BATCH = 10_000
#: who may move a session from one status to another: "owner" or "supervisor"
#: (submitted → draft is the observer withdrawing a submission)
TRANSITIONS = {
    ("draft", "submitted"): "owner",
    ("returned", "submitted"): "owner",
    ("returned", "draft"): "owner",
    ("submitted", "draft"): "owner",
    ("submitted", "approved"): "supervisor",
    ("submitted", "returned"): "supervisor",
}
FROZEN_MESSAGE = ("the session is submitted for review and frozen: withdraw the submission first "
                  "(PATCH status \"draft\"; a supervisor may return it instead), change it, "
                  "then submit again")


def session_out(db: Session, s: m.ObservationSession) -> SessionOut:
    counts = store.session_counts(db, [s.id]).get(s.id, (0, 0))
    out = SessionOut.model_validate(s)
    out.observer = s.observer_user.username if s.observer_user else ""
    out.n_sightings, out.n_reductions = counts
    out.register_changed = lifecycle.register_changed(db, s)
    return out


def load(db: Session, session_id: int) -> m.ObservationSession:
    return get_or_404(db, m.ObservationSession, session_id, "session")


def ensure_owner(s: m.ObservationSession, who: Any) -> None:
    """403 unless the caller owns the session or supervises; 409 once approved."""
    if s.observer_id != who.user_id and (not who.at_least("supervisor") or who.own_work_only):
        raise forbidden("observers and ingest station keys may change their own sessions only")
    if s.status == "approved":
        raise conflict("the session is approved and cannot change; record corrections in a new "
                       "session or a new reduction version of an unapproved one", "status")


def ensure_writer(s: m.ObservationSession, who: Any) -> None:
    """:func:`ensure_owner`, and 409 while submitted: a submitted session is frozen."""
    ensure_owner(s, who)
    if s.status == "submitted":
        raise conflict(FROZEN_MESSAGE, "status")


# --- sessions ---------------------------------------------------------------------------


def create_session(db: Session, who: Any, values: dict[str, Any]) -> SessionOut:
    observer_id = values.pop("observer_id", None) or who.user_id
    if observer_id != who.user_id and (not who.at_least("supervisor") or who.own_work_only):
        raise forbidden("observers and ingest station keys create sessions for themselves only")
    values["observer_id"] = observer_id
    check_references(db, values)
    if values.get("catalog_id") is None:
        default = catalogs.default_catalog_row(db)
        values["catalog_id"] = default.id if default else None
    for key in ("title", "notes"):
        if values.get(key) is None:
            values[key] = ""
    values["options"] = values.get("options") or {}
    now = utcnow()
    s = m.ObservationSession(**values, status="draft", created_at=now, updated_at=now)
    audit_log.create(db, who, s)
    commit(db)
    return session_out(db, s)


def list_sessions(db: Session, flt: store.HistoryFilter, limit: int, offset: int) -> list[SessionOut]:
    """Sessions newest first; the history filters of the review pages."""
    rows = store.list_sessions(db, flt, limit, offset)
    counts = store.session_counts(db, [s.id for s in rows])
    out = []
    for s in rows:
        o = SessionOut.model_validate(s)
        o.observer = s.observer_user.username if s.observer_user else ""
        o.n_sightings, o.n_reductions = counts.get(s.id, (0, 0))
        out.append(o)
    return out


def get_session(db: Session, session_id: int) -> SessionOut:
    return session_out(db, load(db, session_id))


def patch_session(db: Session, who: Any, session_id: int, values: dict[str, Any]) -> SessionOut:
    """Edit fields (owner or supervisor, not once approved) or move the status (the state
    machine :data:`TRANSITIONS`, the four-eyes rule, the approval pinned to a reduction)."""
    s = load(db, session_id)
    values = dict(values)
    new_status = values.pop("status", None)
    comment = values.pop("review_comment", None)
    override = values.pop("override_reason", None)
    ensure_owner(s, who)
    if values and s.status == "submitted":
        raise conflict(FROZEN_MESSAGE, next(iter(values)))
    check_references(db, values)
    for key in ("title", "notes"):
        if key in values and values[key] is None:
            values[key] = ""
    if "options" in values and values["options"] is None:
        values["options"] = {}
    if override is not None and (new_status != "approved" or not who.at_least("admin")):
        raise forbidden("override_reason is for an admin approving a session the four-eyes rule "
                        "would refuse; leave it out")
    overridden: list[str] = []
    if new_status is not None and new_status != s.status:
        rule = TRANSITIONS.get((s.status, new_status))
        if rule is None:
            raise conflict(f"a {s.status} session cannot become {new_status}", "status")
        if rule == "supervisor" and not who.at_least("supervisor"):
            raise forbidden("only supervisors approve or return sessions")
        if rule == "owner" and s.observer_id != who.user_id and not who.at_least("supervisor"):
            raise forbidden("only the observer (or a supervisor) submits or withdraws a session")
        if new_status == "submitted" and not sightings.list_sightings(db, s.id):
            raise conflict("the session has no sightings to submit", "status")
        values["status"] = new_status
        now = utcnow()
        if new_status == "submitted":
            values["submitted_at"] = now
            values["frozen_context"] = lifecycle.capture_context(db, s, values)
        if new_status in ("draft", "returned"):
            values["frozen_context"] = None
        if new_status == "approved":
            overridden = _check_four_eyes(db, s, who, override)
            values.update(_pin_approval(db, s))
        if new_status in ("approved", "returned"):
            values["reviewed_by_id"] = who.user_id
            values["reviewed_at"] = now
    if comment is not None:
        if not who.at_least("supervisor"):
            raise forbidden("only supervisors write review comments")
        values["review_comment"] = comment
    if values:
        values["updated_at"] = utcnow()
        action = "status:" + values["status"] if "status" in values else "update"
        audit_log.update(db, who, s, values, action=action)
        if overridden:
            audit_log.audit(db, who, "four-eyes-override", s, before=None,
                            after={"reason": override, "rules": overridden})
        commit(db)
    return session_out(db, s)


def _check_four_eyes(db: Session, s: m.ObservationSession, who: Any, override: str | None) -> list[str]:
    """403 when ``who`` may not approve ``s``; an admin's reason overrides (returns the rules)."""
    conflicts = lifecycle.four_eyes_conflicts(db, s, who.user_id)
    if not conflicts:
        return []
    if who.at_least("admin") and override is not None:
        return conflicts
    advice = ("give override_reason to override (audited)" if who.at_least("admin")
              else "another supervisor must approve it")
    raise forbidden(f"four eyes: you may not approve this session: {'; '.join(conflicts)}; {advice}")


def _pin_approval(db: Session, s: m.ObservationSession) -> dict:
    """409 unless a stored reduction of the current sightings exists; the values to pin it."""
    red, why = lifecycle.approvable_reduction(db, s)
    if red is None:
        raise conflict(f"approval needs a stored reduction of the current sightings: {why}. The "
                       "observer withdraws the submission, reduces (POST .../reduce) and submits "
                       "again, or a supervisor returns it", "status")
    return {"approved_reduction_version": red.version, "approved_report_sha256": sha256_of(red.report)}


def document(db: Session, session_id: int) -> dict:
    """The session as an exchange document (docs/design.md §4): what ``starcal reduce`` accepts."""
    s = load(db, session_id)
    return store.session_document(db, s, sightings.list_sightings(db, s.id))


def parsed_document(db: Session, s: m.ObservationSession, options: dict | None = None,
                    field: str = "sightings") -> tuple[dict, Document]:
    """The stored session's exchange document (raw) and parsed; 422 without sightings."""
    rows = sightings.list_sightings(db, s.id)
    if not rows:
        raise ApiError(422, "the session has no sightings yet", field)
    raw = store.session_document(db, s, rows, options)
    return raw, validate_document(raw)


def validate_document(raw: dict) -> Document:
    try:
        return Document.model_validate(raw)
    except ValidationError as exc:
        raise InputError.collect(problems_from_validation(exc)) from None


# --- sightings --------------------------------------------------------------------------


def validate_sightings(data: Any) -> tuple[list[tuple[SightingIn, dict]], bool]:
    """(validated sighting, raw dict) pairs, and whether a single object was sent."""
    single = isinstance(data, dict)
    items = [data] if single else data
    if not isinstance(items, list):
        raise ApiError(422, "send one sighting (a JSON object) or a JSON list of sightings", None)
    if not items:
        raise ApiError(422, "the list of sightings is empty", "sightings")
    if len(items) > MAX_BATCH:
        raise ApiError(413, f"at most {MAX_BATCH} sightings per request", "sightings")
    out, problems = [], []
    for i, raw in enumerate(items):
        prefix = None if single else f"sightings[{i}]"
        if not isinstance(raw, dict):
            problems.append(Problem(prefix, "a sighting must be a JSON object"))
            continue
        try:
            out.append((SightingIn.model_validate(raw), raw))
        except ValidationError as exc:
            problems.extend(problems_from_validation(exc, prefix or ""))
        if len(problems) >= 50:
            break
    if problems:
        raise InputError.collect(problems)
    return out, single


def _check_targets(state: Any, db: Session, catalog_id: int | None,
                   items: list[tuple[SightingIn, dict]], single: bool) -> None:
    from ..astro.stars import resolve_targets

    ctx = reduction_context(state, db, catalog_id, with_eop=False)
    field = "target" if single else "sightings[{i}].target"
    resolve_targets([x.target for x, _ in items], ctx.catalog, field=field)


#: SightingOut's fields in its order, each with the column it comes from
_OUT_FIELDS = tuple((name, f.validation_alias if isinstance(f.validation_alias, str) else name)
                    for name, f in SightingOut.model_fields.items() if name != "stored_now")
#: the answer is serialized, not validated: the rows are this server's own typed values
#: (stored rows or the validated input), so SightingOut's checks could only pass, and one
#: pass of pydantic-core's serializer writes the same JSON (tests/api/test_api_sessions.py
#: compares it with GET .../sightings, which goes through SightingOut)
_ANSWER = TypeAdapter(Any)
_OUT_NAMES = tuple(name for name, _ in _OUT_FIELDS)
_from_dict = itemgetter(*(col for _, col in _OUT_FIELDS))
_from_row = attrgetter(*(col for _, col in _OUT_FIELDS))


def _sighting_out(row: Any, stored_now: bool) -> dict:
    """A stored sighting (column dict or ORM row) as SightingOut's fields, in its order."""
    out = dict(zip(_OUT_NAMES, _from_dict(row) if isinstance(row, dict) else _from_row(row),
                   strict=True))
    out["stored_now"] = stored_now
    return out


def store_sightings(state: Any, who: Any, db: Session, session_id: int, items: list,
                    single: bool) -> tuple[bytes, int]:
    """Store the validated sightings in one transaction; (the answer's JSON, its status: 201 when
    any was stored now, 200 when every one was already stored — a retry)."""
    for attempt in range(4):
        s = load(db, session_id)
        ensure_writer(s, who)
        _check_targets(state, db, s.catalog_id, items, single)
        try:
            stored = sightings.add_sightings(db, who, s, items)
            commit(db)
            break
        except IntegrityError:
            db.rollback()  # a concurrent request stored the same client_id: read it back
            if attempt == 3:
                raise
    rows = [_sighting_out(row, now) for row, now in stored]
    status = 201 if any(now for _, now in stored) else 200
    return _ANSWER.dump_json(rows[0] if single else rows), status


def list_sightings(db: Session, session_id: int) -> list[SightingOut]:
    load(db, session_id)
    return [SightingOut.model_validate(r) for r in sightings.list_sightings(db, session_id)]


def sighting_of(db: Session, s: m.ObservationSession, sighting_id: int) -> m.Sighting:
    """The session's sighting ``sighting_id`` (404 when it is not one of this session's)."""
    row = get_row(db, m.Sighting, sighting_id)
    if row is None or row.session_id != s.id:
        raise ApiError(404, f"session {s.id} has no sighting {sighting_id}", "sighting_id")
    return row


def exclude_sighting(db: Session, who: Any, session_id: int, sighting_id: int, excluded: bool,
                     reason: str | None) -> SightingOut:
    """Exclude (with a reason) or re-include a sighting; the reading itself never changes."""
    s = load(db, session_id)
    row = sighting_of(db, s, sighting_id)
    ensure_writer(s, who)
    if excluded and not (reason or "").strip():
        raise ApiError(422, "give the reason for excluding this reading", "reason")
    sightings.set_exclusion(db, who, row, excluded, reason)
    commit(db)
    return SightingOut.model_validate(row)


# --- stored reductions ------------------------------------------------------------------


def reduce_session(state: Any, db: Session, who: Any, session_id: int,
                   options: dict | None) -> ReductionOut:
    """Reduce the session's sightings (exclusions honoured) and store a new version.

    The reduction runs before anything is written: if it fails, nothing is stored.
    """
    s = load(db, session_id)
    ensure_writer(s, who)
    options = options or {}
    rows = sightings.list_sightings(db, s.id)
    if not rows:
        raise ApiError(422, "the session has no sightings yet", "sightings")
    raw = store.session_document(db, s, rows, options)
    # options.pointing_model_id: a stored model of the session's instrument → options.pointing_model
    stored_model = pointing_models.apply_to_options(db, s, options, raw["options"])
    reduced = {**raw, "options": {k: v for k, v in raw["options"].items() if k != pointing_models.OPTION}}
    doc = validate_document(reduced)
    report = run_reduction(doc, reduction_context(state, db, s.catalog_id))
    if stored_model is not None:
        pointing_models.record_in_report(report, stored_model)
    used = [row.id for row in rows if not row.excluded]
    red = reductions.store_reduction(db, who, s, raw["options"], report, used)
    commit(db)
    return ReductionOut.model_validate(red)


def list_reductions(db: Session, session_id: int) -> list[ReductionOut]:
    load(db, session_id)
    return [ReductionOut.model_validate(r) for r in reductions.session_reductions(db, session_id)]


def get_reduction(db: Session, session_id: int, version: int) -> ReductionOut:
    load(db, session_id)
    for r in reductions.session_reductions(db, session_id):
        if r.version == version:
            return ReductionOut.model_validate(r)
    raise ApiError(404, f"session {session_id} has no reduction version {version}", "version")

