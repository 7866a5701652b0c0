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
    cases += [nested, listed]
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
