"""The registers: sites, base points, instruments, campaigns and star catalogs.

Names are unique after Unicode NFKC normalisation (:func:`starcal.registry_names.registry_name`);
a base point is astronomical, or geodetic with both components of the deflection of the
vertical (ξ, η) that convert it; one component alone is refused.
"""

from __future__ import annotations

from typing import Any

from sqlalchemy.orm import Session

from ..astro.catalog import read_csv, read_os_bsc
from ..db import audit as audit_log
from ..db import catalogs, registers
from ..db import models as m
from ..db import sessions as session_store
from ..db.base import utcnow
from ..errors import InputError
from ..registry_names import registry_name
from ..schemas import CampaignOut, both_or_neither_deflection, text_problem
from .common import Caller, check_references, commit, get_or_404
from .errors import ApiError, conflict

_ONE_COMPONENT = "registers.deflection_both"


def unique_name(db: Session, model: registers.NamedTable, name: str | None, what: str,
                own_id: int | None = None) -> str | None:
    """The name as stored (:func:`registry_name`); 409 when another row has the same one."""
    if name is None:
        return None
    name = registry_name(name)
    if not name:
        raise ApiError.of(422, "registers.blank_name", "name", what=what)
    for other_id, other in registers.names_with_ids(db, model):
        if other_id != own_id and registry_name(other) == name:
            raise conflict("registers.name_exists", "name", what=what, other=other)
    return name


def create(db: Session, who: Caller, row: audit_log.Row) -> audit_log.Row:
    audit_log.create(db, who, row)
    commit(db)
    return row


def refuse_null_required(model: type[audit_log.Row], values: dict[str, Any]) -> None:
    """422 naming the first field sent as an explicit null whose column is not nullable.

    A PATCH body's absent field is left unchanged; an explicit null clears a nullable column.
    """
    columns = model.__table__.columns
    for key, value in values.items():
        if value is None and key in columns and not columns[key].nullable:
            raise ApiError.of(422, "registers.null_required", key, field=key)


def update(db: Session, who: Caller, row: audit_log.Row, values: dict[str, Any]) -> audit_log.Row:
    refuse_null_required(type(row), values)
    audit_log.update(db, who, row, values)
    commit(db)
    return row


#: per register: the code of its "in use" refusal, how the API names it, and its name column
_DELETABLE: dict[type, tuple[str, str, str]] = {
    m.Site: ("registers.site_in_use", "site", "name"),
    m.BasePoint: ("registers.base_point_in_use", "base point", "name"),
    m.Instrument: ("registers.instrument_in_use", "instrument", "serial"),
    m.Campaign: ("registers.campaign_in_use", "campaign", "name"),
    m.StarCatalog: ("registers.catalog_in_use", "catalog", "name"),
}


def delete_register_row(db: Session, who: Caller, model: type[registers.Deletable], ident: int) -> None:
    """Delete a register row nothing refers to (audited, one transaction).

    Referred to (by a session, a campaign, a base point, a pointing model): 409 naming each
    kind of referrer and how many; nothing is changed. A catalog is also refused while it is
    the built-in one or the default.
    """
    code, what, name_column = _DELETABLE[model]
    row = get_or_404(db, model, ident, what)
    name = getattr(row, name_column)
    if isinstance(row, m.StarCatalog):
        if catalogs.is_builtin(row):
            raise conflict("registers.catalog_builtin", None, name=name)
        if row.is_default:
            raise conflict("registers.catalog_default", None, name=name)
    uses = registers.references(db, row)
    if any(uses.values()):  # the record as a whole is refused: no field
        raise conflict(code, None, name=name, **uses)
    audit_log.delete(db, who, row)
    registers.delete_row(db, row)
    commit(db)


# --- sites and base points ------------------------------------------------------------------

def create_site(db: Session, who: Caller, values: dict[str, Any]) -> m.Site:
    name = unique_name(db, m.Site, values.get("name"), "site")
    return create(db, who, m.Site(**{**values, "name": name}, created_at=utcnow()))


def patch_site(db: Session, who: Caller, site_id: int, values: dict[str, Any]) -> m.Site:
    row = get_or_404(db, m.Site, site_id, "site")
    if "name" in values:
        values["name"] = unique_name(db, m.Site, values["name"], "site", row.id)
    return update(db, who, row, values)


def _check_site(db: Session, site_id: int | None) -> None:
    if site_id is not None and registers.get_row(db, m.Site, site_id) is None:
        raise ApiError.of(422, "registers.no_site", "site_id", site_id=site_id)


def create_base_point(db: Session, who: Caller, values: dict[str, Any]) -> m.BasePoint:
    name = unique_name(db, m.BasePoint, values.get("name"), "base point")
    _check_site(db, values.get("site_id"))
    one = both_or_neither_deflection(values.get("deflection_xi_arcsec"), values.get("deflection_eta_arcsec"))
    if one:
        raise ApiError.of(422, _ONE_COMPONENT, one)
    return create(db, who, m.BasePoint(**{**values, "name": name}, created_at=utcnow()))


def patch_base_point(db: Session, who: Caller, base_point_id: int, values: dict[str, Any]) -> m.BasePoint:
    """``values``: the fields sent; a null clears ``site_id``, a σ or the deflection (astronomical again)."""
    row = get_or_404(db, m.BasePoint, base_point_id, "base point")
    if "name" in values:
        values["name"] = unique_name(db, m.BasePoint, values["name"], "base point", row.id)
    _check_site(db, values.get("site_id"))
    one = both_or_neither_deflection(values.get("deflection_xi_arcsec", row.deflection_xi_arcsec),
                                     values.get("deflection_eta_arcsec", row.deflection_eta_arcsec))
    if one:
        raise ApiError.of(422, _ONE_COMPONENT, one)
    return update(db, who, row, values)


# --- instruments ----------------------------------------------------------------------------

def create_instrument(db: Session, who: Caller, values: dict[str, Any]) -> m.Instrument:
    if registers.instrument_by_serial(db, values["serial"]) is not None:
        raise conflict("registers.serial_exists", "serial", serial=values['serial'])
    return create(db, who, m.Instrument(**values, created_at=utcnow()))


def patch_instrument(db: Session, who: Caller, instrument_id: int, values: dict[str, Any]) -> m.Instrument:
    """``values``: the fields sent; a null clears a limit or the camera, on a required field 422."""
    row = get_or_404(db, m.Instrument, instrument_id, "instrument")
    return update(db, who, row, values)


# --- campaigns ------------------------------------------------------------------------------

def campaign_out(db: Session, row: m.Campaign) -> CampaignOut:
    out = CampaignOut.model_validate(row)
    out.session_ids = session_store.session_ids_of_campaign(db, row.id)
    return out


def _check_campaign(db: Session, values: dict, row: m.Campaign | None = None) -> None:
    check_references(db, values)
    start = values.get("starts_on", row.starts_on if row else None)
    end = values.get("ends_on", row.ends_on if row else None)
    if start and end and end < start:
        raise ApiError.of(422, "registers.campaign_dates", "ends_on")
    name = values.get("name")
    if name is not None:
        other = registers.campaign_by_name(db, name)
        if other is not None and (row is None or other.id != row.id):
            raise conflict("registers.campaign_exists", "name", name=name)


def list_campaigns(db: Session) -> list[CampaignOut]:
    return [campaign_out(db, r) for r in registers.list_rows(db, m.Campaign)]


def get_campaign(db: Session, campaign_id: int) -> CampaignOut:
    return campaign_out(db, get_or_404(db, m.Campaign, campaign_id, "campaign"))


def create_campaign(db: Session, who: Caller, values: dict[str, Any]) -> CampaignOut:
    _check_campaign(db, values)
    row = create(db, who, m.Campaign(**values, created_by_id=who.user_id, created_at=utcnow()))
    return campaign_out(db, row)


def patch_campaign(db: Session, who: Caller, campaign_id: int, values: dict[str, Any]) -> CampaignOut:
    row = get_or_404(db, m.Campaign, campaign_id, "campaign")
    if values.get("notes", "") is None:
        values["notes"] = ""
    if values.get("name", "") is None:
        values.pop("name")
    _check_campaign(db, values, row)
    return campaign_out(db, update(db, who, row, values))


# --- star catalogs --------------------------------------------------------------------------

def search_stars(db: Session, catalog_id: int, **query: Any) -> list[m.Star]:
    """Stars brightest first; a box with ``ra_min_deg > ra_max_deg`` crosses 0h."""
    get_or_404(db, m.StarCatalog, catalog_id, "catalog")
    bad = text_problem(query.get("q"))
    if bad:
        raise ApiError.of(422, bad[1], "q")
    return list(catalogs.search_stars(db, catalog_id, **query))


def patch_catalog(db: Session, who: Caller, catalog_id: int, values: dict[str, Any]) -> m.StarCatalog:
    """Rename, describe, or make the default (``is_default: true``; the one default before
    stops being it, in the same transaction). ``is_default: false`` on the default is refused:
    another catalog is made the default instead."""
    row = get_or_404(db, m.StarCatalog, catalog_id, "catalog")
    if values.get("is_default", True) is None or values.get("name", "") is None:
        key = "is_default" if values.get("is_default", True) is None else "name"
        raise ApiError.of(422, "registers.null_required", key, field=key)
    make_default = values.pop("is_default", None)
    if make_default is False and row.is_default:
        raise conflict("registers.catalog_default_off", "is_default", name=row.name)
    if "name" in values:
        values["name"] = registry_name(values["name"])
        for other_id, other in registers.names_with_ids(db, m.StarCatalog):
            if other_id != row.id and registry_name(other) == values["name"]:
                raise conflict("registers.catalog_exists", "name", other=other)
    if "description" in values and values["description"] is None:
        values["description"] = ""
    changes = {k: v for k, v in values.items() if getattr(row, k) != v}
    if changes:
        audit_log.update(db, who, row, changes)
    if make_default:
        catalogs.make_default(db, who, row)
    commit(db)
    return row


def import_catalog(db: Session, who: Caller, name: str, fmt: str, content: str,
                   description: str | None) -> m.StarCatalog:
    """Import a catalog file: the StarCal CSV or the OS-BSC fixed-width format."""
    name = registry_name(name)
    for other in catalogs.catalog_names(db):
        if registry_name(other) == name:
            raise conflict("registers.catalog_exists", "name", other=other)
    try:
        if fmt == "csv":
            cat = read_csv(content, name)
        else:
            cat, _names = read_os_bsc(content, name)
    except InputError as exc:
        raise InputError([p.at(f"content: {p.field}" if p.field else "content")
                          for p in exc.problems]) from None
    row = catalogs.store_catalog(db, who, cat, name, fmt, description=description or None)
    commit(db)
    return row
