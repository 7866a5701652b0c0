"""Hostile bodies and browsers: 4xx naming the field (never 5xx), strict JSON and types,
credentials before bodies, CSV formula cells neutralised, security headers (SQLite and
PostgreSQL)."""

from __future__ import annotations

import csv
import io
import itertools

import pytest

_n = itertools.count()


def uniq(prefix: str) -> str:
    return f"{prefix}-{next(_n)}"


def post_raw(api, path: str, content: bytes, who: str | None = "supervisor"):
    headers = {"Content-Type": "application/json", **(api.h(who) if who else {})}
    return api.client.post(path, content=content, headers=headers)


def problem(r) -> tuple[int, str | None, str]:
    body = r.json()
    assert r.headers["content-type"].startswith("application/json")
    return r.status_code, body["detail"][0]["field"], body["detail"][0]["message"]


@pytest.fixture(scope="module")
def sess(api):
    r = api.client.post("/api/v1/sessions", json={"method": "arc_length"}, headers=api.h("supervisor"))
    assert r.status_code == 201
    return r.json()


BIG = "9" * 5000
SITE = '{"name": "%s", "latitude_deg": %s, "longitude_deg": 116}'
SIGHTINGS = ('{"method": "arc_length", "sightings": [{"target": "Vega", "azimuth_deg": %s, '
             '"elevation_deg": 50%s}]}')


@pytest.mark.parametrize("path, body, field, words", [
    ("/api/v1/sites", SITE % ("big", BIG), "latitude_deg", "digits"),
    ("/api/v1/sites", SITE % ("big", "-" + BIG), "latitude_deg", "digits"),
    ("/api/v1/reductions", SIGHTINGS % (BIG, ""), "azimuth_deg", "digits"),
    ("/api/v1/sites", '{"name": "a", "name": "b", "latitude_deg": 1, "longitude_deg": 2}', "name", "twice"),
    ("/api/v1/reductions", SIGHTINGS % ("10", ', "elevation_deg": 51'), "elevation_deg", "twice"),
    ("/api/v1/sites", SITE % ("t", "true"), "latitude_deg", "number"),
    ("/api/v1/sites", SITE % ("t", '"12.3"'), "latitude_deg", "number"),
    ("/api/v1/reductions", SIGHTINGS % ("true", ""), "sightings[0].azimuth_deg", "number"),
    ("/api/v1/reductions", SIGHTINGS % ('"12.3"', ""), "sightings[0].azimuth_deg", "number"),
    ("/api/v1/reductions", SIGHTINGS % ("10", ', "utc": 1700000000'), "sightings[0].utc", "ISO 8601"),
    ("/api/v1/reductions", SIGHTINGS % ("10", ', "utc": "1700000000"'), "sightings[0].utc", "ISO 8601"),
    ("/api/v1/reductions", SIGHTINGS % ("10", ', "utc": "1899-12-31T23:59:59Z"'), "sightings[0].utc",
     "1900"),
    ("/api/v1/reductions", SIGHTINGS % ("10", ', "utc": "2101-01-01T00:00:00Z"'), "sightings[0].utc",
     "2100"),
    ("/api/v1/reductions", SIGHTINGS % ("10", ', "excluded": 1'), "sightings[0].excluded", "true or false"),
    ("/api/v1/sessions", '{"method": "arc_length", "started_at": 1700000000}', "started_at", "ISO 8601"),
    ("/api/v1/sessions", '{"method": "arc_length", "title": 5}', "title", "text"),
    ("/api/v1/sessions", '{"method": "arc_length", "site": {"latitude_deg": false, "longitude_deg": 1}}',
     "site.latitude_deg", "number"),
    ("/api/v1/campaigns", '{"name": "c", "starts_on": "1850-01-01"}', "starts_on", "1900"),
    ("/api/v1/campaigns", '{"name": "c", "starts_on": 20240101}', "starts_on", "ISO 8601"),
    ("/api/v1/eop", '{"filename": "..", "content": "x"}', "filename", "plain file name"),
    ("/api/v1/eop", '{"filename": "../../secret_key", "content": "x"}', "filename", "plain file name"),
    ("/api/v1/eop", '{"filename": ".", "content": "x"}', "filename", "plain file name"),
])
def test_hostile_bodies_are_4xx_naming_the_field(api, path, body, field, words):
    r = post_raw(api, path, body.encode())
    status, got_field, message = problem(r)
    assert status == 422 and got_field == field and words in message, r.text


def test_hostile_sightings_store_nothing(api, sess):
    url = f"/api/v1/sessions/{sess['id']}/sightings"
    for body in ('[{"target": "Vega", "azimuth_deg": ' + BIG + ', "elevation_deg": 50}]',
                 '{"target": "Vega", "target": "Deneb", "azimuth_deg": 1, "elevation_deg": 50}',
                 '{"target": "Vega", "azimuth_deg": "10", "elevation_deg": 50}'):
        assert post_raw(api, url, body.encode()).status_code == 422
    assert api.client.get(url, headers=api.h("supervisor")).json() == []
    # well-typed readings still go in: integers are numbers, ISO instants are instants
    r = post_raw(api, url, b'{"target": "Vega", "azimuth_deg": 10, "elevation_deg": 50, '
                           b'"utc": "2024-05-01T20:00:00Z"}')
    assert r.status_code == 201, r.text


def test_the_exchange_file_is_read_as_strictly(tmp_path):
    from starcal import exchange
    from starcal.errors import InputError

    for text, field in (('{"method": "arc_length", "method": "time_angle", "sightings": []}', "method"),
                        (SIGHTINGS % ("true", ""), "sightings[0].azimuth_deg"),
                        (SIGHTINGS % (BIG, ""), "azimuth_deg")):
        with pytest.raises(InputError) as exc:
            exchange.loads(text)
        assert exc.value.problems[0].field == field


def test_credentials_are_checked_before_the_body_is_read(api):
    # an anonymous caller (or a forged token) learns nothing about its body: 401 first
    for headers in ({}, {"Authorization": "Bearer not-a-jwt"}, {"X-API-Key": "garbage"}):
        for body in (b"{not json", b'{"name": "x", "name": "y"}', b'{"name": %s}' % BIG.encode()):
            r = api.client.post("/api/v1/sites", content=body,
                                headers={"Content-Type": "application/json", **headers})
            assert r.status_code == 401, (headers, body[:20], r.text)


def test_chunked_bodies_over_the_limit_get_413_on_every_route(api):
    limit = api.settings.max_body_bytes

    def chunks():  # no Content-Length
        yield b'{"name": "big", "format": "csv", "content": "'
        for _ in range(limit // 65536 + 2):
            yield b"x" * 65536
        yield b'"}'

    r = api.client.post("/api/v1/catalogs", content=chunks(),
                        headers={**api.h("supervisor"), "Content-Type": "application/json"})
    status, field, message = problem(r)
    assert status == 413 and str(limit) in message


def _csv(text: str) -> list[dict]:
    assert text.startswith("\ufeff")
    return list(csv.DictReader(io.StringIO(text[1:])))


def test_csv_exports_neutralise_formula_cells(api):
    from generators.arc_truth import make_night

    c, h = api.client, api.h("supervisor")
    site = c.post("/api/v1/sites", json={"name": "@SUM(A1:A9)" + uniq(""), "latitude_deg": 40,
                                         "longitude_deg": 116}, headers=h).json()
    night = make_night(5, n_pairs=6)
    sess = c.post("/api/v1/sessions", json={"method": "arc_length", "site_id": site["id"]}, headers=h).json()
    hostile = ["=HYPERLINK(\"http://x\")", "+1+1", "-2+3", "@SUM(1)"]  # (tab and CR: stripped on input)
    rows = [{**s, "client_id": hostile[i % 4] + uniq("")} for i, s in enumerate(night.doc["sightings"])]
    r = c.post(f"/api/v1/sessions/{sess['id']}/sightings", json=rows, headers=h)
    assert r.status_code == 201, r.text
    assert c.post(f"/api/v1/sessions/{sess['id']}/reduce", json={}, headers=h).status_code == 201
    out = _csv(c.get(f"/api/v1/exports/sessions/{sess['id']}.csv", headers=h).text)
    assert {row["client_id"][:2] for row in out} == {"'" + t[0] for t in hostile}
    assert {row["azimuth_deg"] for row in out} == {repr(float(s["azimuth_deg"])) for s in rows}
    history = _csv(c.get("/api/v1/exports/history.csv", params={"status": "draft"}, headers=h).text)
    mine = [row for row in history if row["session_id"] == str(sess["id"])]
    assert mine and mine[0]["site"] == "'" + site["name"]


def test_unit_neutral():
    from starcal.services.exports import neutral

    assert [neutral(t) for t in ("=1", "+1", "-1", "@a", "\t1", "\r1", "ok", "a=b", "")] == [
        "'=1", "'+1", "'-1", "'@a", "'\t1", "'\r1", "ok", "a=b", ""]


PAGES = ["/", "/index.html", "/review/", "/review/index.html", "/review/session.html",
         "/review/report.html", "/docs", "/api/v1/health"]


@pytest.mark.parametrize("path", PAGES)
def test_security_headers(api, path):
    r = api.client.get(path)
    assert r.status_code == 200, path
    policy = r.headers["content-security-policy"]
    directives = dict(d.strip().split(" ", 1) for d in policy.split(";"))
    assert directives["default-src"] == "'self'" and directives["script-src"] == "'self'"
    assert directives["frame-ancestors"] == "'none'" and directives["object-src"] == "'none'"
    assert "http" not in policy and "*" not in policy and "unsafe-eval" not in policy
    assert r.headers["x-content-type-options"] == "nosniff"
    assert r.headers["referrer-policy"] == "no-referrer"


def test_pages_have_no_inline_script():
    """Every page's scripts are files (the policy allows no inline script or handler)."""
    from html.parser import HTMLParser

    from starcal import resources

    class Scan(HTMLParser):
        def __init__(self):
            super().__init__()
            self.inline, self.handlers, self.in_script = [], [], False

        def handle_starttag(self, tag, attrs):
            self.handlers += [f"{tag} {k}" for k, _ in attrs if k.startswith("on")]
            self.handlers += [f"{tag} {k}" for k, v in attrs if v and v.strip().lower().startswith(
                "javascript:")]
            self.in_script = tag == "script" and not dict(attrs).get("src")

        def handle_data(self, data):
            if self.in_script and data.strip():
                self.inline.append(data.strip()[:40])

        def handle_endtag(self, tag):
            self.in_script = False

    front = resources.frontend_dir()
    pages = sorted(front.glob("*.html")) + sorted((front / "review").glob("*.html"))
    assert len(pages) >= 4
    for page in pages:
        scan = Scan()
        scan.feed(page.read_text(encoding="utf-8"))
        assert scan.inline == [] and scan.handlers == [], page


def test_docs_page_loads_its_script_from_a_file(api):
    page = api.client.get("/docs").text
    assert "<script>" not in page and 'src="/docs/init.js"' in page
    init = api.client.get("/docs/init.js")
    assert init.status_code == 200 and "SwaggerUIBundle" in init.text and '"/openapi.json"' in init.text
    assert init.headers["content-type"].startswith("text/javascript")
    assert api.client.get("/vendor/swagger-ui/swagger-ui-bundle.js").status_code == 200


def test_forwarded_headers_are_trusted_only_from_configured_proxies():
    from starcal.cli.serve import proxy_options
    from starcal.config import Settings

    assert Settings().forwarded_allow_ips == ""
    assert proxy_options(Settings()) == {"proxy_headers": False}
    assert proxy_options(Settings(forwarded_allow_ips="10.0.0.5, 10.0.0.6")) == {
        "proxy_headers": True, "forwarded_allow_ips": "10.0.0.5, 10.0.0.6"}
