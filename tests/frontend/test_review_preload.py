"""The review and admin pages open from the service worker's cache alone: every file they load
(scripts, their static and dynamic imports, styles, icons) is in frontend/sw.js's SHELL or
REVIEW list, so a repeat visit asks the network for its data only; and the session review page
asks for its data before anything else (review/early.js), not after plotly.js and the module
graph (issue 13: repeat visit <= 1 s at 150 ms round trip)."""

from __future__ import annotations

import posixpath
import re
from pathlib import Path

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
