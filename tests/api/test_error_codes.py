"""Stable codes on every server message (issue 13, "Language").

The catalog (starcal.messages) is the one source: every raise site names a code of it (checked
on the source here, and on every error answer the suite receives by tests/api/conftest.py),
the frontend catalog (frontend/servermessages.js) has a 简体中文 template of every code with the
same params (the English is the answer's own ``message``: messages.py is its one copy), its
renderer formats every template exactly as the server does, and docs/api.md lists the codes.
"""

from __future__ import annotations

import ast
import json
import os
import re
import shutil
import string
import subprocess
import sys
from pathlib import Path

import pytest
from starcal.messages import MESSAGES, fields_of, render

REPO = Path(__file__).resolve().parents[2]
PACKAGE = REPO / "backend" / "starcal"
FRONTEND_CATALOG = REPO / "frontend" / "servermessages.js"
SPEC = re.compile(r"^(|!r|:g|:,?\.\d+f)$")

#: constructors that take a message code: name → index of the code argument
CODED = {"InputError.of": 0, "Problem.of": 0, "ApiError.of": 1, "conflict": 0, "forbidden": 0,
         "unauthorized": 0, "_refuse": 1, "message_of": 0, "pydantic_error": 0}
#: code arguments that are not literals, each reviewed: (file, source of the argument)
DYNAMIC_CODES = {
    ("api/strict_json.py", "problem"),      # credentials_problem(): a literal code
    ("api/deps.py", "why"),                 # scopes.refusal(): a literal code
    ("api/body.py", "found[1]"),            # schemas.text_problem(): a literal code
    ("services/registers.py", "bad[1]"),    # the same
    ("services/registers.py", "_ONE_COMPONENT"),
    ("services/registers.py", "code"),      # _DELETABLE: literal codes
    ("services/sessions.py", "FROZEN_MESSAGE"),
    ("api/errors.py", "str(ctx.get('code'))"),  # the storable check's code, from text_problem()
    ("astro/catalog.py", "msg['code']"),    # catalog_checks.astrometry_problems(): message_of()
    ("db/eop_store.py", "p.code"),          # a caught problem, re-raised with another path
    ("reductions/pointing_model.py", "why"),  # IDENTICAL: literal codes
    ("reductions/tpoint_file.py", "code"),  # literal codes in the loop over the record's values
    ("services/errors.py", "code"),         # conflict/forbidden pass their code on
    ("api/errors.py", "code"),              # unauthorized passes its code on
    ("astro/eop_checks.py", "code"),        # _refuse passes its code on
    ("errors.py", "code"),                  # InputError.of, Problem.of
    ("messages.py", "code"),                # pydantic_error
    ("exchange.py", "codes[kind]"),         # REQUEST_CODES / DOCUMENT_CODES: literal codes
    ("exchange.py", "code"),                # PYDANTIC_CODES: literal codes
    ("exchange.py", "with_reason"),         # DATE_PARSING: literal codes
    ("exchange.py", "without"),             # the same
    ("datetext.py", "code"),                # REASON_CODES: literal codes
    ("jsontext.py", "code"),                # SYNTAX_CODES: literal codes
}
#: where a Problem is built from parts rather than from a code (the pydantic and HTTP adapters)
RAW_PROBLEMS = {"exchange.py", "api/errors.py", "messages.py"}


def _input_errors() -> set[str]:
    """InputError and every class of the package derived from it (by name)."""
    bases: dict[str, set[str]] = {}
    for path in PACKAGE.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ClassDef):
                bases[node.name] = {ast.unparse(b).split(".")[-1] for b in node.bases}
    found = {"InputError"}
    while True:
        more = {name for name, b in bases.items() if b & found} - found
        if not more:
            return found
        found |= more


def _callee(node: ast.Call) -> str | None:
    f = node.func
    if isinstance(f, ast.Name):
        return f.id
    if isinstance(f, ast.Attribute) and isinstance(f.value, ast.Name):
        return f"{f.value.id}.{f.attr}"
    return None


def _sites():
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(PACKAGE).as_posix()
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.Call):
                yield rel, node, _callee(node)


def test_every_template_is_a_format_string_with_supported_fields():
    assert len(MESSAGES) > 250
    for code, template in MESSAGES.items():
        assert re.fullmatch(r"[a-z_]+\.[a-z0-9_]+", code), code
        for name, spec in fields_of(template).items():
            assert name.isidentifier(), (code, name)
            assert SPEC.match(spec), f"{code}: {{{name}{spec}}} is not one servermessages.js renders"
        list(string.Formatter().parse(template))


def test_every_raise_site_names_a_code_of_the_catalog():
    """No InputError, ApiError, Problem, conflict … is built from a bare English message, and
    every literal code exists; the few non-literal codes are the reviewed DYNAMIC_CODES."""
    coded, dynamic, bare = 0, set(), []
    errors = _input_errors() - {"UnknownStarError"}  # that one takes a name and suggestions
    assert {"ApiError", "LastAdminError"} <= errors
    for rel, node, callee in _sites():
        if callee is not None and callee.endswith(".of") and callee.split(".")[0] in errors:
            callee = "ApiError.of" if callee == "ApiError.of" else "InputError.of"
        if callee in CODED:
            i = CODED[callee]
            if len(node.args) <= i:
                if callee == "unauthorized":  # its default code
                    coded += 1
                    continue
                bare.append(f"{rel}:{node.lineno} {callee} without a code")
                continue
            arg = node.args[i]
            if isinstance(arg, ast.IfExp) and all(isinstance(a, ast.Constant)
                                                  for a in (arg.body, arg.orelse)):
                both = {arg.body.value, arg.orelse.value}  # type: ignore[attr-defined]
                assert both <= set(MESSAGES), f"{rel}:{node.lineno}"
                coded += 1
            elif isinstance(arg, ast.Constant) and isinstance(arg.value, str):
                assert arg.value in MESSAGES, f"{rel}:{node.lineno}: unknown code {arg.value!r}"
                coded += 1
            elif isinstance(arg, ast.JoinedStr):
                bare.append(f"{rel}:{node.lineno} a code built by an f-string")
            else:
                dynamic.add((rel, ast.unparse(arg).replace('"', "'")))
                coded += 1
        elif callee in errors:
            i = 1 if callee == "ApiError" else 0
            arg = node.args[i] if len(node.args) > i else None
            if isinstance(arg, ast.Constant | ast.JoinedStr | ast.BinOp):
                bare.append(f"{rel}:{node.lineno} {callee}({ast.unparse(arg)[:60]})")
        elif callee == "Problem" and rel not in RAW_PROBLEMS:
            bare.append(f"{rel}:{node.lineno} Problem(...) outside the adapters: use Problem.of(code, ...)")
    assert not bare, "\n".join(bare)
    assert dynamic <= DYNAMIC_CODES, f"new non-literal codes, review them: {sorted(dynamic - DYNAMIC_CODES)}"
    print(f"{coded} coded constructions")
    assert coded > 250


def test_validators_refuse_with_a_code():
    """A pydantic validator (decorated, or given to Before/AfterValidator) raises
    messages.pydantic_error(code), never a bare ValueError."""
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        wrapped = {ast.unparse(n.args[0]) for n in ast.walk(tree) if isinstance(n, ast.Call) and n.args
                   and ast.unparse(n.func).endswith(("BeforeValidator", "AfterValidator", "WrapValidator"))}
        for node in ast.walk(tree):
            if isinstance(node, ast.FunctionDef) and (node.name in wrapped or any(
                    "validator" in ast.unparse(d) for d in node.decorator_list)):
                for inner in ast.walk(node):
                    if isinstance(inner, ast.Raise) and "ValueError" in ast.unparse(inner.exc or node):
                        found.append(f"{path.relative_to(PACKAGE)}:{inner.lineno}")
    assert not found, found


def _node() -> str:
    node = shutil.which("node")
    if node is None:
        pytest.fail("node not found: the frontend catalog is checked with node (20+)")
    return node


def _js(script: str, data: object) -> object:
    """Run ``script`` (an ES module body with ``m`` = servermessages.js and ``input``) in node."""
    prelude = (f"const m = await import({json.dumps(FRONTEND_CATALOG.as_uri())});\n"
               "const input = JSON.parse(require('fs').readFileSync(0, 'utf8'));\n")
    head = "import { createRequire } from 'module'; const require = createRequire(import.meta.url);\n"
    proc = subprocess.run([_node(), "--input-type=module", "-e", head + prelude + script],
                          input=json.dumps(data), capture_output=True, text=True, timeout=60, check=False)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


def test_frontend_catalog_has_every_code_in_chinese_with_the_same_params():
    tables = _js("console.log(JSON.stringify(m.SERVER_MESSAGES));", None)
    assert isinstance(tables, dict)
    assert set(tables) == {"zh-CN"}, "the English templates live in backend/starcal/messages.py only"
    zh = tables["zh-CN"]
    assert set(zh) == set(MESSAGES), (sorted(set(MESSAGES) - set(zh)), sorted(set(zh) - set(MESSAGES)))
    for code, template in zh.items():
        assert set(fields_of(template)) == set(fields_of(MESSAGES[code])), code
        for spec in fields_of(template).values():
            assert SPEC.match(spec), (code, spec)
        assert re.search(r"[\u4e00-\u9fff]", template) or not re.search(r"[a-z]{4,}", template.replace(
            "{", " ").split("}")[-1]), f"{code}: no Chinese in {template!r}"


def _sample(code: str) -> dict:
    """Params for ``code``: numbers where the template formats numbers, text (with a quote) else."""
    out: dict = {}
    for k, (name, spec) in enumerate(fields_of(MESSAGES[code]).items()):
        if spec.startswith(":"):
            out[name] = [1234.5678, -0.000123, 12.0, 7e6][k % 4]
        elif spec == "!r":
            out[name] = ["Vega's", "α UMi", 'say "x"'][k % 3]
        else:
            out[name] = [3, "site", 0.25, None, True][k % 5]
    return out


def test_frontend_renderer_formats_every_template_exactly_as_the_server():
    """The JS renderer given the server's English templates gives the server's English text for
    every code (repr quotes, :g, :.Nf, :,.Nf, nested and listed messages): the same renderer
    fills the zh-CN templates."""
    cases = [{"code": c, "params": _sample(c)} for c in sorted(MESSAGES)]
    nested = {"code": "catalog.star", "params": {"hip": 11767, "problem": {
        "code": "catalog.parallax", "params": {"parallax": 2000.5, "low": 0, "high": 1000}}}}
    listed = {"code": "tpoint_file.record_values", "params": {"problems": [
        {"code": "tpoint_file.raw_azimuth", "params": {"value": 999.5}},
        {"code": "tpoint_file.observed_elevation", "params": {"value": -91}}]}}
    from starcal.datetext import REASON_CODES

    reasons = [{"code": outer, "params": {"reason": {"code": code, "params": {}}}}
               for outer in ("type.date", "type.datetime") for code in sorted(set(REASON_CODES.values()))]
    cases += [nested, listed, *reasons]
    got = _js("m.SERVER_MESSAGES.en = input.en;"
              "console.log(JSON.stringify(input.cases.map((c) => m.render(c.code, c.params, 'en'))));",
              {"en": MESSAGES, "cases": cases})
    assert isinstance(got, list)
    for case, text in zip(cases, got, strict=True):
        assert text == render(case["code"], case["params"]), case


def test_chinese_rendering_fills_the_params_and_translates_record_kinds():
    got = _js("console.log(JSON.stringify([m.serverText(input[0], 'zh-CN'), m.serverText(input[1], 'zh-CN'),"
              " m.serverText(input[2], 'zh-CN'), m.serverText(input[2], 'en')]));",
              [{"code": "range.le", "params": {"le": 90},
                "message": "Input should be less than or equal to 90"},
               {"code": "record.not_found", "params": {"what": "base point", "id": 12},
                "message": "no base point with id 12"},
               {"code": "a.code_of_a_newer_server", "params": {}, "message": "something new"}])
    assert got == ["应小于或等于 90", "不存在编号为 12 的基准点", "（服务器原文）something new",
                   "something new"]


def test_docs_list_every_code():
    proc = subprocess.run([sys.executable, str(REPO / "scripts" / "error_codes.py"), "--check"], cwd=REPO,
                          capture_output=True, text=True, check=False,
                          env={**os.environ, "PYTHONPATH": str(REPO / "backend")})
    assert proc.returncode == 0, "docs/api.md's Error codes differ: run scripts/error_codes.py " + proc.stderr


# --- the answers themselves ------------------------------------------------------------------

def _only(answer, status: int) -> dict:
    assert answer.status_code == status, answer.text
    detail = answer.json()["detail"]
    assert len(detail) == 1, detail
    return detail[0]


def test_validation_answers_carry_pydantic_context_as_params(api):
    h = api.h("observer")
    bad = _only(api.client.post("/api/v1/sites", headers=api.h("supervisor"), json={
        "name": "A", "latitude_deg": 91.0, "longitude_deg": 0.0, "height_m": 0.0}), 422)
    assert (bad["field"], bad["code"], bad["params"]) == ("latitude_deg", "range.le", {"le": 90})
    unknown = _only(api.client.post("/api/v1/sites", headers=api.h("supervisor"), json={
        "name": "A", "latitude_deg": 1.0, "longitude_deg": 0.0, "height_m": 0.0, "colour": "red"}), 422)
    assert (unknown["field"], unknown["code"]) == ("colour", "request.unknown_field")
    nul = api.client.post("/api/v1/sites", headers=api.h("supervisor"), json={
        "name": "A\u0000", "latitude_deg": 1.0, "longitude_deg": 0.0, "height_m": 0.0})
    assert [(d["field"], d["code"]) for d in nul.json()["detail"]] == [("name", "text.nul")]
    for started_at, code, params in ((1700000000, "type.iso_text", {}),
                                     ("1800-01-01T00:00:00Z", "type.year_range",
                                      {"year": 1800, "min_year": 1900, "max_year": 2100})):
        answer = api.client.post("/api/v1/sessions", headers=h, json={"method": "arc_length",
                                                                      "started_at": started_at})
        assert [(d["field"], d["code"], d["params"]) for d in answer.json()["detail"]] == [
            ("started_at", code, params)], answer.text
    route = api.client.get("/api/v1/no-such-thing", headers=h)
    assert route.status_code == 404 and route.json()["detail"][0]["code"] == "http.not_found"


def test_refusals_of_the_web_layer_carry_codes(api):
    none = _only(api.client.get("/api/v1/sessions"), 401)
    assert none["code"] == "auth.sign_in"
    missing = _only(api.client.get("/api/v1/sites/987654", headers=api.h("observer")), 404)
    assert (missing["code"], missing["params"]) == ("record.not_found", {"what": "site", "id": 987654})
    assert missing["message"] == "no site with id 987654"


# --- no foreign text inside the Chinese sentences (issue 13, "Language") ---------------------

#: realistic values of the params that carry text from outside StarCal's templates (exception
#: text, pydantic's words, a tool's stderr, the OS): what today's raise sites pass
FOREIGN_SAMPLES: dict[str, object] = {
    "detail": "could not convert string to float: 'abc'",
    "exc": "could not convert string to float: 'abc'",
    "error": "input is too short",
    "msg": "Expecting ',' delimiter",
    "reason": {"code": "datetime.month_range", "params": {}},
    "strerror": "Cannot assign requested address",
    "strip": "pg_dump: error: connection to server failed",
    "message": "no site with id 3",
    "expected": ["arc_length", "time_angle", "equal_altitude"],
    "problem": {"code": "json.expecting_comma", "params": {}},
    "type": "union_tag_invalid",
}
#: English words of StarCal's own that some params carry (record kinds, statuses, roles …): the
#: renderer gives them in zh-CN (SERVER_TERMS)
TERM_SAMPLES = {
    ("pairing.no_pair", "what"): "star (other than Polaris)", ("eop_checks.flag", "what"): "polar-motion",
    ("eop_checks.measured_after_predicted", "what"): "UT1-UTC",
    ("record.not_found", "what"): "base point", ("registers.name_exists", "what"): "pointing model",
    ("sessions.transition", "status"): "submitted", ("sessions.transition", "new_status"): "approved",
    ("auth.role_needed", "role"): "supervisor", ("auth.role_needed", "role_2"): "observer",
    ("review.already", "state_now"): "excluded",
}
#: param names whose values are text from outside StarCal wherever they occur
FOREIGN_PARAMS = {"detail", "exc", "error", "msg", "strerror", "strip", "message"}
#: params that carry a nested message (its code is translated, never prose)
NESTED_PARAMS = ("problem", "reason")
#: params shown as sent (a regular expression, a pydantic error type: fallback only), not prose
VERBATIM = {("text.pattern", "pattern"), ("request.invalid", "type"), ("context.reduction_failed", "name")}
#: a quoted technical detail after a full Chinese sentence: the one place foreign text may show
QUOTED_DETAIL = re.compile(r"技术细节：「[^」]*」$")
ASCII_WORD = re.compile(r"[A-Za-z]{3,}")
#: technical names a param may carry in any language (time scales, formats, units, star ids)
TECHNICAL_WORDS = {"UTC", "JSON", "CSV", "IERS", "EOP", "HIP", "arcsec", "Polaris"}


def _zh_cases() -> list[dict]:
    """Every code with realistic params: foreign-text params as the raise sites fill them, the
    others with values that carry no letters (a name, a path or a number the user gave)."""
    cases = []
    for code, template in sorted(MESSAGES.items()):
        params: dict = {}
        for name, spec in fields_of(template).items():
            if (code, name) in VERBATIM:
                params[name] = "«0-9»"
            elif (code, name) in TERM_SAMPLES:
                params[name] = TERM_SAMPLES[(code, name)]
            elif name in FOREIGN_SAMPLES and (name in FOREIGN_PARAMS or name in ("expected", *NESTED_PARAMS)):
                params[name] = FOREIGN_SAMPLES[name]
            elif spec.startswith(":"):
                params[name] = 12.5
            else:
                params[name] = "«值»"
        cases.append({"code": code, "params": params})
    return cases


def _literal_words(template: str) -> set[str]:
    """The ASCII words the template itself writes (technical names: JSON, UTC, field paths)."""
    literal = "".join(text for text, *_ in string.Formatter().parse(template.replace("{{", "(").replace(
        "}}", ")")))
    return set(ASCII_WORD.findall(literal))


def _foreign_words(zh_templates: dict, cases: list[dict], rendered: list[str]) -> dict[str, list[str]]:
    found = {}
    for case, text in zip(cases, rendered, strict=True):
        code = case["code"]
        own = _literal_words(zh_templates[code]) | TECHNICAL_WORDS
        for nested in (case["params"].get(name) for name in NESTED_PARAMS):
            if isinstance(nested, dict):
                own |= _literal_words(zh_templates[nested["code"]])
        words = [w for w in ASCII_WORD.findall(QUOTED_DETAIL.sub("", text)) if w not in own]
        if words:
            found[code] = words
    return found


def test_chinese_sentences_carry_no_foreign_text():
    """Rendered in zh-CN with realistic params, no code shows an English word that is not its
    template's own technical name: exception text, pydantic's words and other tools' output
    appear only as a quoted technical detail (技术细节：「…」) after a full Chinese sentence,
    and allowed values are listed in the words of frontend/enums.js."""
    cases = _zh_cases()
    zh, rendered = _js("console.log(JSON.stringify([m.SERVER_MESSAGES['zh-CN'],"
                       " input.map((c) => m.render(c.code, c.params, 'zh-CN'))]));", cases)
    assert not _foreign_words(zh, cases, rendered)
    by_code = dict(zip([c["code"] for c in cases], rendered, strict=True))
    assert by_code["choice.one_of"] == "取值应为角距法、时角法或等高法"
    assert by_code["body.json_syntax"] == "不是有效的 JSON：第 «值» 行第 «值» 列，两项之间应为 ','"
    assert by_code["eop.not_finals"].endswith("技术细节：「could not convert string to float: 'abc'」")
    assert by_code["type.datetime"] == (
        "应为 ISO 8601 格式的有效日期时间（例如 2024-03-01T21:15:30Z）：月份应在 1–12 之间")
    # every param that can carry foreign text is either quoted as a detail or structured
    for code, template in zh.items():
        for name in set(fields_of(template)) & FOREIGN_PARAMS:
            assert f"「{{{name}}}」" in template or name == "detail" and "「{name}: {detail}」" in template, (
                code, template)


def test_every_date_reason_reads_in_chinese_inside_its_sentence():
    """Each datetime.* reason nested in type.date and type.datetime renders a Chinese sentence
    with no English word (the reason is a code, never speedate's text)."""
    from starcal.datetext import REASON_CODES

    cases = [{"code": outer, "params": {"reason": {"code": code, "params": {}}}}
             for outer in ("type.date", "type.datetime") for code in sorted(set(REASON_CODES.values()))]
    zh, rendered = _js("console.log(JSON.stringify([m.SERVER_MESSAGES['zh-CN'],"
                       " input.map((c) => m.render(c.code, c.params, 'zh-CN'))]));", cases)
    assert len(rendered) == 2 * len(set(REASON_CODES.values())) > 40
    assert not _foreign_words(zh, cases, rendered)
    for case, text in zip(cases, rendered, strict=True):
        reason = zh[case["params"]["reason"]["code"]]
        assert text.endswith(f"：{reason}") and re.search(r"[\u4e00-\u9fff]", reason), text


def test_the_foreign_text_check_fails_on_prose_params():
    """The check is real: the templates as they were (issue 13) fail it."""
    before = {"choice.one_of": "取值应为 {expected}", "catalog.os_bsc_record": "不是 OS-BSC 记录：{exc}",
              "request.invalid": "输入无效：{error}",
              "type.date": "应为 YYYY-MM-DD 格式的有效日期（{error}）",
              "type.datetime": "应为有效的日期时间：{reason}"}
    prose = "'arc_length', 'time_angle' or 'equal_altitude'"  # pydantic's ctx["expected"]
    cases = [{"code": "choice.one_of", "params": {"expected": prose}},
             {"code": "catalog.os_bsc_record", "params": {"exc": FOREIGN_SAMPLES["exc"]}},
             {"code": "request.invalid", "params": {"error": "Input should be a valid dictionary"}},
             {"code": "type.date", "params": {"error": "input is too short"}},
             {"code": "type.datetime", "params": {"reason": "month value is outside expected range of 1-12"}}]
    rendered = _js("m.SERVER_MESSAGES['zh-CN'] = {...m.SERVER_MESSAGES['zh-CN'], ...input.before};"
                   "console.log(JSON.stringify(input.cases.map((c) =>"
                   " m.render(c.code, c.params, 'zh-CN'))));",
                   {"before": before, "cases": cases})
    assert isinstance(rendered, list)
    assert set(_foreign_words(before, cases, rendered)) == set(before)


def test_allowed_values_render_in_each_language():
    """choice.one_of's list: pydantic's English in both renderers, enums.js's words in zh-CN
    (a value of no enum, a term name or a number, as sent)."""
    lists = [["L", "R"], ["observer", "supervisor", "admin"], [1, 2], ["IA", "IE", "NPAE"],
             ["starcal-observations/1"], ["phototheodolite", "total_station", "other"]]
    cases = [{"code": "choice.one_of", "params": {"expected": v}} for v in lists]
    got = _js("m.SERVER_MESSAGES.en = input.en; console.log(JSON.stringify(input.cases.map((c) =>"
              " [m.render(c.code, c.params, 'en'), m.render(c.code, c.params, 'zh-CN')])));",
              {"en": MESSAGES, "cases": cases})
    assert isinstance(got, list)
    assert [en for en, _ in got] == [render(c["code"], c["params"]) for c in cases]
    assert got[0][0] == "Input should be 'L' or 'R'"
    assert [zh for _, zh in got] == ["取值应为盘左或盘右", "取值应为观测员、审核员或管理员", "取值应为1或2",
                                     "取值应为'IA'、'IE'或'NPAE'", "取值应为'starcal-observations/1'",
                                     "取值应为光电经纬仪、全站仪或其他"]


def _request_enums() -> set:
    """Every allowed value a request may be refused for (choice.one_of): the enums and consts
    of the OpenAPI document's parameters and request bodies."""
    import tempfile

    from starcal.api.app import create_app
    from starcal.config import Settings

    with tempfile.TemporaryDirectory() as tmp:
        app = create_app(Settings(data_dir=tmp, secret_key="openapi-only-key-0123456789abcdef"))
        doc = app.openapi()
        app.state.database.dispose()
    schemas, found, seen = doc["components"]["schemas"], set(), set()

    def walk(node):
        if isinstance(node, dict):
            ref = node.get("$ref", "").split("/")[-1]
            if ref and ref not in seen:
                seen.add(ref)
                walk(schemas[ref])
            found.update(node.get("enum", ()))
            if "const" in node:
                found.add(node["const"])
            for v in node.values():
                walk(v)
        elif isinstance(node, list):
            for v in node:
                walk(v)

    for ops in doc["paths"].values():
        for op in ops.values():
            walk([p.get("schema") for p in op.get("parameters", [])])
            walk(op.get("requestBody"))
    return found


#: allowed values shown as sent in every language: format ids, pointing-term names
AS_SENT = {"starcal-observations/1", "csv", "os-bsc",
           "IA", "IE", "CA", "NPAE", "AN", "AW", "TF", "TX", "HECE"}


def test_every_allowed_value_of_a_request_has_chinese_words():
    """Each text value a request's enum allows (methods, statuses, roles, faces, kinds, scopes …)
    reads in 简体中文 when choice.one_of lists it; only format ids and term names stay as sent."""
    values = sorted(v for v in _request_enums() if isinstance(v, str))
    assert {"arc_length", "L", "phototheodolite", "ingest", "approve", "sightings"} <= set(values)
    got = _js("const e = await import(input.enums);"
              " console.log(JSON.stringify(input.values.map((v) => e.choiceWord(v, 'zh-CN') ?? null)));",
              {"enums": (REPO / "frontend" / "enums.js").as_uri(), "values": values})
    assert isinstance(got, list)
    words = dict(zip(values, got, strict=True))
    missing = sorted(v for v, w in words.items() if w is None and v not in AS_SENT)
    assert not missing, f"no zh-CN word in frontend/enums.js for {missing}"
    assert all(re.search(r"[\u4e00-\u9fff]", w) for w in words.values() if w is not None), words


def test_pydantic_and_json_tables_name_catalog_codes():
    from starcal.datetext import REASON_CODES
    from starcal.exchange import DATE_PARSING, PYDANTIC_CODES
    from starcal.jsontext import SYNTAX_CODES

    assert {code for code, _ in PYDANTIC_CODES.values()} <= set(MESSAGES)
    assert {code for _, code in SYNTAX_CODES} <= set(MESSAGES)
    assert {code for pair in DATE_PARSING.values() for code in pair} <= set(MESSAGES)
    assert set(REASON_CODES.values()) <= set(MESSAGES)
    assert all(set(fields_of(MESSAGES[code])) == {"reason"} for code, _ in DATE_PARSING.values())


# --- pydantic's refusals as StarCal codes with structured params (both engines) --------------

def _details(answer, status: int = 422) -> list[tuple]:
    assert answer.status_code == status, answer.text
    return [(d["field"], d["code"], d["params"]) for d in answer.json()["detail"]]


def test_pydantic_refusals_carry_codes_and_structured_params(api):
    h, sup = api.h("observer"), api.h("supervisor")
    c = api.client
    unknown = c.post("/api/v1/sessions", headers=h, json={"method": "bogus"})
    assert _details(unknown) == [("method", "choice.one_of",
                                  {"expected": ["arc_length", "time_angle", "equal_altitude"]})]
    assert unknown.json()["detail"][0]["message"] == (
        "Input should be 'arc_length', 'time_angle' or 'equal_altitude'")
    session = c.post("/api/v1/sessions", headers=h, json={"method": "arc_length"})
    assert session.status_code == 201, session.text
    url = f"/api/v1/sessions/{session.json()['id']}/sightings"
    good = {"target": "Polaris", "utc": "2024-03-01T20:00:00Z", "azimuth_deg": 10.0, "elevation_deg": 40.0}
    assert _details(c.post(url, headers=h, json={**good, "azimuth_deg": "east"})) == [
        ("azimuth_deg", "type.number", {})]
    assert _details(c.post(url, headers=h, json={k: v for k, v in good.items() if k != "target"})) == [
        ("target", "request.required", {})]
    assert _details(c.post(url, headers=h, json={**good, "face": "X"})) == [
        ("face", "choice.one_of", {"expected": ["L", "R"]})]
    assert _details(c.post(url, headers=h, json={**good, "elevation_deg": 95})) == [
        ("elevation_deg", "range.le", {"le": 90})]
    assert _details(c.post(url, headers=h, json={**good, "utc": "2024-13-01T20:00:00Z"})) == [
        ("utc", "type.datetime", {"reason": {"code": "datetime.month_range", "params": {}}})]
    assert _details(c.post(url, headers=h, json={**good, "target": ""})) == [
        ("target", "length.text_min", {"min_length": 1})]
    broken = c.post(url, headers={**h, "Content-Type": "application/json"},
                    content=b'{"target": "Polaris" "x": 1}')
    assert _details(broken) == [(None, "body.json_syntax", {
        "problem": {"code": "json.expecting_comma", "params": {}}, "lineno": 1, "colno": 22})]
    # a register: a limit must be positive (gt=0), a grade 1 or 2, a kind of the list
    instrument = {"kind": "theodolite", "serial": f"params-{api.engine}"}
    assert _details(c.post("/api/v1/instruments", headers=sup, json={
        **instrument, "arc_sigma_max_arcsec": -1})) == [("arc_sigma_max_arcsec", "range.gt", {"gt": 0})]
    assert _details(c.post("/api/v1/instruments", headers=sup, json={**instrument, "pe_grade": 3})) == [
        ("pe_grade", "choice.one_of", {"expected": [1, 2]})]
    kinds = _details(c.post("/api/v1/instruments", headers=sup, json={**instrument, "kind": "sextant"}))
    assert kinds == [("kind", "choice.one_of", {"expected": [
        "phototheodolite", "total_station", "theodolite", "telescope", "other"]})]
    # a calendar date: not a date, or a date with a time of day
    for starts_on, code, params in (
            ("2024-02-30", "type.date", {"reason": {"code": "datetime.day_range", "params": {}}}),
            ("2024-03-01T10:00:00Z", "type.date_only", {})):
        campaign = c.post("/api/v1/campaigns", headers=sup, json={"name": "c", "starts_on": starts_on})
        assert _details(campaign) == [("starts_on", code, params)]
    # a query parameter's choice
    part = c.get(f"/api/v1/exports/sessions/{session.json()['id']}.csv", headers=h, params={"part": "all"})
    assert _details(part) == [("part", "choice.one_of", {"expected": ["sightings", "results", "checks"]})]
    # FastAPI's own JSON parse (a body model): the syntax error as a nested json.* message
    site = c.post("/api/v1/sites", headers={**sup, "Content-Type": "application/json"}, content=b'{"name": }')
    assert [(code, params) for _, code, params in _details(site)] == [
        ("request.json_invalid", {"problem": {"code": "json.expecting_value", "params": {}}})]


def _reason(code: str) -> dict:
    return {"reason": {"code": code, "params": {}}}


def test_date_and_instant_refusals_say_why_as_a_nested_reason(api):
    """A sighting's ``utc`` and a campaign's dates refused by pydantic name speedate's reason as
    a nested datetime.* code (a time part's own reason, not the date fallback's "extra
    characters"); an instant without a UTC offset is request.timezone (StarCal requires one)."""
    h, sup = api.h("observer"), api.h("supervisor")
    c = api.client
    session = c.post("/api/v1/sessions", headers=h, json={"method": "arc_length"})
    assert session.status_code == 201, session.text
    url = f"/api/v1/sessions/{session.json()['id']}/sightings"
    good = {"target": "Polaris", "utc": "2024-03-01T20:00:00Z", "azimuth_deg": 10.0, "elevation_deg": 40.0}
    for utc, code, params in (
            ("2024-13-01T00:00:00Z", "type.datetime", _reason("datetime.month_range")),
            ("2024-01-32T00:00:00Z", "type.datetime", _reason("datetime.day_range")),
            ("2024-01-01T25:00:00Z", "type.datetime", _reason("datetime.hour_range")),
            ("2024-01-01T23:60:00Z", "type.datetime", _reason("datetime.minute_range")),
            ("2024-01-01T00:00:00Zjunk", "type.datetime", _reason("datetime.extra_characters")),
            ("2024-01", "type.datetime", _reason("datetime.too_short")),
            ("2024-01-01T00:00:00+24:00", "type.datetime", _reason("datetime.offset_range")),
            ("2024-01-01T00:00:00*01:00", "type.datetime", _reason("datetime.offset_sign")),
            ("2024-01-01T00:00:00", "request.timezone", {})):
        answer = c.post(url, headers=h, json={**good, "utc": utc})
        assert _details(answer) == [("utc", code, params)], (utc, answer.text)
        if code == "type.datetime":
            reason = render(params["reason"]["code"], {})
            assert answer.json()["detail"][0]["message"] == (
                f"Input should be a valid datetime in ISO 8601 (e.g. 2024-03-01T21:15:30Z): {reason}")
    # a session's start (the other UtcInstant of a request) and a campaign's calendar dates
    started = c.post("/api/v1/sessions", headers=h, json={"method": "arc_length",
                                                          "started_at": "2024-03-01T21:15:30Zjunk"})
    assert _details(started) == [("started_at", "type.datetime", _reason("datetime.extra_characters"))]
    for starts_on, params in (("2024-13-01", _reason("datetime.month_range")),
                              ("2024-01-32", _reason("datetime.day_range")),
                              ("2024-1", _reason("datetime.too_short")),
                              ("2024/01/01", _reason("datetime.date_separator"))):
        campaign = c.post("/api/v1/campaigns", headers=sup, json={"name": "c", "starts_on": starts_on})
        assert _details(campaign) == [("starts_on", "type.date", params)], starts_on
    # no text at all (a list): no reason, the format alone
    listed = c.post("/api/v1/campaigns", headers=sup, json={"name": "c", "starts_on": ["2024-01-01"]})
    assert _details(listed) == [("starts_on", "type.date_format", {})]


#: an input that makes pydantic-core (speedate) give each reason: the table is the real one
REASON_INPUTS = {
    "datetime.too_short": "2024-01-01T00:0", "datetime.extra_characters": "2024-01-01T00:00:00Z x",
    "datetime.date_separator": "2024/01/01T00:00:00Z", "datetime.date_time_separator": "2024-01-01x00:00:00Z",
    "datetime.time_separator": "2024-01-01T00-00-00Z", "datetime.year_character": "20x4-01-01T00:00:00Z",
    "datetime.month_character": "2024-0x-01T00:00:00Z", "datetime.day_character": "2024-01-0xT00:00:00Z",
    "datetime.hour_character": "2024-01-01Tx0:00:00Z", "datetime.minute_character": "2024-01-01T00:x0:00Z",
    "datetime.second_character": "2024-01-01T00:00:x0Z", "datetime.fraction_missing": "2024-01-01T00:00:00.Z",
    "datetime.offset_sign": "2024-01-01T00:00:00*01:00", "datetime.offset_hour": "2024-01-01T00:00:00+x1:00",
    "datetime.offset_minute": "2024-01-01T00:00:00+01",
    "datetime.offset_minute_range": "2024-01-01T00:00:00+01:60",
    "datetime.offset_range": "2024-01-01T00:00:00+24:00", "datetime.month_range": "2024-13-01T00:00:00Z",
    "datetime.day_range": "2023-02-29T00:00:00Z", "datetime.hour_range": "2024-01-01T24:00:00Z",
    "datetime.minute_range": "2024-01-01T23:60:00Z", "datetime.second_range": "2024-01-01T23:59:60Z",
    "datetime.year_zero": "0000-01-01",
}


def test_every_reason_of_the_table_is_one_pydantic_gives():
    """Each speedate text of datetext.REASON_CODES comes out of today's pydantic for a real
    input (a changed wording fails here, not silently as "no reason"); an unknown text gives no
    reason and the code without one."""
    from pydantic import TypeAdapter, ValidationError
    from starcal.datetext import REASON_CODES
    from starcal.exchange import UtcInstant, pydantic_problem

    assert set(REASON_INPUTS) == set(REASON_CODES.values())
    adapter = TypeAdapter(UtcInstant)
    for code, text in REASON_INPUTS.items():
        with pytest.raises(ValidationError) as caught:
            adapter.validate_python(text)
        problem = pydantic_problem(caught.value.errors()[0], "utc")
        assert (problem.code, problem.params) == ("type.datetime", _reason(code)), text
    for kind, code in (("datetime_parsing", "type.datetime_format"), ("date_parsing", "type.date_format"),
                       ("datetime_from_date_parsing", "type.datetime_format")):
        odd = pydantic_problem({"type": kind, "ctx": {"error": "a newer wording"}, "input": "x"}, "f")
        assert (odd.code, odd.params, odd.message) == (code, {}, render(code, {}))


def test_file_parsers_name_line_field_and_columns(api, data_dir, tmp_path):
    """StarCal's own parsers say what is wrong in structured params (no exception text): an
    OS-BSC line names its field, columns and text; a third party's refusal (astropy reading an
    IERS file) is the ``detail`` param only."""
    text = (data_dir / "os-bright-star-catalog" / "os-bright-star-catalog-hip.utf8").read_text("utf-8")
    line = text.splitlines()[3]
    bad = line[:44] + "twelve hours"[:12].ljust(12) + line[56:]
    answer = api.client.post("/api/v1/catalogs", headers=api.h("supervisor"), json={
        "name": f"osbsc-bad-{api.engine}", "format": "os-bsc", "content": "\n".join([line, bad])})
    (field, code, params), = _details(answer)
    assert (code, params) == ("catalog.os_bsc_record", {
        "column": "ra_rad", "first": 45, "last": 56, "text": "twelve hours"}), answer.text
    assert field.endswith("line 2"), field

    from starcal.astro.eop import read_iers_file
    from starcal.errors import InputError

    path = tmp_path / "finals2000A.data"
    path.write_text("hello world\nnot a finals file\n", encoding="utf-8")
    with pytest.raises(InputError) as caught:
        read_iers_file(path)
    problem = caught.value.problems[0]
    assert problem.code == "eop.not_finals" and set(problem.params) == {"path", "detail"}
    assert "year" in problem.params["detail"]  # astropy's words, kept for the technician


def test_json_syntax_errors_nest_what_is_wrong():
    from starcal.errors import InputError
    from starcal.exchange import loads

    cases = (('{"method": "arc_length",\n "sightings": [1,]', "json.expecting_value", (2, 18)),
             ('{"a": 1} extra', "json.extra_data", (1, 10)),
             ('{"a": "tab\there"}', "json.control_character", (1, 11)),
             ("{'a': 1}", "json.expecting_property_name", (1, 2)))
    for text, code, (line, column) in cases:
        with pytest.raises(InputError) as caught:
            loads(text)
        p = caught.value.problems[0]
        assert (p.code, p.params) == ("body.json_syntax", {
            "problem": {"code": code, "params": {}}, "lineno": line, "colno": column}), text
