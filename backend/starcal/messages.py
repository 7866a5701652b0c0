"""StarCal's server messages: one catalog, ``code → English template``.

Every refusal the server answers (and every problem the CLI prints) names a code of
:data:`MESSAGES`; its ``params`` fill the template's fields (:py:meth:`str.format` syntax:
``{name}``, ``{name!r}``, ``{name:g}``, ``{name:.1f}``). Clients translate by code
(``frontend/servermessages.js`` holds the 简体中文 template of every code; the English is the
answer's own ``message``, so this module is its one copy) and fall back to the English text.
docs/api.md ("Error codes") lists them all.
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
    or a list of them (joined with "; "): ``"HIP {hip}: {problem}"``; a list of plain values
    reads as pydantic lists allowed values (``'a', 'b' or 'c'``).
    """
    return MESSAGES[code].format(**{k: _text(v) for k, v in params.items()})


def _is_message(value: Any) -> bool:
    return isinstance(value, Mapping) and "code" in value and "params" in value


def _text(value: Any) -> Any:
    if _is_message(value):
        return render(value["code"], value["params"])
    if isinstance(value, list) and value and all(_is_message(v) for v in value):
        return "; ".join(render(v["code"], v["params"]) for v in value)
    if isinstance(value, list):  # allowed values, as pydantic says them: 'a', 'b' or 'c'
        items = [repr(v) for v in value]
        return " or ".join([", ".join(items[:-1]), items[-1]] if len(items) > 1 else items)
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
    "accounts.choose_password_different": "choose a password different from the current one",
    "accounts.current_password_wrong": "the current password is wrong",
    "accounts.key_for_other": (
        "only an admin may create a key for another account; create it for yourself (leave out user_id) or "
        "ask an admin"
    ),
    "accounts.key_no_accounts": "station keys cannot manage accounts",
    "accounts.key_no_keys": "station keys cannot create keys",
    "accounts.key_no_logout": "a station key does not sign out: a supervisor revokes it",
    "accounts.key_no_password": "station keys cannot change passwords",
    "accounts.key_revoke_owner": "only the supervisor who created a key (or an admin) may revoke it",
    "accounts.last_admin": "{username!r} is the last active admin: make another admin first",
    "accounts.password_length": "a password has {min_password_length} to 200 characters",
    "accounts.user_exists": "user {username!r} exists",
    "accounts.username_chars": "1 to 64 letters, digits or . _ @ -",
    "arc_length.all_pairs_rejected": (
        "every pair was rejected as a blunder: check the targets, or reduce with options.reject_outliers = "
        "false to see the raw pairs"
    ),
    "bursts.span": (
        "burst {label!r} spans {span:.0f} s, more than {max_burst_span_s:g} s: a burst is the frames of "
        "one pointing; give each pointing its own label"
    ),
    "arc_length.classic_needs_epoch": (
        "classic mode without UTC on the sightings needs the night's date here, as ISO 8601 UTC (e.g. "
        "'2024-03-01T20:00:00Z')"
    ),
    "arc_length.face_all_rejected": "every pair of this face uses a rejected sighting",
    "arc_length.no_polaris_in_catalog": "the catalog holds no Polaris (HIP 11767)",
    "arc_length.plan_band": "the band needs 0 ≤ min_elevation_deg < max_elevation_deg ≤ 89",
    "arc_length.plan_n_stars": "choose between 1 and 60 stars",
    "arc_length.plan_window": "the window must be between 60 s and 6 h",
    "arc_length.reference_target": "give the reference star's name, e.g. 'Polaris'",
    "arc_length.reject_sigma": "must be a number from 2 to 100 (the k of |v| > k·s)",
    "arc_length.seconds_min": "must be a number ≥ {minimum:g} (seconds)",
    "arc_length.terms_list": "give a list of term names, e.g. [\"IE\", \"CA\", \"NPAE\"]",
    "arc_length.unknown_mode": "unknown mode {mode!r}: use 'compensated' or 'classic'",
    "arc_length.unknown_pairing": "unknown pairing {pairing!r}: use one of {pairings}",
    "arc_pointing.no_pairs_fit": "no pairs to fit",
    "arc_pointing.pairs_lack_columns": "the pairs lack {args}: use an arc-length report of this version",
    "arc_pointing.pairs_too_few": (
        "{sum} pairs are too few for {m} observable terms ({fitted}): need at least one more pair than "
        "terms"
    ),
    "auth.busy": "too many sign-ins at once: try again in a few seconds",
    "auth.key_account_disabled": "the account of this station key is disabled",
    "auth.key_revoked": "station key unknown or revoked: ask a supervisor for a new one",
    "auth.key_unknown": "station key unknown or revoked",
    "auth.role_needed": "this needs the {role} role; you are signed in as {role_2}",
    "auth.sign_in": "sign in: send a bearer token (POST /api/v1/auth/token) or a station key in X-API-Key",
    "auth.throttled": "too many failed sign-ins: wait {seconds} s before trying again",
    "auth.token_invalid": "token invalid, expired or signed out: sign in again",
    "auth.wrong_password": "wrong username or password",
    "backup.failed": "{cmd} failed: {detail}",
    "backup.memory": "an in-memory SQLite database cannot be backed up or restored",
    "backup.no_such_directory": "no such directory: {parent}",
    "backup.no_such_file": "no such file: {source}",
    "backup.not_pg_dump": "{source} is not a pg_dump custom-format file (the database is PostgreSQL)",
    "backup.not_sqlite_backup": "{source} is not a SQLite backup (the database is SQLite)",
    "backup.not_starcal": "{source} is a SQLite file but not a StarCal database",
    "backup.target_exists": "{target} exists: choose a new file name (a backup never overwrites)",
    "backup.tool_missing": (
        "{cmd} is not installed: install the PostgreSQL client tools (e.g. apt-get install "
        "postgresql-client)"
    ),
    "body.empty": "the request body is empty: send a JSON document",
    "body.json_syntax": "not valid JSON at line {lineno} column {colno}: {problem}",
    "body.non_finite_literal": "{args} is not valid JSON: a reading must be a finite number",
    "body.not_utf8": "the body is not UTF-8 text",
    "body.too_deep": "JSON nested too deeply",
    "bursts.mixed_faces": (
        "burst {names!r} mixes face {faces} and face {faces_2}: a burst is the frames of one star on one "
        "face (give each face its own burst label)"
    ),
    "bursts.mixed_targets": (
        "burst {names!r} mixes {targets!r} and {targets_2!r}: a burst is the frames of one star"
    ),
    "catalog.csv_empty": "the CSV holds no stars",
    "catalog.csv_missing_columns": "CSV header lacks {missing}; expected columns: {csv_columns}",
    "catalog.csv_unknown_columns": "unknown CSV column(s) {unknown}; expected: {csv_columns}",
    "catalog.dec_range": "must be in [-90, 90]",
    "catalog.epoch": (
        "epoch {epoch:g} (year {year:.1f}) is outside {min_year:.0f}-{max_year:.0f}: give a TT Julian "
        "date, e.g. 2448349.0625 for J1991.25"
    ),
    "catalog.must_finite": "must be finite",
    "catalog.no_such_file": "no such file: {file}",
    "catalog.not_integer": "not an integer: {value!r}",
    "catalog.not_number": "not a number: {text_value!r}",
    "catalog.os_bsc_empty": "the file holds no OS-BSC records",
    "catalog.os_bsc_place_range": "right ascension or declination out of range",
    "catalog.os_bsc_record": (
        "not an OS-BSC record: columns {first}-{last} ({column}) hold {text!r}, not a number"
    ),
    "catalog.parallax": "parallax {parallax:g} mas is outside {low:g} ... {high:g} mas",
    "catalog.proper_motion": (
        "proper motion {pm:.0f} mas/yr is over {max_pm:.0f} mas/yr (11\"/yr): proper motions are in mas/yr"
    ),
    "catalog.ra_range": "must be in [0, 360)",
    "catalog.radial_velocity": (
        "radial velocity {rv:g} km/s is over {max_rv:,.0f} km/s in magnitude: radial velocities are in "
        "km/s"
    ),
    "catalog.star": "HIP {hip}: {problem}",
    "checker.grade": "grade must be 1 or 2, not {grade!r}",
    "checker.no_such_grade": "rule set {name!r} has no grade {grade!r}; it has grade {grades}",
    "checker.unknown_rule_set": "unknown rule set {name!r}; known: {known}",
    "choice.one_of": "Input should be {expected}",
    "client.error": "{detail}",
    "client.refused": "{problem} (HTTP {status})",
    "client.refused_text": "{detail} (HTTP {status})",
    "config.log_format": "{log_format!r}: use one of {formats}",
    "config.log_level": "{level!r}: use one of {levels}",
    "context.reduction_failed": "the reduction could not be computed from this input ({name}: {detail})",
    "datetime.date_separator": "year, month and day are separated by '-'",
    "datetime.date_time_separator": "the date and the time of day are separated by 'T' (or a space)",
    "datetime.day_character": "the day has a character that is not a digit",
    "datetime.day_range": "day out of range for the month",
    "datetime.extra_characters": "unexpected characters after the end",
    "datetime.fraction_missing": "digits expected after the decimal point of the seconds",
    "datetime.hour_character": "the hour has a character that is not a digit",
    "datetime.hour_range": "hour out of range 0–23",
    "datetime.minute_character": "the minute has a character that is not a digit",
    "datetime.minute_range": "minute out of range 0–59",
    "datetime.month_character": "the month has a character that is not a digit",
    "datetime.month_range": "month out of range 1–12",
    "datetime.offset_hour": "the UTC offset's hours are not two digits (write +08:00)",
    "datetime.offset_minute": "the UTC offset's minutes are not two digits (write +08:00)",
    "datetime.offset_minute_range": "UTC offset minutes out of range 0–59",
    "datetime.offset_range": "the UTC offset must be less than 24 hours",
    "datetime.offset_sign": "the UTC offset begins with '+' or '-' (or is 'Z')",
    "datetime.second_character": "the second has a character that is not a digit",
    "datetime.second_range": "second out of range 0–59",
    "datetime.time_separator": "hours, minutes and seconds are separated by ':'",
    "datetime.too_short": "too short (a part of the date or time is missing)",
    "datetime.year_character": "the year has a character that is not a digit",
    "datetime.year_zero": "year 0 does not exist",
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
    "db.overflow": "a number is too large to look up or store ({detail})",
    "db.unavailable": "the database is busy or unavailable; retry shortly",
    "deflection.both_components": (
        "give both components of the deflection of the vertical (ξ north, η east, arcsec) to convert "
        "geodetic coordinates to astronomical, or neither for astronomical coordinates"
    ),
    "document.finite_number": "must be a finite number (NaN and Infinity are not readings)",
    "document.miss_pair": (
        "give miss_x_{unit} and miss_y_{unit} together (the star image's offset from the boresight in the "
        "camera frame)"
    ),
    "document.miss_units": "give the miss distance in arcsec or in pixels, not both",
    "document.not_object": "the document must be a JSON object",
    "document.unknown_field": "unknown field (check the spelling; see the exchange format in the README)",
    "eop.file_name": "give the file's own name, e.g. finals2000A.data",
    "eop.no_rows": "{path} holds no Earth-orientation rows",
    "eop.no_such_file": "no such file: {path}",
    "eop.no_upload": "no EOP upload {upload_id}: `GET /api/v1/eop` lists them",
    "eop.not_finals": (
        "{path} is not an IERS finals2000A / Bulletin A file ({detail}). Download finals2000A.all, "
        "finals2000A.data or finals2000A.daily from the IERS and try again."
    ),
    "eop.not_text_file": "{file} is not a text file (UTF-8)",
    "eop.plain_file_name": (
        "give a plain file name such as finals2000A.data (letters, digits, '.', '_', '-'; no path, not "
        "starting with '.')"
    ),
    "eop_checks.bulletin_b_range": (
        "line {line_no}: {name} = {v} {unit}: it must be under {limit:g} {unit} in magnitude; the file is "
        "not used"
    ),
    "eop_checks.dut1_range": (
        "line {line_no}: UT1-UTC = {dut1} s: |UT1-UTC| is always under {max_dut1_s:g} s; the file is not "
        "used"
    ),
    "eop_checks.flag": (
        "line {line_no}: the {what} flag is {value!r}: it must be 'I' (measured) or 'P' (predicted); the "
        "file is not used"
    ),
    "eop_checks.gap": (
        "line {line_no}: {value:.0f} days between MJD {prev:.2f} and {mjd:.2f} (at most "
        "{max_gap_days:.0f}); the file is not used"
    ),
    "eop_checks.measured_after_predicted": (
        "line {line_no}: a measured {what} value follows predicted ones (from line {predicted_since}): "
        "predictions come last; the file is not used"
    ),
    "eop_checks.mjd_order": (
        "line {line_no}: MJD {mjd:.2f} does not follow {prev:.2f}: the dates must increase; the file is "
        "not used"
    ),
    "eop_checks.no_mjd": "line {line_no}: no MJD in columns 8-15; the file is not used",
    "eop_checks.no_rows": "the file holds no finals2000A rows; the file is not used",
    "eop_checks.not_a_row": (
        "line {line_no}: not a finals2000A row (MJD in columns 8-15, x 19-27, y 38-46, UT1-UTC 59-68); the "
        "file is not used"
    ),
    "eop_checks.polar_motion_range": (
        "line {line_no}: polar motion {name} = {v} arcsec: |{name}| must be under {max_pole_arcsec:g} "
        "arcsec; the file is not used"
    ),
    "eop_checks.values_after_gap": (
        "line {line_no}: values again after rows without any (from line {values_ended_at}); the file is "
        "not used"
    ),
    "equal_altitude.group_missing": (
        "some sightings name a group and this one does not: give every sighting its group label"
    ),
    "equal_altitude.group_span": (
        "the sightings of group {g!r} lie {value:.2f} days apart: one group is one session (at most "
        "{max_group_span_h:g} h); give each session its own group label"
    ),
    "equal_altitude.group_too_few_sightings": "group {g!r} has {sum} sightings: more than {value} are needed",
    "equal_altitude.group_too_few_stars": (
        "group {g!r} has {n_stars} star(s): at least {min_stars} stars are needed to solve latitude, "
        "longitude and the altitude term (the standard asks for 12 to 16)"
    ),
    "equal_altitude.needs_site": (
        "equal altitude needs an approximate site (latitude_deg, longitude_deg, height_m) to start from: a "
        "map or tablet GNSS position is enough"
    ),
    "equal_altitude.no_convergence": (
        "the equal-altitude solution did not converge from the approximate site: give site.latitude_deg / "
        "longitude_deg within a few degrees and check the targets"
    ),
    "equal_altitude.plan_altitude": "choose an altitude between 10° and 80°",
    "equal_altitude.plan_n_stars": "choose between 3 and 40 stars (the standard asks 12–16)",
    "equal_altitude.plan_window": "the window must be between 10 min and 4 h",
    "exports.no_reduction": "session {session_id} has no stored reduction yet: reduce it first",
    "faces.face_right_azimuth_off": (
        "face-right azimuth disagrees with its face-left partner by {wrap_pi:.1f}° after removing 180°: "
        "give face-right azimuths as read on the circle (about face-left + 180°)"
    ),
    "history.no_session": "no session {session_id}",
    "http.error": "HTTP {status}: {detail}",
    "http.method_not_allowed": "Method Not Allowed",
    "http.not_found": "Not Found",
    "json.control_character": "a control character (a tab or line break) inside text: write it as \\t or \\n",
    "json.expecting_colon": "':' expected after the key",
    "json.expecting_comma": "',' expected between two items",
    "json.expecting_property_name": "a key in double quotes expected",
    "json.expecting_value": (
        "a value expected (a number, text in double quotes, true, false, null, a list or an object)"
    ),
    "json.extra_data": "more text after the end of the JSON document",
    "json.invalid_escape": "an invalid backslash escape inside text",
    "json.syntax": "a syntax error",
    "json.trailing_comma": "a comma before the closing bracket",
    "json.unterminated_string": "text not closed by a double quote",
    "length.list_max": "List should have at most {max_length} items after validation, not {actual_length}",
    "length.list_min": "List should have at least {min_length} items after validation, not {actual_length}",
    "length.text_max": "String should have at most {max_length} characters",
    "length.text_min": "String should have at least {min_length} characters",
    "lifecycle.no_reduction": "the session has no stored reduction",
    "lifecycle.own_key": (
        "it was recorded through station key {prefix!r} ({name}), which you created for another account"
    ),
    "lifecycle.own_session": "this is your own session",
    "lifecycle.reduction_outdated": (
        "reduction version {version} did not use the session's current sightings (an exclusion changed "
        "since)"
    ),
    "low_elevation.below_minimum": (
        "{el_deg:g}° is below {min_elevation_deg:g}°, the minimum elevation: refraction there is uncertain "
        "by {u:.1f}\" ({uncertainty}); sight stars higher, exclude this reading, or set "
        "options.min_elevation_deg to override"
    ),
    "low_elevation.degrees": "must be a number of degrees from 0 to 90",
    "low_elevation.uncertainty_raytrace": "change for a lapse rate 1 K/km off",
    "low_elevation.uncertainty_two_term": "|ray trace - two-term| at each reading's elevation and meteo",
    "low_elevation.unknown_model": "unknown model {name!r}: use {models}",
    "miss_distance.beyond_field": (
        "{v:g}″ is beyond the field of view (±{value:g}″, camera.field_of_view_{axis}_arcsec {fov:g}″): "
        "not an image in this camera; check the offset's unit, or exclude the frame"
    ),
    "miss_distance.needs_camera": (
        "sightings[{first}] and {value} others carry a miss distance: give the instrument's camera block "
        "(camera.rotation_deg, and camera.plate_scale_arcsec_per_px for pixels)"
    ),
    "miss_distance.needs_plate_scale": (
        "a miss distance in pixels needs camera.plate_scale_arcsec_per_px (or give miss_x_arcsec)"
    ),
    "options.grade": "must be 1 or 2",
    "options.number_range": "must be a number from {lo:g} to {hi:g}",
    "options.reject_sigma": "use 0 (no rejection) or at least 2",
    "options.text": "must be a text",
    "options.unknown": "unknown option; known: {options}",
    "pairing.label_ambiguous": (
        "pair label {label!r} matches {n_mates} Polaris sightings: give the label to one Polaris sighting "
        "(or to the two that bracket the star)"
    ),
    "pairing.label_missing": "pairing 'explicit' needs a pair label on every star sighting",
    "pairing.no_pair": (
        "no Polaris–star pair: the sightings contain no {what}; the arc method needs Polaris and at least "
        "one other star read one after the other"
    ),
    "personal_equation.epoch_format": "epoch_utc {value!r} is not an ISO 8601 instant",
    "personal_equation.no_epoch": (
        "the report has no epoch_utc: give an equal-altitude report made by starcal"
    ),
    "personal_equation.no_personal_equation": (
        "the report has no personal_equation_s: reduce the base-point observations with "
        "known_longitude_deg set"
    ),
    "personal_equation.not_equal_altitude": "not an equal-altitude report (method must be 'equal_altitude')",
    "personal_equation.not_json": "{path} is not JSON: line {lineno} column {colno}: {problem}",
    "personal_equation.not_utf8": "{path} is not UTF-8 text",
    "personal_equation.post_before_pre": (
        "POST ({epoch_utc}) is older than PRE ({epoch_utc_2}): give the pre-campaign calibration first"
    ),
    "planning.height": "must be within [-500, 9000] m",
    "planning.latitude": "must be a number within [-90, 90] degrees",
    "planning.longitude": "must be a number within [-180, 360] degrees",
    "pointing.fit_or_terms": "give either fit (a fit report: its {key} are kept) or terms, not both",
    "pointing.json_syntax": "not valid JSON at line {lineno} column {colno}: {problem}",
    "pointing.lengths_differ": (
        "{n_azimuth_deg} azimuths but {n_elevation_deg} elevations: give one of each per reading"
    ),
    "pointing.model_or_id": (
        "give exactly one of model ({{term: arcsec}}) or pointing_model_id (a stored model)"
    ),
    "pointing.n_points": "must be the number of points fitted (a positive integer)",
    "pointing.not_fit_report": (
        "not a pointing-model fit report (method {value!r}): send the answer of POST /api/v1/pointing/fit"
    ),
    "pointing.not_utf8": "{path} is not UTF-8 text",
    "pointing.one_source": (
        "give exactly one of tpoint (file text), document (time-angle exchange document) or session_id; "
        "got {given}"
    ),
    "pointing.sigma": "must be a finite, non-negative number of arcseconds",
    "pointing.terms_or_fit": "give terms ({{term: arcsec}}) or fit (the report of POST /api/v1/pointing/fit)",
    "pointing.zenith": (
        "the model diverges at this elevation (tan E, sec E near the zenith): correct readings below 89.9°"
    ),
    "pointing_export.database": (
        "cannot read the database ({detail}): is STARCAL_DATABASE_URL a migrated StarCal database (starcal "
        "serve --migrate-only)?"
    ),
    "pointing_export.no_key": "set STARCAL_API_KEY to a station key to read from --server",
    "pointing_export.no_session": "no session {session_id} in the database",
    "pointing_export.server_url": "{server!r}: give the server's URL, e.g. http://starcal:8000",
    "pointing_export.session_id": "session ids start at 1",
    "pointing_export.unreachable": "server unreachable: {detail}",
    "pointing_model.clip_sigma": "clip_sigma must be positive (e.g. 3)",
    "pointing_model.correlation_limit": "correlation_limit must be between 0 and 1 (e.g. 0.95)",
    "pointing_model.fitted_and_fixed": "{key} is both fitted and fixed: list it in one place only",
    "pointing_model.fixed_value": "a fixed term needs a finite value in arcseconds",
    "pointing_model.lengths_differ": "observed and raw azimuth/elevation arrays must have one equal length",
    "pointing_model.no_such_point": "point {k} does not exist: there are {n} points (0..{value})",
    "pointing_model.no_terms": "no terms to fit; choose among {terms}",
    "pointing_model.not_excluded": "point {i} is not excluded: nothing to restore",
    "pointing_model.tf_hece": (
        "TF and HECE are the same function of elevation (ΔE ∝ cos E, opposite signs): fit one of them"
    ),
    "pointing_model.too_few_points": (
        "{size} points give {value} equations: too few for {m} terms; need at least one more equation than "
        "terms (restore points or fit fewer terms)"
    ),
    "pointing_model.unknown_term": "unknown term {t!r}; StarCal fits {terms}",
    "pointing_model.unknown_term_name": "unknown term {name!r}; StarCal fits {terms}",
    "pointing_models.arc_only": (
        "a stored pointing model is applied in arc-length reductions; this session's method is {method!r}"
    ),
    "pointing_models.arc_only_document": (
        "a stored pointing model is applied in arc-length reductions; this document's method is {value!r}"
    ),
    "pointing_models.id": (
        "give the id of a stored pointing model (a positive integer; GET "
        "/api/v1/instruments/{{id}}/pointing-models lists them)"
    ),
    "pointing_models.id_or_model": (
        "give pointing_model_id (a stored model) or pointing_model ({{term: arcsec}}), not both"
    ),
    "pointing_models.not_found": "no pointing model with id {ident}",
    "pointing_models.other_instrument": (
        "pointing model {ident} ({name!r}) belongs to instrument {instrument_id}, not to this session's "
        "instrument {instrument_id_2}: use a model fitted for this instrument"
    ),
    "pointing_session.error_without_value": "{term} has an error but no value in the model's terms",
    "pointing_session.errors_object": "give the errors as {{term: sigma_arcsec or null}}",
    "pointing_session.model_object": (
        "give the model as {{term: value_arcsec}}, e.g. {{\"IA\": 1209.2, \"IE\": -12.5}}"
    ),
    "pointing_session.sigma": "must be a finite, non-negative number of arcseconds (or null)",
    "pointing_session.time_angle_only": (
        "a pointing model is fitted to a time-angle session (exact UTC and a surveyed site); this "
        "document's method is {method!r}"
    ),
    "pointing_session.too_large": "{value:g}″ is over 3°: not a pointing-model term (values are arcseconds)",
    "pointing_session.value": "must be a finite number of arcseconds",
    "push.attempts": "give at least 1 attempt",
    "push.batch": "give 1..{max_batch} sightings per request",
    "push.created_empty": (
        "session {session_id} was created and holds none of them: fix the file, then push it with "
        "--session {session_id}"
    ),
    "push.no_key": (
        "set {env_key} to the station key (a supervisor creates it: POST /api/v1/api-keys; it is shown "
        "once)"
    ),
    "push.not_json": "{path} is neither UTF-8 JSON nor a spool file",
    "push.server_url": "{url!r}: give the server's URL, e.g. http://starcal:8000",
    "push.session_needed": "give --session ID (the session to store into) or --create-session",
    "push.spool_session": (
        "a spool keeps each sighting's session: leave out --session, --create-session and --spool when "
        "FILE is a spool"
    ),
    "range.ge": "Input should be greater than or equal to {ge}",
    "range.gt": "Input should be greater than {gt}",
    "range.le": "Input should be less than or equal to {le}",
    "range.lt": "Input should be less than {lt}",
    "record.not_found": "no {what} with id {id}",
    "reduce.option_syntax": (
        "{item!r}: give KEY=VALUE with KEY an option name such as mode or fit_pointing_terms"
    ),
    "reductions.all_excluded": "every sighting is excluded: nothing to reduce",
    "reductions.unknown_method": "unknown method {method!r}",
    "reductions.utc_required": "required by this method: give the instant in UTC",
    "registers.blank_name": "give the {what} a name that is not only white space",
    "registers.campaign_dates": "the campaign ends before it starts",
    "registers.campaign_exists": "a campaign named {name!r} exists",
    "registers.catalog_exists": (
        "a catalog named {other!r} exists (names are compared after Unicode NFKC normalisation)"
    ),
    "registers.deflection_both": (
        "give both components of the deflection of the vertical (deflection_xi_arcsec and "
        "deflection_eta_arcsec) for geodetic coordinates, or neither for astronomical ones"
    ),
    "registers.name_exists": (
        "a {what} named {other!r} exists (names are compared after Unicode NFKC normalisation)"
    ),
    "registers.no_site": "no site with id {site_id}",
    "registers.null_required": (
        "{field} cannot be cleared: send a value, or leave the field out to keep it unchanged"
    ),
    "registers.serial_exists": "an instrument with serial {serial!r} exists",
    "registers.site_in_use": (
        "site {name!r} is used by {sessions} session(s) and {base_points} base point(s): it cannot be "
        "deleted while they refer to it; keep it, or first give those records another site"
    ),
    "registers.base_point_in_use": (
        "base point {name!r} is used by {sessions} session(s) and {campaigns} campaign(s): it cannot be "
        "deleted while they refer to it; keep it, or first give those records another base point"
    ),
    "registers.instrument_in_use": (
        "instrument {name!r} is used by {sessions} session(s), {campaigns} campaign(s) and "
        "{pointing_models} pointing model(s): it cannot be deleted while they refer to it; keep it (its "
        "history is kept with it)"
    ),
    "registers.campaign_in_use": (
        "campaign {name!r} has {sessions} session(s): it cannot be deleted while they belong to it; keep it, "
        "or first take those sessions out of it"
    ),
    "registers.catalog_in_use": (
        "catalog {name!r} is used by {sessions} session(s) with {reductions} reduction(s): it cannot be "
        "deleted, their reductions need its stars; keep it"
    ),
    "registers.catalog_builtin": (
        "catalog {name!r} is the built-in Hipparcos-2 catalog: it cannot be deleted; to stop new sessions "
        "using it, make another catalog the default"
    ),
    "registers.catalog_default": (
        "catalog {name!r} is the default new sessions get: make another catalog the default first, then "
        "delete this one"
    ),
    "registers.catalog_default_off": (
        "catalog {name!r} is the default: to change that, make another catalog the default (is_default: true "
        "on that one)"
    ),
    "request.duplicate_key": "the key {key!r} is given twice in one JSON object: send each field once",
    "request.finite_number": "must be a finite number (NaN and Infinity are not accepted)",
    "request.invalid": "invalid value (validation error {type}): {detail}",
    "request.invalid_request": "invalid request",
    "request.json_invalid": "not valid JSON: {problem}",
    "request.long_integer": (
        "a number has more than {max_int_digits} digits: send readings as ordinary numbers"
    ),
    "request.required": "required",
    "request.timezone": "give the time zone: UTC instants end in 'Z' or '+00:00'",
    "request.too_large": "the body is larger than {max_bytes} bytes: send fewer sightings per request",
    "request.unknown_field": "unknown field (check the spelling)",
    "review.already": "sighting {sighting_id} is already {state_now}",
    "review.comment_required": "write a comment: why the session is approved or returned",
    "review.reason_required": "give the reason for excluding or restoring this reading",
    "scopes.ingest_only": (
        "this station key has the ingest scope: it may read plans and catalogs and record sightings in its "
        "own sessions only (ask a supervisor for a key with another scope)"
    ),
    "scopes.read_only": "this station key has the read scope: it may only read",
    "serve.listen": "cannot listen on {host}:{port}: {detail}",
    "serve.migrate_flags": "--migrate-only and --no-migrate contradict each other",
    "serve.port_in_use": (
        "port {port} on {host} is already in use (another starcal serve?): stop that program or choose "
        "another --port"
    ),
    "server.internal": "internal server error: the server logged it with this request_id; please report it",
    "sessions.approval_needs_reduction": (
        "approval needs a stored reduction of the current sightings: {why}. The observer withdraws the "
        "submission, reduces (POST .../reduce) and submits again, or a supervisor returns it"
    ),
    "sessions.approved_immutable": (
        "the session is approved and cannot change; record corrections in a new session or a new reduction "
        "version of an unapproved one"
    ),
    "sessions.batch_too_large": "at most {max_batch} sightings per request",
    "sessions.comment_supervisor": "only supervisors write review comments",
    "sessions.create_own_only": "observers and ingest station keys create sessions for themselves only",
    "sessions.decide_supervisor": "only supervisors approve or return sessions",
    "sessions.empty_list": "the list of sightings is empty",
    "sessions.exclusion_reason": "give the reason for excluding this reading",
    "sessions.four_eyes": "four eyes: you may not approve this session: {conflicts}; {advice}",
    "sessions.four_eyes_other": "another supervisor must approve it",
    "sessions.four_eyes_override": "give override_reason to override (audited)",
    "sessions.frozen": (
        "the session is submitted for review and frozen: withdraw the submission first (PATCH status "
        "\"draft\"; a supervisor may return it instead), change it, then submit again"
    ),
    "sessions.no_reduction_version": "session {session_id} has no reduction version {version}",
    "sessions.no_sighting": "session {id} has no sighting {sighting_id}",
    "sessions.no_sightings": "the session has no sightings yet",
    "sessions.nothing_to_submit": "the session has no sightings to submit",
    "sessions.override_reason": (
        "override_reason is for an admin approving a session the four-eyes rule would refuse; leave it out"
    ),
    "sessions.own_only": "observers and ingest station keys may change their own sessions only",
    "sessions.sighting_body": "send one sighting (a JSON object) or a JSON list of sightings",
    "sessions.sighting_not_object": "a sighting must be a JSON object",
    "sessions.submit_owner": "only the observer (or a supervisor) submits or withdraws a session",
    "sessions.transition": "a {status} session cannot become {new_status}",
    "star.unknown": (
        "unknown star {name!r}. Use a HIP number (e.g. 'HIP 11767'), a proper name, a Bayer designation "
        "('alpha UMi', 'α UMi') or a Chinese name ('勾陈一')."
    ),
    "star.unknown_suggest": (
        "unknown star {name!r}. Did you mean: {suggestions}? Use a HIP number (e.g. 'HIP 11767'), a proper "
        "name, a Bayer designation ('alpha UMi', 'α UMi') or a Chinese name ('勾陈一')."
    ),
    "stars.no_targets": "no targets given",
    "stars.not_in_catalog": "HIP {hip} ({name!r}) is not in catalog {name_2!r}",
    "text.nul": "text must not contain NUL characters",
    "text.pattern": "String should match pattern '{pattern}'",
    "text.surrogate": "text must be valid Unicode (a lone surrogate was sent)",
    "time_angle.approximate_site": (
        "the site is marked approximate: the time-angle method needs surveyed coordinates (an error of "
        "0.5° is 1800\" in the residuals); give them with approximate=false, or use the arc-length method"
    ),
    "time_angle.needs_site": (
        "the time-angle method needs the station's surveyed coordinates: give site.latitude_deg, "
        "site.longitude_deg and site.height_m (or use the arc-length method, which needs no site)"
    ),
    "tpoint_export.no_face_left": (
        "every reading is face right: TPOINT alt-az records are face left; export a session with face-left "
        "readings"
    ),
    "tpoint_file.convention": "unknown azimuth convention {azimuth_convention!r}; use one of {conventions}",
    "tpoint_file.convention_name": "unknown azimuth convention {convention!r}; use one of {conventions}",
    "tpoint_file.date": "date {date} is not a calendar date (year month day)",
    "tpoint_file.dms": "minutes and seconds must be 0 ≤ m, s < 60 in d m s angles: {body!r}",
    "tpoint_file.empty": (
        "empty file: a TPOINT file starts with a caption line, then ': ALTAZ', the run-parameters line and "
        "one record per star"
    ),
    "tpoint_file.found_numbers": "{n} numbers",
    "tpoint_file.found_text": "a non-number",
    "tpoint_file.height": "height {h:g} m is out of range (-500..9000)",
    "tpoint_file.humidity": "relative humidity {rh:g} must be a fraction 0..1",
    "tpoint_file.latitude": "latitude {latitude} is not a latitude (±d m s, |φ| ≤ 90°)",
    "tpoint_file.more_lines": "{n_rest} more unreadable lines, not listed: is this a TPOINT ALTAZ file?",
    "tpoint_file.no_altaz": (
        "no ': ALTAZ' option: TPOINT reads such a file as equatorial (HA/Dec), which StarCal does not fit; "
        "add ': ALTAZ' after the caption if the records are azimuth/elevation"
    ),
    "tpoint_file.no_parameters": (
        "no run-parameters line (latitude d m s, date y m d, temperature, pressure, height, humidity) and "
        "no records"
    ),
    "tpoint_file.no_records": "no observation records after the run parameters",
    "tpoint_file.observed_azimuth": "observed azimuth {value:g}° is out of range (-360..720)",
    "tpoint_file.observed_elevation": "observed elevation {value:g}° is not an elevation (-90..90)",
    "tpoint_file.option_late": (
        "option {body!r} after the run-parameters line: options go between the caption and the run "
        "parameters"
    ),
    "tpoint_file.parameters_count": (
        "run-parameters line has {n_vals} numbers; at most 12 (latitude d m s, date y m d, T, P, height, "
        "RH, wavelength, lapse rate)"
    ),
    "tpoint_file.parameters_expected": (
        "run-parameters line expected: latitude (±d m s), UTC date (y m d), then temperature °C, pressure "
        "hPa, height m, relative humidity 0..1; found {text!r}"
    ),
    "tpoint_file.pressure": "pressure {p:g} hPa is out of range (0..1200)",
    "tpoint_file.raw_azimuth": "raw azimuth {value:g}° is out of range (-360..720)",
    "tpoint_file.raw_elevation": "raw elevation {value:g}° is not an elevation (-90..90)",
    "tpoint_file.record_numbers": (
        "expected 4 numbers (observed azimuth, observed elevation, raw azimuth, raw elevation, degrees; or "
        "12 as d m s), optionally followed by the sidereal time (h m); found {found}: {body!r}"
    ),
    "tpoint_file.record_values": "{problems}",
    "tpoint_file.run_parameters": "run parameters: {problem}",
    "tpoint_file.temperature": "temperature {t:g} °C is out of range (-80..60)",
    "tpoint_file.wavelength": "wavelength {wl:g} µm is out of range",
    "type.bool": "must be true or false",
    "type.bool_text": "Input should be a valid boolean, unable to interpret input",
    "type.date": "Input should be a valid date in the format YYYY-MM-DD (e.g. 2024-03-01): {reason}",
    "type.date_format": "Input should be a valid date in the format YYYY-MM-DD, e.g. 2024-03-01",
    "type.date_only": "give a date without a time of day, e.g. 2024-03-01",
    "type.datetime": "Input should be a valid datetime in ISO 8601 (e.g. 2024-03-01T21:15:30Z): {reason}",
    "type.datetime_format": "Input should be a valid datetime in ISO 8601, e.g. 2024-03-01T21:15:30Z",
    "type.datetime_type": "Input should be a valid datetime",
    "type.integer": "must be a whole number (not text, true or false)",
    "type.integer_fraction": "Input should be a valid integer, got a number with a fractional part",
    "type.integer_text": "Input should be a valid integer, unable to parse string as an integer",
    "type.iso_text": (
        "must be ISO 8601 text such as 2024-03-01T21:15:30Z (or 2024-03-01 for a date), not a number"
    ),
    "type.list": "must be a JSON list",
    "type.number": "must be a number (not text, true or false)",
    "type.number_text": "Input should be a valid number, unable to parse string as a number",
    "type.object": "must be a JSON object",
    "type.text": "must be text (in double quotes)",
    "type.timezone": "Input should have timezone info",
    "type.year_range": "the year {year} is outside {min_year}..{max_year}: check the date",
    "user.exists": "user {username!r} exists: use `starcal user passwd`",
    "user.no_such_user": "no user {username!r}: see `starcal user list`",
    "user.passwords_differ": "the two passwords differ",
}
