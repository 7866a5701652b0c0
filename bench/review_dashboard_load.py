"""History dashboard and history report load at 2 Mbit/s and 150 ms round trip, and the gzip level.

The same measurement as bench/review_first_load.py (its server, emulated link and runs: first
load, repeat visit once the service worker controls the page, offline), on the review pages
that read the calibration history: the dashboard with one instrument picked
(``/review/index.html?instrument_id=3``: verdicts, control charts, the personal-equation and
change charts, campaign, expiry and session tables) and that instrument's printable report
(``/review/report.html?instrument_id=3``: every series' chart and every number as tables).
The history is tests/api/synthetic_history.py's (``--sessions`` over 10 years, 12 instruments,
24 observers; the default 5,000 is bench/history.py's), written into the server's SQLite
database before it starts. Each page asks five history answers for the instrument (summary,
pointing, personal equation, campaigns, expiry) besides the facets and the signed-in account.

Printed first: the size of each of those answers and of the largest one
(``GET /api/v1/history/pointing``, all instruments), plain and as the server sends it to a
client that accepts gzip, and for that largest answer gzip's size and CPU time at
compresslevel 1–9 (zlib, best of 5, this process): the level the server uses
(:data:`starcal.api.compress.COMPRESSLEVEL`) is chosen from that table. Then per page the
medians of ``--runs`` runs, each run, and the repeat visit's requests answered by the network
(the page's data requests only, no static file).

    python bench/review_dashboard_load.py [--runs 3] [--sessions 5000] [--levels-only]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import zlib
from pathlib import Path

import httpx
from review_first_load import PASSWORD, report, run_once, start_server
from timing import best

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests" / "api"))

import synthetic_history as synth  # noqa: E402
from starcal.db.migrate import upgrade  # noqa: E402
from starcal.db.session import Database  # noqa: E402

INSTRUMENT = 3  # ~420 sessions of 5,000, with specification limits (synthetic_history.LIMITS)
PAGES = [
    ("history dashboard, one instrument", f"/review/index.html?instrument_id={INSTRUMENT}",
     "#view .js-plotly-plot .main-svg"),
    ("history report, one instrument", f"/review/report.html?instrument_id={INSTRUMENT}",
     "#report .js-plotly-plot .main-svg"),
]
ANSWERS = ["summary", "pointing", "personal-equation", "campaigns", "expiry"]


def build_history(data_dir: Path, n_sessions: int) -> None:
    """The server's database (``STARCAL_DATA_DIR``/starcal.sqlite3), migrated, with the history."""
    url = f"sqlite:///{(data_dir / 'starcal.sqlite3').resolve()}"
    upgrade(url)
    db = Database(url)
    synth.build(db.engine, n_sessions=n_sessions)
    db.dispose()


def sizes(url: str, headers: dict) -> bytes:
    """Print each history answer's size plain and on the wire; the largest answer's plain body."""
    print("history answers (plain / as sent to a client that accepts gzip):")
    paths = [f"/api/v1/history/{name}?instrument_id={INSTRUMENT}" for name in ANSWERS]
    paths += ["/api/v1/history/facets", "/api/v1/history/pointing"]
    largest = b""
    for path in paths:
        plain = httpx.get(f"{url}{path}", headers={**headers, "Accept-Encoding": "identity"}, timeout=120)
        packed = httpx.get(f"{url}{path}", headers={**headers, "Accept-Encoding": "gzip"}, timeout=120)
        plain.raise_for_status()
        enc = packed.headers.get("content-encoding", "none")
        print(f"  {path:58s} {len(plain.content) / 1e3:9.1f} kB  {packed.num_bytes_downloaded / 1e3:9.1f} kB"
              f"  ({enc}; {len(plain.content) * 8 / 2e6:5.2f} s plain at 2 Mbit/s)")
        if len(plain.content) > len(largest):
            largest = plain.content
    return largest


def levels(body: bytes, repeat: int = 5) -> None:
    """gzip size and CPU time of ``body`` at each compresslevel (the server's choice: COMPRESSLEVEL)."""
    from starcal.api.compress import COMPRESSLEVEL

    print(f"gzip of the largest answer ({len(body) / 1e6:.2f} MB), best of {repeat}; the server uses "
          f"level {COMPRESSLEVEL}:")
    print(f"  {'level':>5s} {'kB':>8s} {'ratio':>6s} {'CPU ms':>7s} {'s at 2 Mbit/s':>14s} {'total s':>8s}")
    for level in range(1, 10):
        def gz(level=level) -> bytes:
            c = zlib.compressobj(level, zlib.DEFLATED, 16 + zlib.MAX_WBITS)
            return c.compress(body) + c.flush()
        secs, out = best(gz, repeat)
        wire = len(out) * 8 / 2e6
        print(f"  {level:5d} {len(out) / 1e3:8.1f} {len(body) / len(out):6.1f} {secs * 1e3:7.1f} "
              f"{wire:14.2f} {wire + secs:8.2f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--sessions", type=int, default=5000)
    ap.add_argument("--levels-only", action="store_true",
                    help="the answers' sizes and gzip levels only, no browser")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as data:
        build_history(Path(data), args.sessions)
        proc, url = start_server(Path(data))
        try:
            form = {"username": "admin", "password": PASSWORD}
            token = httpx.post(f"{url}/api/v1/auth/token", data=form).json()["access_token"]
            largest = sizes(url, {"Authorization": f"Bearer {token}"})
            levels(largest)
            results = [] if args.levels_only else [
                (title, [run_once(url, token, path, drawn) for _ in range(args.runs)])
                for title, path, drawn in PAGES]
        finally:
            proc.terminate()
            proc.wait(timeout=30)
    for title, runs in results:
        report(title, runs)


if __name__ == "__main__":
    main()
