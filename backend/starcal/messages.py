"""StarCal's server messages: one catalog, ``code → English template``.

Every refusal the server answers (and every problem the CLI prints) names a code of
:data:`MESSAGES`; its ``params`` fill the template's fields (:py:meth:`str.format` syntax:
``{name}``, ``{name!r}``, ``{name:g}``, ``{name:.1f}``). Clients translate by code
(``frontend/servermessages.js`` holds the English and 简体中文 templates of every code) and
fall back to the English text. docs/api.md ("Error codes") lists them all.
"""

from __future__ import annotations

import string
from collections.abc import Mapping
from typing import Any

from pydantic_core import PydanticCustomError

__all__ = ["MESSAGES", "fields_of", "jsonable", "message_of", "pydantic_error", "render"]


def render(code: str, params: Mapping[str, Any]) -> str:
    """The English text of ``code`` with ``params`` filled in (KeyError: an unknown code).

    A param may itself be a message (``{"code", "params"}``, e.g. a Problem's ``to_dict()``)
    or a list of them (joined with "; "): ``"HIP {hip}: {problem}"``.
    """
    return MESSAGES[code].format(**{k: _text(v) for k, v in params.items()})


def _is_message(value: Any) -> bool:
    return isinstance(value, Mapping) and "code" in value and "params" in value


def _text(value: Any) -> Any:
    if _is_message(value):
        return render(value["code"], value["params"])
    if isinstance(value, list) and value and all(_is_message(v) for v in value):
        return "; ".join(render(v["code"], v["params"]) for v in value)
    return value


def fields_of(template: str) -> dict[str, str]:
    """``{name: conversion+spec}`` of a template's fields: ``"{n:g} {a!r}"`` → ``{n: ":g", a: "!r"}``."""
    out: dict[str, str] = {}
    for _text, name, spec, conversion in string.Formatter().parse(template):
        if name is not None:
            out[name] = (f"!{conversion}" if conversion else "") + (f":{spec}" if spec else "")
    return out


def _plain(value: Any) -> Any:
    if hasattr(value, "code") and hasattr(value, "params"):  # a nested Problem
        return {"code": value.code, "params": value.params}
    if value is None or isinstance(value, bool | int | float | str):
        return value
    if hasattr(value, "item") and callable(value.item):  # numpy scalars
        try:
            return _plain(value.item())
        except (TypeError, ValueError):
            pass
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    return str(value)


def jsonable(params: Mapping[str, Any]) -> dict[str, Any]:
    """``params`` as JSON values (numpy scalars unwrapped, anything else as text)."""
    return {str(k): _plain(v) for k, v in params.items()}


def message_of(code: str, /, **params: Any) -> dict[str, Any]:
    """A message to nest in another's params: ``Problem.of("catalog.star", f, hip=1,
    problem=message_of(...))``."""
    return {"code": code, "params": jsonable(params)}


def pydantic_error(code: str, /, **params: Any) -> PydanticCustomError:
    """A validator's refusal that keeps its code: pydantic reports ``type == code``, ``ctx == params``."""
    return PydanticCustomError(code, render(code, params), jsonable(params))


#: code → English template (str.format fields); the one catalog of server messages
MESSAGES: dict[str, str] = {
    "accounts.1_64_letters": "1 to 64 letters, digits or . _ @ -",
    "accounts.choose_password_different": "choose a password different from the current one",
    "accounts.current_password_wrong": "the current password is wrong",
    "accounts.last_admin": "{username!r} is the last active admin: make another admin first",
    "accounts.only_admin_may": (
        "only an admin may create a key for another account; create it for yourself (leave out user_id) or "
        "ask an admin"
    ),
    "accounts.only_supervisor_who": "only the supervisor who created a key (or an admin) may revoke it",
    "accounts.password_200_characters": "a password has {min_password_length} to 200 characters",
    "accounts.station_key_does": "a station key does not sign out: a supervisor revokes it",
    "accounts.station_keys_cannot": "station keys cannot change passwords",
    "accounts.station_keys_cannot_2": "station keys cannot manage accounts",
    "accounts.station_keys_cannot_3": "station keys cannot create keys",
    "accounts.user_exists": "user {username!r} exists",
    "arc_length.band_needs_0": "the band needs 0 ≤ min_elevation_deg < max_elevation_deg ≤ 89",
    "arc_length.burst_spans_s": (
        "burst {label!r} spans {span:.0f} s, more than {max_burst_span_s:g} s: a burst is the frames of "
        "one pointing; give each pointing its own label"
    ),
    "arc_length.catalog_holds_no": "the catalog holds no Polaris (HIP 11767)",
    "arc_length.choose_between_1": "choose between 1 and 60 stars",
    "arc_length.classic_mode_without": (
        "classic mode without UTC on the sightings needs the night's date here, as ISO 8601 UTC (e.g. "
        "'2024-03-01T20:00:00Z')"
    ),
    "arc_length.every_pair_face": "every pair of this face uses a rejected sighting",
    "arc_length.every_pair_was": (
        "every pair was rejected as a blunder: check the targets, or reduce with options.reject_outliers = "
        "false to see the raw pairs"
    ),
    "arc_length.give_list_term": "give a list of term names, e.g. [\"IE\", \"CA\", \"NPAE\"]",
    "arc_length.give_reference_star": "give the reference star's name, e.g. 'Polaris'",
    "arc_length.must_number_from": "must be a number from 2 to 100 (the k of |v| > k·s)",
    "arc_length.must_number_seconds": "must be a number ≥ {minimum:g} (seconds)",
    "arc_length.unknown_mode_use": "unknown mode {mode!r}: use 'compensated' or 'classic'",
    "arc_length.unknown_pairing_use": "unknown pairing {pairing!r}: use one of {pairings}",
    "arc_length.window_must_between": "the window must be between 60 s and 6 h",
    "arc_pointing.no_pairs_fit": "no pairs to fit",
    "arc_pointing.pairs_lack_use": "the pairs lack {args}: use an arc-length report of this version",
    "arc_pointing.pairs_too_few": (
        "{sum} pairs are too few for {m} observable terms ({fitted}): need at least one more pair than "
        "terms"
    ),
    "auth.key_unknown": "station key unknown or revoked",
    "auth.sign_in": "sign in: send a bearer token (POST /api/v1/auth/token) or a station key in X-API-Key",
    "auth.token_invalid": "token invalid, expired or signed out: sign in again",
    "backup.exists_choose_new": "{target} exists: choose a new file name (a backup never overwrites)",
    "backup.failed": "{cmd} failed: {strip}",
    "backup.memory_sqlite_database": "an in-memory SQLite database cannot be backed up or restored",
    "backup.no_such_directory": "no such directory: {parent}",
    "backup.no_such_file": "no such file: {source}",
    "backup.not_installed_install": (
        "{cmd} is not installed: install the PostgreSQL client tools (e.g. apt-get install "
        "postgresql-client)"
    ),
    "backup.not_pg_dump": "{source} is not a pg_dump custom-format file (the database is PostgreSQL)",
    "backup.not_sqlite_backup": "{source} is not a SQLite backup (the database is SQLite)",
    "backup.sqlite_file_but": "{source} is a SQLite file but not a StarCal database",
    "body.body_not_utf": "the body is not UTF-8 text",
    "body.json_nested_too": "JSON nested too deeply",
    "body.not_valid_json": "{args} is not valid JSON: a reading must be a finite number",
    "body.not_valid_json_2": "not valid JSON: {msg} at line {lineno} column {colno}",
    "body.request_body_empty": "the request body is empty: send a JSON document",
    "bursts.burst_mixes_burst": (
        "burst {names!r} mixes {targets!r} and {targets_2!r}: a burst is the frames of one star"
    ),
    "bursts.burst_mixes_face": (
        "burst {names!r} mixes face {faces} and face {faces_2}: a burst is the frames of one star on one "
        "face (give each face its own burst label)"
    ),
    "catalog.csv_header_lacks": "CSV header lacks {missing}; expected columns: {csv_columns}",
    "catalog.csv_holds_no": "the CSV holds no stars",
    "catalog.epoch": (
        "epoch {epoch:g} (year {year:.1f}) is outside {min_year:.0f}-{max_year:.0f}: give a TT Julian "
        "date, e.g. 2448349.0625 for J1991.25"
    ),
    "catalog.file_holds_no": "the file holds no OS-BSC records",
    "catalog.must_0_360": "must be in [0, 360)",
    "catalog.must_90_90": "must be in [-90, 90]",
    "catalog.must_finite": "must be finite",
    "catalog.no_such_file": "no such file: {file}",
    "catalog.not_integer": "not an integer: {value!r}",
    "catalog.not_number": "not a number: {text_value!r}",
    "catalog.not_os_bsc": "not an OS-BSC record: {exc}",
    "catalog.parallax": "parallax {parallax:g} mas is outside {low:g} ... {high:g} mas",
    "catalog.proper_motion": (
        "proper motion {pm:.0f} mas/yr is over {max_pm:.0f} mas/yr (11\"/yr): proper motions are in mas/yr"
    ),
    "catalog.radial_velocity": (
        "radial velocity {rv:g} km/s is over {max_rv:,.0f} km/s in magnitude: radial velocities are in "
        "km/s"
    ),
    "catalog.right_ascension_declination": "right ascension or declination out of range",
    "catalog.star": "HIP {hip}: {problem}",
    "catalog.unknown_csv_column": "unknown CSV column(s) {unknown}; expected: {csv_columns}",
    "checker.grade_must_1": "grade must be 1 or 2, not {grade!r}",
    "checker.rule_set_no": "rule set {name!r} has no grade {grade!r}; it has grade {grades}",
    "checker.unknown_rule_set": "unknown rule set {name!r}; known: {known}",
    "choice.one_of": "Input should be {expected}",
    "client.error": "{error}",
    "client.refused": "{message} (HTTP {status})",
    "context.reduction_could_not": "the reduction could not be computed from this input ({name}: {exc})",
    "db.conflict": (
        "conflicts with a stored record (a name, serial or client_id already in use, or a reference to a "
        "missing record)"
    ),
    "db.not_storable": (
        "a value could not be stored: check numbers and text for out-of-range or unprintable content"
    ),
    "db.out_of_range": (
        "a value is out of the range the database stores (a number too large, or text it cannot hold)"
    ),
    "db.overflow": "a number is too large to look up or store ({error})",
    "db.unavailable": "the database is busy or unavailable; retry shortly",
    "deflection.give_both_components": (
        "give both components of the deflection of the vertical (ξ north, η east, arcsec) to convert "
        "geodetic coordinates to astronomical, or neither for astronomical coordinates"
    ),
    "deps.account_station_key": "the account of this station key is disabled",
    "deps.needs_role_you": "this needs the {role} role; you are signed in as {role_2}",
    "deps.station_key_unknown": "station key unknown or revoked: ask a supervisor for a new one",
    "document.finite_number": "must be a finite number (NaN and Infinity are not readings)",
    "document.miss_pair": (
        "give miss_x_{unit} and miss_y_{unit} together (the star image's offset from the boresight in the "
        "camera frame)"
    ),
    "document.miss_units": "give the miss distance in arcsec or in pixels, not both",
    "document.unknown_field": "unknown field (check the spelling; see the exchange format in the README)",
    "eop.give_file_s": "give the file's own name, e.g. finals2000A.data",
    "eop.holds_no_earth": "{path} holds no Earth-orientation rows",
    "eop.no_eop_upload": "no EOP upload {upload_id}: `GET /api/v1/eop` lists them",
    "eop.no_such_file": "no such file: {path}",
    "eop.not_iers_finals2000a": (
        "{path} is not an IERS finals2000A / Bulletin A file ({exc}). Download finals2000A.all, "
        "finals2000A.data or finals2000A.daily from the IERS and try again."
    ),
    "eop.not_text_file": "{file} is not a text file (UTF-8)",
    "eop.plain_file_name": (
        "give a plain file name such as finals2000A.data (letters, digits, '.', '_', '-'; no path, not "
        "starting with '.')"
    ),
    "eop_checks.file_holds_no": "the file holds no finals2000A rows; the file is not used",
    "eop_checks.line_days_between": (
        "line {line_no}: {value:.0f} days between MJD {prev:.2f} and {mjd:.2f} (at most "
        "{max_gap_days:.0f}); the file is not used"
    ),
    "eop_checks.line_flag_must": (
        "line {line_no}: the {what} flag is {value!r}: it must be 'I' (measured) or 'P' (predicted); the "
        "file is not used"
    ),
    "eop_checks.line_measured_value": (
        "line {line_no}: a measured {what} value follows predicted ones (from line {predicted_since}): "
        "predictions come last; the file is not used"
    ),
    "eop_checks.line_mjd_does": (
        "line {line_no}: MJD {mjd:.2f} does not follow {prev:.2f}: the dates must increase; the file is "
        "not used"
    ),
    "eop_checks.line_must_under": (
        "line {line_no}: {name} = {v} {unit}: it must be under {limit:g} {unit} in magnitude; the file is "
        "not used"
    ),
    "eop_checks.line_no_mjd": "line {line_no}: no MJD in columns 8-15; the file is not used",
    "eop_checks.line_not_finals2000a": (
        "line {line_no}: not a finals2000A row (MJD in columns 8-15, x 19-27, y 38-46, UT1-UTC 59-68); the "
        "file is not used"
    ),
    "eop_checks.line_polar_motion": (
        "line {line_no}: polar motion {name} = {v} arcsec: |{name}| must be under {max_pole_arcsec:g} "
        "arcsec; the file is not used"
    ),
    "eop_checks.line_ut1_utc": (
        "line {line_no}: UT1-UTC = {dut1} s: |UT1-UTC| is always under {max_dut1_s:g} s; the file is not "
        "used"
    ),
    "eop_checks.line_values_again": (
        "line {line_no}: values again after rows without any (from line {values_ended_at}); the file is "
        "not used"
    ),
    "equal_altitude.choose_altitude_between": "choose an altitude between 10° and 80°",
    "equal_altitude.choose_between_3": "choose between 3 and 40 stars (the standard asks 12–16)",
    "equal_altitude.window_must_between": "the window must be between 10 min and 4 h",
    "exchange.document_must_json": "the document must be a JSON object",
    "exports.session_no_stored": "session {session_id} has no stored reduction yet: reduce it first",
    "faces.face_right_azimuth": (
        "face-right azimuth disagrees with its face-left partner by {wrap_pi:.1f}° after removing 180°: "
        "give face-right azimuths as read on the circle (about face-left + 180°)"
    ),
    "fit.equal_altitude_solution": (
        "the equal-altitude solution did not converge from the approximate site: give site.latitude_deg / "
        "longitude_deg within a few degrees and check the targets"
    ),
    "groups.group_sightings_more": "group {g!r} has {sum} sightings: more than {value} are needed",
    "groups.group_star_s": (
        "group {g!r} has {n_stars} star(s): at least {min_stars} stars are needed to solve latitude, "
        "longitude and the altitude term (the standard asks for 12 to 16)"
    ),
    "groups.sightings_group_lie": (
        "the sightings of group {g!r} lie {value:.2f} days apart: one group is one session (at most "
        "{max_group_span_h:g} h); give each session its own group label"
    ),
    "groups.some_sightings_name": (
        "some sightings name a group and this one does not: give every sighting its group label"
    ),
    "history.no_session": "no session {session_id}",
    "http.error": "{detail}",
    "http.method_not_allowed": "Method Not Allowed",
    "http.not_found": "Not Found",
    "jsontext.key_given_twice": "the key {key!r} is given twice in one JSON object: send each field once",
    "jsontext.number_more_than": (
        "a number has more than {max_int_digits} digits: send readings as ordinary numbers"
    ),
    "length.list_max": "List should have at most {max_length} items after validation, not {actual_length}",
    "length.list_min": "List should have at least {min_length} items after validation, not {actual_length}",
    "length.text_max": "String should have at most {max_length} characters",
    "length.text_min": "String should have at least {min_length} characters",
    "login.too_many_failed": "too many failed sign-ins: wait {seconds} s before trying again",
    "login.too_many_sign": "too many sign-ins at once: try again in a few seconds",
    "login.wrong_username_password": "wrong username or password",
    "logs.use_one": "{log_format!r}: use one of {formats}",
    "logs.use_one_2": "{level!r}: use one of {levels}",
    "low_elevation.below_minimum_elevation": (
        "{el_deg:g}° is below {min_elevation_deg:g}°, the minimum elevation: refraction there is uncertain "
        "by {u:.1f}\" ({uncertainty}); sight stars higher, exclude this reading, or set "
        "options.min_elevation_deg to override"
    ),
    "low_elevation.must_number_degrees": "must be a number of degrees from 0 to 90",
    "low_elevation.unknown_model_use": "unknown model {name!r}: use {models}",
    "miss_distance.beyond_field_view": (
        "{v:g}″ is beyond the field of view (±{value:g}″, camera.field_of_view_{axis}_arcsec {fov:g}″): "
        "not an image in this camera; check the offset's unit, or exclude the frame"
    ),
    "miss_distance.miss_distance_pixels": (
        "a miss distance in pixels needs camera.plate_scale_arcsec_per_px (or give miss_x_arcsec)"
    ),
    "miss_distance.sightings_others_carry": (
        "sightings[{first}] and {value} others carry a miss distance: give the instrument's camera block "
        "(camera.rotation_deg, and camera.plate_scale_arcsec_per_px for pixels)"
    ),
    "options.must_1_2": "must be 1 or 2",
    "options.must_number_from": "must be a number from {lo:g} to {hi:g}",
    "options.must_text": "must be a text",
    "options.unknown_option_known": "unknown option; known: {options}",
    "options.use_0_no": "use 0 (no rejection) or at least 2",
    "pairing.no_polaris_star": (
        "no Polaris–star pair: the sightings contain no {what}; the arc method needs Polaris and at least "
        "one other star read one after the other"
    ),
    "pairing.pair_label_matches": (
        "pair label {label!r} matches {n_mates} Polaris sightings: give the label to one Polaris sighting "
        "(or to the two that bracket the star)"
    ),
    "pairing.pairing_explicit_needs": "pairing 'explicit' needs a pair label on every star sighting",
    "personal_equation.epoch_utc_not": "epoch_utc {value!r} is not an ISO 8601 instant",
    "personal_equation.not_equal_altitude": "not an equal-altitude report (method must be 'equal_altitude')",
    "personal_equation.not_json": "{path} is not JSON: {exc}",
    "personal_equation.post_older_than": (
        "POST ({epoch_utc}) is older than PRE ({epoch_utc_2}): give the pre-campaign calibration first"
    ),
    "personal_equation.report_no_epoch": (
        "the report has no epoch_utc: give an equal-altitude report made by starcal"
    ),
    "personal_equation.report_no_personal": (
        "the report has no personal_equation_s: reduce the base-point observations with "
        "known_longitude_deg set"
    ),
    "planning.must_number_within": "must be a number within [-90, 90] degrees",
    "planning.must_number_within_2": "must be a number within [-180, 360] degrees",
    "planning.must_within_500": "must be within [-500, 9000] m",
    "pointing.azimuths_but_elevations": (
        "{n_azimuth_deg} azimuths but {n_elevation_deg} elevations: give one of each per reading"
    ),
    "pointing.give_either_fit": "give either fit (a fit report: its {key} are kept) or terms, not both",
    "pointing.give_exactly_one": (
        "give exactly one of model ({{term: arcsec}}) or pointing_model_id (a stored model)"
    ),
    "pointing.give_terms_term": (
        "give terms ({{term: arcsec}}) or fit (the report of POST /api/v1/pointing/fit)"
    ),
    "pointing.model_diverges_elevation": (
        "the model diverges at this elevation (tan E, sec E near the zenith): correct readings below 89.9°"
    ),
    "pointing.must_finite_non": "must be a finite, non-negative number of arcseconds",
    "pointing.must_number_points": "must be the number of points fitted (a positive integer)",
    "pointing.not_pointing_model": (
        "not a pointing-model fit report (method {value!r}): send the answer of POST /api/v1/pointing/fit"
    ),
    "pointing.not_utf_8": "{path} is not UTF-8 text",
    "pointing.not_valid_json": "not valid JSON: {msg} at line {lineno}",
    "pointing.one_source": (
        "give exactly one of tpoint (file text), document (time-angle exchange document) or session_id; "
        "got {given}"
    ),
    "pointing_export.cannot_read_database": (
        "cannot read the database ({name}): is STARCAL_DATABASE_URL a migrated StarCal database (starcal "
        "serve --migrate-only)?"
    ),
    "pointing_export.give_server_s": "{server!r}: give the server's URL, e.g. http://starcal:8000",
    "pointing_export.no_session_database": "no session {session_id} in the database",
    "pointing_export.server_unreachable": "server unreachable: {exc}",
    "pointing_export.session_ids_start": "session ids start at 1",
    "pointing_export.set_starcal_api": "set STARCAL_API_KEY to a station key to read from --server",
    "pointing_model.both_fitted_fixed": "{key} is both fitted and fixed: list it in one place only",
    "pointing_model.clip_sigma_must": "clip_sigma must be positive (e.g. 3)",
    "pointing_model.correlation_limit_must": "correlation_limit must be between 0 and 1 (e.g. 0.95)",
    "pointing_model.fixed_term_needs": "a fixed term needs a finite value in arcseconds",
    "pointing_model.no_terms_fit": "no terms to fit; choose among {terms}",
    "pointing_model.observed_raw_azimuth": (
        "observed and raw azimuth/elevation arrays must have one equal length"
    ),
    "pointing_model.point_does_not": "point {k} does not exist: there are {n} points (0..{value})",
    "pointing_model.point_not_excluded": "point {i} is not excluded: nothing to restore",
    "pointing_model.points_give_equations": (
        "{size} points give {value} equations: too few for {m} terms; need at least one more equation than "
        "terms (restore points or fit fewer terms)"
    ),
    "pointing_model.tf_hece": (
        "TF and HECE are the same function of elevation (ΔE ∝ cos E, opposite signs): fit one of them"
    ),
    "pointing_model.unknown_term_starcal": "unknown term {t!r}; StarCal fits {terms}",
    "pointing_model.unknown_term_starcal_2": "unknown term {name!r}; StarCal fits {terms}",
    "pointing_models.give_id_stored": (
        "give the id of a stored pointing model (a positive integer; GET "
        "/api/v1/instruments/{{id}}/pointing-models lists them)"
    ),
    "pointing_models.give_pointing_model": (
        "give pointing_model_id (a stored model) or pointing_model ({{term: arcsec}}), not both"
    ),
    "pointing_models.no_pointing_model": "no pointing model with id {ident}",
    "pointing_models.pointing_model_belongs": (
        "pointing model {ident} ({name!r}) belongs to instrument {instrument_id}, not to this session's "
        "instrument {instrument_id_2}: use a model fitted for this instrument"
    ),
    "pointing_models.stored_pointing_model": (
        "a stored pointing model is applied in arc-length reductions; this session's method is {method!r}"
    ),
    "pointing_models.stored_pointing_model_2": (
        "a stored pointing model is applied in arc-length reductions; this document's method is {value!r}"
    ),
    "pointing_session.error_but_no": "{term} has an error but no value in the model's terms",
    "pointing_session.give_errors_term": "give the errors as {{term: sigma_arcsec or null}}",
    "pointing_session.give_model_term": (
        "give the model as {{term: value_arcsec}}, e.g. {{\"IA\": 1209.2, \"IE\": -12.5}}"
    ),
    "pointing_session.must_finite_non": "must be a finite, non-negative number of arcseconds (or null)",
    "pointing_session.must_finite_number": "must be a finite number of arcseconds",
    "pointing_session.over_3_not": "{value:g}″ is over 3°: not a pointing-model term (values are arcseconds)",
    "pointing_session.pointing_model_fitted": (
        "a pointing model is fitted to a time-angle session (exact UTC and a surveyed site); this "
        "document's method is {method!r}"
    ),
    "push.give_1_sightings": "give 1..{max_batch} sightings per request",
    "push.give_least_1": "give at least 1 attempt",
    "push.give_server_s": "{url!r}: give the server's URL, e.g. http://starcal:8000",
    "push.give_session_id": "give --session ID (the session to store into) or --create-session",
    "push.neither_utf_8": "{path} is neither UTF-8 JSON nor a spool file",
    "push.session_was_created": (
        "session {session_id} was created and holds none of them: fix the file, then push it with "
        "--session {session_id}"
    ),
    "push.set_station_key": (
        "set {env_key} to the station key (a supervisor creates it: POST /api/v1/api-keys; it is shown "
        "once)"
    ),
    "push.spool_keeps_each": (
        "a spool keeps each sighting's session: leave out --session, --create-session and --spool when "
        "FILE is a spool"
    ),
    "range.ge": "Input should be greater than or equal to {ge}",
    "range.gt": "Input should be greater than {gt}",
    "range.le": "Input should be less than or equal to {le}",
    "range.lt": "Input should be less than {lt}",
    "record.not_found": "no {what} with id {id}",
    "reduce.give_key_value": (
        "{item!r}: give KEY=VALUE with KEY an option name such as mode or fit_pointing_terms"
    ),
    "reduction.equal_altitude_needs": (
        "equal altitude needs an approximate site (latitude_deg, longitude_deg, height_m) to start from: a "
        "map or tablet GNSS position is enough"
    ),
    "reductions.every_sighting_excluded": "every sighting is excluded: nothing to reduce",
    "reductions.required_method_give": "required by this method: give the instant in UTC",
    "reductions.unknown_method": "unknown method {method!r}",
    "registers.campaign_ends_before": "the campaign ends before it starts",
    "registers.campaign_named_exists": "a campaign named {name!r} exists",
    "registers.catalog_named_exists": (
        "a catalog named {other!r} exists (names are compared after Unicode NFKC normalisation)"
    ),
    "registers.deflection_both": (
        "give both components of the deflection of the vertical (deflection_xi_arcsec and "
        "deflection_eta_arcsec) for geodetic coordinates, or neither for astronomical ones"
    ),
    "registers.give_name_that": "give the {what} a name that is not only white space",
    "registers.instrument_serial_exists": "an instrument with serial {serial!r} exists",
    "registers.named_exists_names": (
        "a {what} named {other!r} exists (names are compared after Unicode NFKC normalisation)"
    ),
    "registers.no_site_id": "no site with id {site_id}",
    "request.finite_number": "must be a finite number (NaN and Infinity are not accepted)",
    "request.invalid": "{error}",
    "request.invalid_request": "invalid request",
    "request.json_invalid": "not valid JSON: {error}",
    "request.required": "required",
    "request.timezone": "give the time zone: UTC instants end in 'Z' or '+00:00'",
    "request.too_large": "the body is larger than {max_bytes} bytes: send fewer sightings per request",
    "request.unknown_field": "unknown field (check the spelling)",
    "review.comment_required": "write a comment: why the session is approved or returned",
    "review.reason_required": "give the reason for excluding or restoring this reading",
    "review.sighting_already": "sighting {sighting_id} is already {state_now}",
    "scopes.ingest_only": (
        "this station key has the ingest scope: it may read plans and catalogs and record sightings in its "
        "own sessions only (ask a supervisor for a key with another scope)"
    ),
    "scopes.read_only": "this station key has the read scope: it may only read",
    "serve.cannot_listen": "cannot listen on {host}:{port}: {strerror}",
    "serve.migrate_only_no": "--migrate-only and --no-migrate contradict each other",
    "serve.port_already_use": (
        "port {port} on {host} is already in use (another starcal serve?): stop that program or choose "
        "another --port"
    ),
    "server.internal": "internal server error: the server logged it with this request_id; please report it",
    "sessions.approval_needs_stored": (
        "approval needs a stored reduction of the current sightings: {why}. The observer withdraws the "
        "submission, reduces (POST .../reduce) and submits again, or a supervisor returns it"
    ),
    "sessions.four_eyes_you": "four eyes: you may not approve this session: {conflicts}; {advice}",
    "sessions.frozen": (
        "the session is submitted for review and frozen: withdraw the submission first (PATCH status "
        "\"draft\"; a supervisor may return it instead), change it, then submit again"
    ),
    "sessions.give_reason_excluding": "give the reason for excluding this reading",
    "sessions.list_sightings_empty": "the list of sightings is empty",
    "sessions.most_sightings_per": "at most {max_batch} sightings per request",
    "sessions.observers_ingest_station": (
        "observers and ingest station keys may change their own sessions only"
    ),
    "sessions.observers_ingest_station_2": (
        "observers and ingest station keys create sessions for themselves only"
    ),
    "sessions.only_observer_supervisor": "only the observer (or a supervisor) submits or withdraws a session",
    "sessions.only_supervisors_approve": "only supervisors approve or return sessions",
    "sessions.only_supervisors_write": "only supervisors write review comments",
    "sessions.override_reason_admin": (
        "override_reason is for an admin approving a session the four-eyes rule would refuse; leave it out"
    ),
    "sessions.send_one_sighting": "send one sighting (a JSON object) or a JSON list of sightings",
    "sessions.session_approved_cannot": (
        "the session is approved and cannot change; record corrections in a new session or a new reduction "
        "version of an unapproved one"
    ),
    "sessions.session_cannot_become": "a {status} session cannot become {new_status}",
    "sessions.session_no_reduction": "session {session_id} has no reduction version {version}",
    "sessions.session_no_sighting": "session {id} has no sighting {sighting_id}",
    "sessions.session_no_sightings": "the session has no sightings yet",
    "sessions.session_no_sightings_2": "the session has no sightings to submit",
    "sessions.sighting_must_json": "a sighting must be a JSON object",
    "star.unknown": (
        "unknown star {name!r}. Use a HIP number (e.g. 'HIP 11767'), a proper name, a Bayer designation "
        "('alpha UMi', 'α UMi') or a Chinese name ('勾陈一')."
    ),
    "star.unknown_suggest": (
        "unknown star {name!r}. Did you mean: {suggestions}? Use a HIP number (e.g. 'HIP 11767'), a proper "
        "name, a Bayer designation ('alpha UMi', 'α UMi') or a Chinese name ('勾陈一')."
    ),
    "stars.hip_not_catalog": "HIP {hip} ({name!r}) is not in catalog {name_2!r}",
    "stars.no_targets_given": "no targets given",
    "text.nul": "text must not contain NUL characters",
    "text.pattern": "String should match pattern '{pattern}'",
    "text.surrogate": "text must be valid Unicode (a lone surrogate was sent)",
    "time_angle.site_marked_approximate": (
        "the site is marked approximate: the time-angle method needs surveyed coordinates (an error of "
        "0.5° is 1800\" in the residuals); give them with approximate=false, or use the arc-length method"
    ),
    "time_angle.time_angle_method": (
        "the time-angle method needs the station's surveyed coordinates: give site.latitude_deg, "
        "site.longitude_deg and site.height_m (or use the arc-length method, which needs no site)"
    ),
    "tpoint_export.every_reading_face": (
        "every reading is face right: TPOINT alt-az records are face left; export a session with face-left "
        "readings"
    ),
    "tpoint_file.date": "date {date} is not a calendar date (year month day)",
    "tpoint_file.empty_file_tpoint": (
        "empty file: a TPOINT file starts with a caption line, then ': ALTAZ', the run-parameters line and "
        "one record per star"
    ),
    "tpoint_file.expected_4_numbers": (
        "expected 4 numbers (observed azimuth, observed elevation, raw azimuth, raw elevation, degrees; or "
        "12 as d m s), optionally followed by the sidereal time (h m); found {what}: {body!r}"
    ),
    "tpoint_file.height": "height {h:g} m is out of range (-500..9000)",
    "tpoint_file.humidity": "relative humidity {rh:g} must be a fraction 0..1",
    "tpoint_file.latitude": "latitude {latitude} is not a latitude (±d m s, |φ| ≤ 90°)",
    "tpoint_file.minutes_seconds_must": "minutes and seconds must be 0 ≤ m, s < 60 in d m s angles: {body!r}",
    "tpoint_file.more_unreadable_lines": (
        "{n_rest} more unreadable lines, not listed: is this a TPOINT ALTAZ file?"
    ),
    "tpoint_file.no_altaz_option": (
        "no ': ALTAZ' option: TPOINT reads such a file as equatorial (HA/Dec), which StarCal does not fit; "
        "add ': ALTAZ' after the caption if the records are azimuth/elevation"
    ),
    "tpoint_file.no_observation_records": "no observation records after the run parameters",
    "tpoint_file.no_run_parameters": (
        "no run-parameters line (latitude d m s, date y m d, temperature, pressure, height, humidity) and "
        "no records"
    ),
    "tpoint_file.observed_azimuth": "observed azimuth {value:g}° is out of range (-360..720)",
    "tpoint_file.observed_elevation": "observed elevation {value:g}° is not an elevation (-90..90)",
    "tpoint_file.option_after_run": (
        "option {body!r} after the run-parameters line: options go between the caption and the run "
        "parameters"
    ),
    "tpoint_file.pressure": "pressure {p:g} hPa is out of range (0..1200)",
    "tpoint_file.raw_azimuth": "raw azimuth {value:g}° is out of range (-360..720)",
    "tpoint_file.raw_elevation": "raw elevation {value:g}° is not an elevation (-90..90)",
    "tpoint_file.record_values": "{problems}",
    "tpoint_file.run_parameters": "run parameters: {problem}",
    "tpoint_file.run_parameters_line": (
        "run-parameters line expected: latitude (±d m s), UTC date (y m d), then temperature °C, pressure "
        "hPa, height m, relative humidity 0..1; found {text!r}"
    ),
    "tpoint_file.run_parameters_line_2": (
        "run-parameters line has {n_vals} numbers; at most 12 (latitude d m s, date y m d, T, P, height, "
        "RH, wavelength, lapse rate)"
    ),
    "tpoint_file.temperature": "temperature {t:g} °C is out of range (-80..60)",
    "tpoint_file.unknown_azimuth_convention": (
        "unknown azimuth convention {azimuth_convention!r}; use one of {conventions}"
    ),
    "tpoint_file.unknown_azimuth_convention_2": (
        "unknown azimuth convention {convention!r}; use one of {conventions}"
    ),
    "tpoint_file.wavelength": "wavelength {wl:g} µm is out of range",
    "type.bool": "must be true or false",
    "type.bool_text": "Input should be a valid boolean, unable to interpret input",
    "type.date": "Input should be a valid date in the format YYYY-MM-DD, {error}",
    "type.datetime": "Input should be a valid datetime, {error}",
    "type.datetime_type": "Input should be a valid datetime",
    "type.integer": "must be a whole number (not text, true or false)",
    "type.integer_fraction": "Input should be a valid integer, got a number with a fractional part",
    "type.integer_text": "Input should be a valid integer, unable to parse string as an integer",
    "type.list": "must be a JSON list",
    "type.number": "must be a number (not text, true or false)",
    "type.number_text": "Input should be a valid number, unable to parse string as a number",
    "type.object": "must be a JSON object",
    "type.text": "must be text (in double quotes)",
    "type.timezone": "Input should have timezone info",
    "user.no_user_see": "no user {username!r}: see `starcal user list`",
    "user.two_passwords_differ": "the two passwords differ",
    "user.user_exists_use": "user {username!r} exists: use `starcal user passwd`",
}
