"""The printable reports in Chromium: print to PDF (page.pdf, print media) and read the PDF's
text back: instrument, observer, site, method, the numbers, the rule checks and provenance
(catalog, Earth orientation, software and reduction version) are in it."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from e2e_support import pdf_text
from review_seed import seeded_once, sign_in

ENUMS_JS = Path(__file__).resolve().parents[2] / "frontend" / "enums.js"


def rule_words(rule_id: str) -> str:
    """The English words frontend/enums.js gives a rule id (the report shows words, not ids)."""
    m = re.search(rf"^\s*{re.escape(rule_id)}: \[\"([^\"]+)\"", ENUMS_JS.read_text("utf-8"), re.M)
    assert m, f"no words for rule {rule_id!r} in frontend/enums.js"
    return m.group(1)


@pytest.fixture
def seeded(server_url, api_client, make_user, api_token):
    return seeded_once(server_url, api_client, make_user, api_token)

def _pdf_text(page, path) -> tuple[str, int]:
    page.emulate_media(media="print")
    pdf = page.pdf(path=str(path), format="A4", print_background=True)
    return pdf_text(pdf)


def test_session_report_prints_with_the_numbers(new_context, seeded, api_client, test_output):
    sid = seeded.ea_sessions[2]
    report = seeded.reports[sid]
    page = new_context(viewport={"width": 1100, "height": 1400}).new_page()
    sign_in(page, f"/review/report.html?session={sid}", seeded.supervisor)
    # the print stylesheet hides the page chrome
    page.emulate_media(media="print")
    assert not page.locator("header.bar").is_visible()
    assert page.locator("#chart-ea-stars .main-svg").count() >= 1
    page.screenshot(path=str(test_output / "review-report-session-print.png"), full_page=True)
    text, n_pages = _pdf_text(page, test_output / "review-report-session.pdf")
    assert n_pages >= 2
    serial = api_client.get(f"/api/v1/instruments/{seeded.instrument_id}").json()["serial"]
    for needle in (serial, seeded.observer[0], "Review site", "equal altitude",
                   f"{report['personal_equation_s']:.3f} s", f"{report['sigma_personal_equation_s']:.3f} s",
                   f"{report['latitude_deg']:.7f}", f"{report['unit_weight_rms_arcsec']:.2f}",
                   "GB/T 17943-2000", "hipparcos2", "Reduction version", "v1", "0.1.0",
                   "approved — checked", "Rule checks", "Approved record",
                   api_client.get(f"/api/v1/sessions/{sid}").json()["approved_report_sha256"][:16]):
        assert needle in text, f"{needle!r} not in the printed report"
    flat = " ".join(text.split())
    for check in report["checks"][:5]:
        assert rule_words(check["rule"]) in flat and check["rule"] not in text
    prov = report["provenance"]
    eop_source = prov.get("eop", {}).get("source") or ""
    assert eop_source.split()[0] in text


def test_arc_session_and_instrument_history_reports(new_context, seeded, test_output):
    page = new_context(viewport={"width": 1100, "height": 1400}).new_page()
    sid = seeded.arc_sessions[1]
    report = seeded.reports[sid]
    sign_in(page, f"/review/report.html?session={sid}", seeded.supervisor)
    text, _ = _pdf_text(page, test_output / "review-report-arc.pdf")
    assert f"{report['pointing_error_arcsec']:.2f}″" in text and f"{report['sigma_arcsec']:.2f}″" in text
    assert "arc length" in text and report["mode"] in text  # the words of frontend/enums.js

    page.goto(f"/review/report.html?instrument_id={seeded.instrument_id}")
    page.wait_for_selector("body[data-ready='1']")
    text, _ = _pdf_text(page, test_output / "review-report-instrument.pdf")
    pe = [seeded.reports[s]["personal_equation_s"] for s in seeded.ea_sessions]
    assert "Instrument calibration report" in text and "Verdict" in text
    for v in pe:
        assert f"{v:.3f}" in text
    assert f"{pe[2] - pe[1]:.3f}" in text  # the campaign's pre/post change
    assert "±0.08" in text  # grade 2 change band
    page.screenshot(path=str(test_output / "review-report-instrument-print.png"), full_page=True)
