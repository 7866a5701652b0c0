"""Review page load at 2 Mbit/s and 150 ms round trip (Chromium's CDP Network.emulateNetworkConditions).

Starts ``starcal serve`` on a temporary SQLite directory, stores one reduced arc-length night,
and opens its session review page (``/review/session.html?id=...``: plotly charts, the audit
table) in headless Chromium three times in one browser profile:

- first load: nothing cached (no HTTP cache, no service worker);
- repeat visit: the same page again, once the service worker installed by the first visit
  (its downloads over the same link) controls the page;
- offline: the same page with the network off (served by the service worker alone).

Each time from navigation start to the page's ``body[data-ready='1']`` and its charts drawn,
with the bytes received over the network (CDP encodedDataLength of the page's requests and of
the service worker's own fetches; answers the worker gives from its cache are counted as 0).
The emulated link is applied to the page and to the service worker's own fetches (both CDP
targets), so a network-first answer of the worker pays the link too. Printed: the median of
the runs and each run's time, and the requests of the last repeat visit that were not answered
from the worker's Cache Storage (CDP ``serviceWorkerResponseSource``; the page's two data
requests are expected there, no static file). Goal (issue 13): first load <= 6 s, repeat
<= 1 s, offline after one visit. ``run_once``, ``report`` and the server are shared with
bench/review_dashboard_load.py (the history dashboard and report pages).

    python bench/review_first_load.py [--runs 3]
"""

from __future__ import annotations

import argparse
import json
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from urllib.parse import urlsplit

import httpx
from serving import wait_until_up

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests"))

from generators.arc_truth import make_night  # noqa: E402
from playwright.sync_api import sync_playwright  # noqa: E402

CHROMIUM = "/usr/bin/chromium"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--no-first-run", "--disable-sync"]
PASSWORD = "bench-admin-password-1"
BYTES_PER_S = 2_000_000 / 8  # 2 Mbit/s
LINK = {"offline": False, "latency": 150, "downloadThroughput": BYTES_PER_S, "uploadThroughput": BYTES_PER_S}
NO_LINK = {"offline": True, "latency": 0, "downloadThroughput": -1, "uploadThroughput": -1}


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_server(data_dir: Path) -> tuple[subprocess.Popen, str]:
    port = free_port()
    env = {**os.environ, "STARCAL_DATA_DIR": str(data_dir), "STARCAL_ADMIN_PASSWORD": PASSWORD,
           "STARCAL_SECRET_KEY": "bench-secret-key-0123456789abcdef0123", "STARCAL_HOST": "127.0.0.1",
           "STARCAL_PORT": str(port), "STARCAL_CATALOG_MAX_MAG": "5.5"}
    env.pop("STARCAL_DATABASE_URL", None)
    log = open(data_dir / "server.log", "ab")  # noqa: SIM115 (closed with the process)
    proc = subprocess.Popen([sys.executable, "-m", "starcal.cli", "serve", "--port", str(port)],
                            env=env, stdout=log, stderr=subprocess.STDOUT)
    url = f"http://127.0.0.1:{port}"
    wait_until_up(proc, url, lambda: (data_dir / "server.log").read_text()[-3000:])
    return proc, url


def seed(url: str) -> tuple[str, int]:
    form = {"username": "admin", "password": PASSWORD}
    tok = httpx.post(f"{url}/api/v1/auth/token", data=form).json()["access_token"]
    h = {"Authorization": f"Bearer {tok}"}
    night = make_night(11, n_pairs=8)
    sightings = [{**s, "client_id": f"bench-{i}"} for i, s in enumerate(night.doc["sightings"])]
    body = {"method": "arc_length", "title": "bench night", "site": night.doc["site"]}
    sid = httpx.post(f"{url}/api/v1/sessions", headers=h, json=body).json()["id"]
    httpx.post(f"{url}/api/v1/sessions/{sid}/sightings", headers=h, json=sightings).raise_for_status()
    reduced = httpx.post(f"{url}/api/v1/sessions/{sid}/reduce", headers=h, json={"options": {}}, timeout=60)
    reduced.raise_for_status()
    return tok, sid


class Link:
    """The emulated link on the page's CDP target and on every service worker target."""

    def __init__(self, browser, page):
        self.page = page.context.new_cdp_session(page)
        self.browser = browser.new_browser_cdp_session()
        self.bytes = 0
        self.page.send("Network.enable")
        self.page.on("Network.loadingFinished", self._finished)
        self.page.on("Network.requestWillBeSent", self._sent)
        self.page.on("Network.responseReceived", self._answered)
        self.sent: dict[str, str] = {}  # request id → path, of the current load
        self.source: dict[str, str] = {}  # request id → "cache-storage" (the worker's cache) / "network"
        self.conditions = LINK
        self.attached: dict[str, str] = {}  # worker target id → session id
        self.browser.on("Target.receivedMessageFromTarget", self._from_worker)

    def _from_worker(self, ev: dict) -> None:
        """The worker's own network fetches (network-first data on a repeat visit) count too."""
        msg = json.loads(ev["message"])
        if msg.get("method") == "Network.loadingFinished":
            self.bytes += int(msg["params"].get("encodedDataLength") or 0)

    def _finished(self, ev: dict) -> None:
        self.bytes += int(ev.get("encodedDataLength") or 0)

    def _sent(self, ev: dict) -> None:
        u = urlsplit(ev["request"]["url"])
        if u.netloc:  # not data: and blob: URLs (plotly's images), which never reach a network
            self.sent.setdefault(ev["requestId"], u.path + (f"?{u.query}" if u.query else ""))

    def _answered(self, ev: dict) -> None:
        r = ev["response"]
        by_worker = r.get("fromServiceWorker") and r.get("serviceWorkerResponseSource")
        self.source[ev["requestId"]] = by_worker or "network"

    def reset(self) -> None:
        self.bytes = 0
        self.sent.clear()
        self.source.clear()

    def from_network(self) -> tuple[int, list[str]]:
        """(requests of the current load, the paths of those not answered from the worker's cache)."""
        return len(self.sent), sorted(p.split("?")[0] for rid, p in self.sent.items()
                                      if self.source.get(rid, "network") != "cache-storage")

    def _to_worker(self, session_id: str, method: str, params: dict) -> None:
        msg = json.dumps({"id": int(time.monotonic() * 1e6) % 2**31, "method": method, "params": params})
        self.browser.send("Target.sendMessageToTarget", {"sessionId": session_id, "message": msg})

    def apply(self, conditions: dict) -> None:
        self.conditions = conditions
        self.page.send("Network.emulateNetworkConditions", conditions)
        for info in self.browser.send("Target.getTargets")["targetInfos"]:
            if info["type"] != "service_worker":
                continue
            sid = self.attached.get(info["targetId"])
            if sid is None:
                attach = {"targetId": info["targetId"], "flatten": False}
                sid = self.browser.send("Target.attachToTarget", attach)["sessionId"]
                self.attached[info["targetId"]] = sid
                self._to_worker(sid, "Network.enable", {})
            self._to_worker(sid, "Network.emulateNetworkConditions", conditions)


#: the session page has drawn: its results' charts
SESSION_DRAWN = "#results-section .js-plotly-plot .main-svg"


def load(page, link: Link, url: str, drawn: str = SESSION_DRAWN) -> tuple[float, int]:
    """(seconds from navigation to ``body[data-ready='1']`` and ``drawn`` shown, bytes received)."""
    link.reset()
    t0 = time.perf_counter()
    page.goto(url, wait_until="commit", timeout=120_000)
    try:
        page.wait_for_selector("body[data-ready='1']", timeout=120_000)
    except Exception:
        print(page.inner_text("body")[:2000], file=sys.stderr)
        raise
    page.wait_for_selector(drawn, timeout=120_000)
    return time.perf_counter() - t0, link.bytes


def run_once(url: str, token: str, path: str, drawn: str = SESSION_DRAWN) -> dict:
    """First load, repeat visit and offline of the review page at ``path`` (one browser profile)."""
    page_url = f"{url}{path}"
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS, headless=True)
        # signed in already (the token where both apps keep it), so the page goes straight to its data
        stored = [{"name": "starcal.token", "value": token}]
        kept = {"cookies": [], "origins": [{"origin": url, "localStorage": stored}]}
        ctx = browser.new_context(viewport={"width": 1280, "height": 900}, service_workers="allow",
                                  storage_state=kept)
        page = ctx.new_page()
        link = Link(browser, page)
        link.apply(LINK)
        first = load(page, link, page_url, drawn)
        # the service worker installs after the first load (shell, review pages, plotly.js)
        deadline = time.monotonic() + 120
        while not ctx.service_workers and time.monotonic() < deadline:
            time.sleep(0.2)
        link.apply(LINK)  # the worker's own fetches over the same link
        # its install downloads finish (over the emulated link): it then takes the page over
        controlled = "navigator.serviceWorker.controller !== null"
        while not page.evaluate(controlled) and time.monotonic() < deadline:
            time.sleep(0.2)
        time.sleep(2)
        repeat = load(page, link, page_url, drawn)
        asked, network = link.from_network()
        ctx.set_offline(True)
        link.apply(NO_LINK)
        offline = load(page, link, page_url, drawn)
        workers = len(link.attached)
        browser.close()
    return {"first": first, "repeat": repeat, "offline": offline, "workers": workers,
            "repeat_asked": asked, "repeat_network": network}


def report(title: str, runs: list[dict]) -> None:
    """Print the medians of :func:`run_once`'s runs, each run, and the last repeat visit's
    requests that the network answered."""
    print(f"{title} at 2 Mbit/s, 150 ms RTT ({len(runs)} runs, median; goal first <= 6 s, "
          "repeat <= 1 s, offline after one visit)")
    print(f"  service worker targets on the emulated link too: {min(r['workers'] for r in runs)}")
    for kind in ("first", "repeat", "offline"):
        secs = statistics.median(r[kind][0] for r in runs)
        kb = statistics.median(r[kind][1] for r in runs) / 1e3
        each = ", ".join(f"{r[kind][0]:.2f}" for r in runs)
        print(f"  {kind:8s} {secs:6.2f} s   {kb:9.1f} kB over the network   (runs: {each} s)")
    last = runs[-1]
    print(f"  repeat visit: {last['repeat_asked']} requests, answered by the network (not the worker's "
          f"cache): {', '.join(last['repeat_network']) or 'none'}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=3)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as data:
        proc, url = start_server(Path(data))
        try:
            token, sid = seed(url)
            plotly = httpx.get(f"{url}/vendor/plotly-basic.min.js", headers={"Accept-Encoding": "gzip"})
            raw = httpx.get(f"{url}/vendor/plotly-basic.min.js", headers={"Accept-Encoding": "identity"})
            full = httpx.get(f"{url}/vendor/plotly.min.js", headers={"Accept-Encoding": "gzip"})
            print(f"plotly-basic.min.js (the review pages'): {len(raw.content) / 1e6:.2f} MB raw, "
                  f"{int(plotly.headers.get('content-length', 0)) / 1e6:.2f} MB gzip; the full plotly.min.js "
                  f"{int(full.headers.get('content-length', 0)) / 1e6:.2f} MB gzip")
            h = {"Authorization": f"Bearer {token}"}
            answers = [httpx.get(f"{url}{path}", headers={**h, "Accept-Encoding": "gzip"}, timeout=60)
                       for path in (f"/api/v1/review/sessions/{sid}", f"/api/v1/history/sessions/{sid}")]
            sizes = [f"{len(a.content) / 1e3:.1f} kB ({a.num_bytes_downloaded / 1e3:.1f} kB on the wire)"
                     for a in answers]
            print(f"the page's two API answers: {sizes[0]} and {sizes[1]}")
            runs = [run_once(url, token, f"/review/session.html?id={sid}") for _ in range(args.runs)]
        finally:
            proc.terminate()
            proc.wait(timeout=30)
    report("session review page", runs)
    naive = 4_815_814 * 8 / 2_000_000  # the full plotly.min.js sent uncompressed, as before issue 13
    print(f"  (the naive way, the full plotly.min.js uncompressed: {naive:.1f} s for it alone; "
          f"first load / that = {statistics.median(r['first'][0] for r in runs) / naive:.2f})")


if __name__ == "__main__":
    main()
