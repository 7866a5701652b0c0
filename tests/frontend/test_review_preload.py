"""The review and admin pages open from the service worker's cache alone: every file they load
(scripts, their static and dynamic imports, styles, icons) is in frontend/sw.js's SHELL or
REVIEW list, so a repeat visit asks the network for its data only; and the review pages with
data (session, history dashboard, report) ask for it before anything else (review/early.js,
their first script), not after plotly.js and the module graph (issue 13: repeat visit <= 1 s
at 150 ms round trip): early.js, run in node, asks exactly the URLs each page asks first, for
every shape of query string the pages take."""

from __future__ import annotations

import json
import posixpath
import re
import shutil
import subprocess
from pathlib import Path
from urllib.parse import parse_qsl, quote_plus, urlencode

import pytest

FRONTEND = Path(__file__).resolve().parents[2] / "frontend"
PAGES = ["/review/index.html", "/review/session.html", "/review/report.html", "/admin/index.html"]

TAG = re.compile(r"<(script|link)\b([^>]*)>", re.I)
ATTR = re.compile(r'([\w-]+)="([^"]*)"')
IMPORT = re.compile(r'(?:^|[;\s])(?:import|export)\s[^;"\']*?from\s*"([^"]+)"|^\s*import\s*"([^"]+)"'
                    r'|import\(\s*"([^"]+)"\s*\)', re.M)


def resolve(base: str, ref: str) -> str:
    """The site path of ``ref`` as seen from the file at site path ``base``."""
    return posixpath.normpath(ref if ref.startswith("/") else posixpath.join(posixpath.dirname(base), ref))


def imports(path: str) -> set[str]:
    """Static and dynamic (string-literal) imports of the module at site path ``path``; type-only
    JSDoc imports (``import("../types/api")``) are not loaded by the browser."""
    text = (FRONTEND / path.lstrip("/")).read_text(encoding="utf-8")
    code = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    code = re.sub(r"^\s*//.*$", "", code, flags=re.M)
    found = {next(g for g in m.groups() if g) for m in IMPORT.finditer(code)}
    return {resolve(path, ref) for ref in found if not ref.startswith("../types/")}


def module_graph(entries: set[str]) -> set[str]:
    seen: set[str] = set()
    todo = list(entries)
    while todo:
        path = todo.pop()
        if path in seen:
            continue
        seen.add(path)
        todo.extend(imports(path) - seen)
    return seen


def page_files(page: str) -> tuple[set[str], set[str], set[str]]:
    """(module entry scripts, other files the page loads, modulepreload hints) of ``page``."""
    html = (FRONTEND / page.lstrip("/")).read_text(encoding="utf-8")
    modules: set[str] = set()
    other: set[str] = set()
    preloads: set[str] = set()
    for tag, attrs in TAG.findall(html):
        a = dict(ATTR.findall(attrs))
        if tag.lower() == "script" and "src" in a:
            (modules if a.get("type") == "module" else other).add(resolve(page, a["src"]))
        elif tag.lower() == "link" and "href" in a:
            rel = a.get("rel", "")
            if rel == "modulepreload":
                preloads.add(resolve(page, a["href"]))
            elif rel in ("stylesheet", "icon", "manifest"):
                other.add(resolve(page, a["href"]))
    return modules, other, preloads


def sw_list(name: str) -> set[str]:
    sw = (FRONTEND / "sw.js").read_text(encoding="utf-8")
    m = re.search(rf"const {name} = \[(.*?)\];", sw, re.S)
    assert m, f"sw.js has no {name} list"
    return set(re.findall(r'"([^"]+)"', m.group(1)))


@pytest.mark.parametrize("page", PAGES)
def test_every_file_a_page_loads_is_kept_by_the_service_worker(page):
    modules, other, _ = page_files(page)
    needed = module_graph(modules) | other | {page}
    kept = sw_list("SHELL") | sw_list("REVIEW")
    assert len(needed) >= 8
    missing = sorted(p for p in needed if p not in kept)
    assert missing == [], f"{page} loads files sw.js does not keep (each costs a round trip): {missing}"
    assert all((FRONTEND / p.lstrip("/")).is_file() for p in needed)


def test_the_session_page_asks_its_data_first():
    """review/early.js starts the data requests: the first script of the page, ahead of plotly.js
    and the module scripts. No ``<link rel="modulepreload">`` of the module graph: measured
    (bench/review_first_load.py), its 17 cache lookups in the worker delayed early.js's own answer
    from the cache, and with it the data, by ~100 ms, while the module levels it would save are
    loaded during the data's round trip anyway."""
    modules, other, preloads = page_files("/review/session.html")
    assert "/review/early.js" in other and preloads == set()
    html = (FRONTEND / "review/session.html").read_text(encoding="utf-8")
    scripts = re.findall(r'<script\b[^>]*\bsrc="([^"]+)"', html)
    assert scripts[0] == "early.js" and len(scripts) >= 5, scripts
    assert 'data-early="/api/v1/review/sessions/{id} /api/v1/history/sessions/{id}"' in html
    assert {"/review/session.js", "/review/sessionchecks.js", "/js/arcmath.js"} <= module_graph(modules)


#: the review pages that start their data in review/early.js (every page with data but the admin's)
EARLY_PAGES = ["/review/index.html", "/review/session.html", "/review/report.html"]

#: runs review/early.js as the browser does (a classic script: document.currentScript, location,
#: localStorage, fetch) and prints the URLs it asked, in order
EARLY_HARNESS = r"""
const vm = require("node:vm");
const fs = require("node:fs");
const [src, attrsJson, search, token] = process.argv.slice(1);
const attrs = JSON.parse(attrsJson);
const asked = [];
const window = {};
const context = {
  window, URLSearchParams, Map, String, Number,
  document: { currentScript: { getAttribute: (n) => (n in attrs ? attrs[n] : null) } },
  location: { search },
  localStorage: { getItem: () => (token || null) },
  fetch: (url, init) => {
    asked.push([url, init.headers.Authorization, init.cache]);
    return Promise.resolve({});
  },
};
vm.runInNewContext(fs.readFileSync(src, "utf8"), context);
const kept = window.starcalEarly ? [...window.starcalEarly.keys()] : [];
console.log(JSON.stringify({ asked, kept }));
"""


def early_attrs(page: str) -> dict[str, str]:
    html = (FRONTEND / page.lstrip("/")).read_text(encoding="utf-8")
    for tag, attrs in TAG.findall(html):
        a = dict(ATTR.findall(attrs))
        if tag.lower() == "script" and a.get("src") == "early.js":
            return {k: v for k, v in a.items() if k.startswith("data-early")}
    raise AssertionError(f"{page} has no early.js")


def early_urls(page: str, search: str, token: str | None = "tok-1") -> list[str]:
    """The URLs review/early.js asks on ``page`` opened with ``search`` (node runs the script)."""
    node = shutil.which("node")
    assert node, "node not found: review/early.js is run with node"
    out = subprocess.run([node, "-e", EARLY_HARNESS, str(FRONTEND / "review" / "early.js"),
                          json.dumps(early_attrs(page)), search, token or ""],
                         capture_output=True, text=True, check=True, timeout=60)
    got = json.loads(out.stdout)
    assert [a[0] for a in got["asked"]] == got["kept"]  # each kept once, for js/api.js to take
    assert all(a[1] == f"Bearer {token}" and a[2] == "no-store" for a in got["asked"])
    return got["kept"]


def _form(pairs: list[tuple[str, str]]) -> str:
    """URLSearchParams.toString() of ``pairs`` (the test's values need no escaping but these)."""
    return urlencode(pairs, quote_via=quote_plus)


def dashboard_asks(search: str) -> list[str]:
    """What review/dashboard.js asks first: facets, the account, then (query(stateFromUrl()),
    FILTER_KEYS order, empty values dropped) the expiry list alone before an instrument or an
    observer is picked, else summary, pointing, personal equation, campaigns and expiry."""
    given = dict(reversed(parse_qsl(search.lstrip("?"), keep_blank_values=True)))  # the first value
    keys = ["from", "to", "instrument_id", "observer_id", "site_id", "grade"]
    q = _form([(k, given[k]) for k in keys if given.get(k)])
    names = ["summary", "pointing", "personal-equation", "campaigns", "expiry"]
    picked = given.get("instrument_id") or given.get("observer_id")
    return ["/api/v1/history/facets", "/api/v1/auth/me",
            *[f"/api/v1/history/{n}?{q}" for n in (names if picked else ["expiry"])]]


def report_asks(search: str) -> list[str]:
    """What review/report.js asks: the session bundle for ?session=, else the five history
    answers with the page's query without ``lang`` (in the page's order, empty values kept)."""
    pairs = parse_qsl(search.lstrip("?"), keep_blank_values=True)
    session = dict(reversed(pairs)).get("session")
    if session:
        return [f"/api/v1/review/sessions/{int(session)}"] if session.isdigit() else []
    q = _form([(k, v) for k, v in pairs if k != "lang"])
    names = ("summary", "pointing", "personal-equation", "campaigns", "expiry")
    return [f"/api/v1/history/{n}?{q}" for n in names]


@pytest.mark.parametrize("page", EARLY_PAGES)
def test_early_js_is_the_first_script_of_every_review_page_with_data(page):
    html = (FRONTEND / page.lstrip("/")).read_text(encoding="utf-8")
    scripts = re.findall(r'<script\b[^>]*\bsrc="([^"]+)"', html)
    assert scripts[0] == "early.js", scripts
    assert html.index('src="early.js"') < html.index('src="/vendor/plotly-basic.min.js"')
    assert "/review/early.js" in sw_list("REVIEW")


@pytest.mark.parametrize("search", ["?instrument_id=3", "?observer_id=5&from=2019-01-01&to=2020-12&lang=zh",
                                    "", "?site_id=2&grade=1", "?instrument_id=3&from=&grade=2",
                                    "?to=2024-06-30&instrument_id=11&observer_id=4&instrument_id=9"])
def test_early_js_asks_what_the_dashboard_asks_first(search):
    assert early_urls("/review/index.html", search) == dashboard_asks(search)


@pytest.mark.parametrize("search", ["?instrument_id=3", "?lang=en&observer_id=7&from=2019-01-01&to=",
                                    "?session=12", "?session=012&lang=zh-CN", "?session=abc", ""])
def test_early_js_asks_what_the_report_asks_first(search):
    assert early_urls("/review/report.html", search) == report_asks(search)


def test_early_js_on_the_session_page_and_without_a_token():
    both = ["/api/v1/review/sessions/42", "/api/v1/history/sessions/42"]
    assert early_urls("/review/session.html", "?id=42") == both
    assert early_urls("/review/session.html", "") == []
    assert early_urls("/review/session.html", "?id=4x2") == []
    for page in EARLY_PAGES:  # not signed in: nothing asked (the page shows its sign-in form)
        assert early_urls(page, "?id=42&instrument_id=3", token=None) == []
