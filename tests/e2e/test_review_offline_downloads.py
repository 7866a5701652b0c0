"""Review pages on a tablet: exports download for a signed-in supervisor (the token goes with
the request; the file is saved), plotly.js travels gzip-compressed with Vary/ETag/caching
headers (304 on revalidation), the service worker opens the review pages offline after one
visit (a repeat visit of the session page, the dashboard and the report asks the network for
their data only), every control and link is ≥ 44 px high, and the pages have a favicon."""

from __future__ import annotations

import json
from pathlib import Path
from urllib.parse import urlsplit

import httpx
import pytest
from e2e_support import LANDSCAPE, wait_js
from field_ui import login
from review_seed import seeded_once, sign_in

pytestmark = pytest.mark.browser

SMALL = """() => [...document.querySelectorAll("button, select, input, textarea, a[href]")]
  .filter((e) => {
    const r = e.getBoundingClientRect();
    return r.width > 0 && r.height > 0 && r.height < 44;
  })
  .map((e) => `${e.id || e.textContent.trim().slice(0, 30)}: ${e.getBoundingClientRect().height}px`)"""


@pytest.fixture
def seeded(server_url, api_client, make_user, api_token):
    return seeded_once(server_url, api_client, make_user, api_token)


@pytest.mark.parametrize("name", ["plotly-basic.min.js", "plotly.min.js"])
def test_plotly_is_served_gzip_with_cache_headers(server_url, name):
    """The review pages' partial bundle (frontend/vendor) and the full one of the plotly package."""
    url = f"{server_url}/vendor/{name}"
    with httpx.stream("GET", url, headers={"Accept-Encoding": "identity"}) as plain:
        plain.read()
        raw_bytes = plain.num_bytes_downloaded
        assert plain.headers.get("content-encoding") is None
    with httpx.stream("GET", url, headers={"Accept-Encoding": "gzip, br"}) as gz:
        body = gz.read()
        gz_bytes = gz.num_bytes_downloaded
        headers = gz.headers
    print(f"{name} on the wire: {raw_bytes} bytes plain, {gz_bytes} bytes gzip")
    assert headers["content-encoding"] == "gzip" and "accept-encoding" in headers["vary"].lower()
    assert "max-age" in headers["cache-control"] and headers["etag"]
    assert len(body) == raw_bytes and gz_bytes < raw_bytes / 2.5
    again = httpx.get(url, headers={"If-None-Match": headers["etag"], "Accept-Encoding": "gzip"})
    assert again.status_code == 304 and again.content == b""
    if name == "plotly-basic.min.js":  # the review pages load the official basic bundle, licence beside it
        assert b"plotly.js (basic - minified)" in body[:200] and gz_bytes < 450_000
        assert all(f'src="/vendor/{name}"' in httpx.get(f"{server_url}/review/{page}").text
                   for page in ("index.html", "session.html", "report.html"))
        assert "MIT License" in httpx.get(f"{server_url}/vendor/LICENSE-plotly.js.txt").text


def repeat_visit_asks_the_network_for_its_data_only(page, path: str, drawn: str, data: set[str]) -> None:
    """The review page at ``path`` again, the service worker installed (issue 13: repeat visit
    <= 1 s at 150 ms round trip): every page, script, style and image comes from the worker's
    Cache Storage, and the only answers from the network are the page's data requests
    (``data``, paths with their query), each asked once, by review/early.js (ahead of plotly.js
    and the module graph, not after them: the page took early.js's answers)."""
    cdp = page.context.new_cdp_session(page)
    sent: dict[str, dict] = {}
    answered: dict[str, dict] = {}
    cdp.on("Network.requestWillBeSent", lambda e: sent.setdefault(e["requestId"], e))
    cdp.on("Network.responseReceived", lambda e: answered.setdefault(e["requestId"], e))
    cdp.send("Network.enable")
    page.goto(path)
    page.wait_for_selector("body[data-ready='1']", timeout=60_000)
    page.wait_for_selector(drawn)
    cdp.detach()
    seen = []
    for rid, e in sent.items():
        u = urlsplit(e["request"]["url"])
        if not u.netloc:  # data: and blob: URLs (plotly's) never reach a network
            continue
        r = answered.get(rid, {}).get("response", {})
        source = r.get("serviceWorkerResponseSource") if r.get("fromServiceWorker") else "network"
        seen.append((u.path + (f"?{u.query}" if u.query else ""), source, e))
    print("repeat visit:", [(p, s) for p, s, _ in seen])
    assert any(p == path for p, _, _ in seen) and len(seen) >= 20
    static = [(p, s) for p, s, _ in seen if not p.startswith("/api/")]
    assert [x for x in static if x[1] != "cache-storage"] == [], "static files that waited on the network"
    asked = sorted(p for p, _, _ in seen if p.startswith("/api/"))
    assert asked == sorted(data), "the repeat visit's API requests: the page's data requests, once each"
    for p, source, e in seen:
        if p in data:
            frames = (e.get("initiator", {}).get("stack") or {}).get("callFrames") or [{}]
            by = frames[0].get("url", "")
            assert source == "network" and by.endswith("/review/early.js"), (p, source, frames)


def test_exports_download_with_the_token_and_pages_open_offline(new_context, seeded, test_output):
    ctx = new_context(viewport=LANDSCAPE, accept_downloads=True)
    page = ctx.new_page()
    login(page, *seeded.supervisor)  # the field app installs the service worker
    wait_js(page, "navigator.serviceWorker.controller !== null")
    sid = seeded.arc_sessions[0]
    sign_in(page, f"/review/session.html?id={sid}", seeded.supervisor)
    assert page.evaluate("document.querySelector('link[rel=icon]').href").endswith("/icon.svg")
    assert page.evaluate(SMALL) == []
    repeat_visit_asks_the_network_for_its_data_only(
        page, f"/review/session.html?id={sid}", "#results-section .js-plotly-plot .main-svg",
        {f"/api/v1/review/sessions/{sid}", f"/api/v1/history/sessions/{sid}"})

    # an export link downloads the file (it answered 401 without the token)
    with page.expect_download() as info:
        page.click("#export-json")
    download = info.value
    saved = test_output / f"review-export-{sid}.json"
    download.save_as(str(saved))
    doc = json.loads(saved.read_text())
    assert doc["session"]["id"] == sid and doc["sightings"]
    with page.expect_download() as info:
        page.click("#export-csv")
    assert info.value.suggested_filename.endswith(".csv")
    assert "target" in Path(info.value.path()).read_text(encoding="utf-8").splitlines()[0]

    # signed out, the link says what to do instead of saving an error page
    page.evaluate("localStorage.removeItem('starcal.token')")
    page.click("#export-results-csv")
    page.wait_for_selector(".download-status.error")
    assert "sign in again" in page.inner_text(".download-status.error").lower()

    # signed in again: the dashboard and its report, too, ask the network for their data only
    sign_in(page, "/review/index.html", seeded.supervisor)
    assert page.evaluate(SMALL) == []
    q = f"instrument_id={seeded.instrument_id}"
    history = {f"/api/v1/history/{name}?{q}" for name in ("summary", "pointing", "personal-equation",
                                                          "campaigns", "expiry")}
    repeat_visit_asks_the_network_for_its_data_only(  # the dashboard, one instrument picked
        page, f"/review/index.html?{q}", "#view .js-plotly-plot .main-svg",
        {"/api/v1/history/facets", "/api/v1/auth/me", *history})
    repeat_visit_asks_the_network_for_its_data_only(  # and its printable report
        page, f"/review/report.html?{q}", "#report .js-plotly-plot .main-svg", history)

    # offline after one visit: the history page and the session page (plotly too) open
    page.goto("/review/index.html")
    page.wait_for_selector("body[data-ready='1']", timeout=60_000)
    ctx.set_offline(True)
    page.reload()
    wait_js(page, "typeof window.Plotly === 'object'")
    page.goto(f"/review/session.html?id={sid}")  # visited: its data were kept, charts drawn
    page.wait_for_selector("body[data-ready='1']", timeout=60_000)
    page.wait_for_selector("#results-section .js-plotly-plot .main-svg")
    assert page.locator("[role=alert]").count() == 0
    page.screenshot(path=str(test_output / "review-offline-session.png"))
    # never opened online on this device: the page says so and what to do (not "Failed to fetch")
    page.goto(f"/review/session.html?id={seeded.arc_sessions[1]}")
    page.wait_for_selector("[role=alert][data-unreachable='true']")
    alert = page.inner_text("[role=alert]")
    assert "not kept on this device" in alert and "Connect to the network" in alert, alert
    assert "fetch" not in alert.lower()
    page.screenshot(path=str(test_output / "review-offline-not-kept.png"))
    ctx.set_offline(False)
