"""Pointing models on the session review page, in Chromium.

- Time angle: a supervisor keeps the page's fit as the instrument's pointing model (POST
  /api/v1/instruments/{id}/pointing-models {name, fit}); the list of stored models shows it at
  once, and the stored terms are exactly those of an independent POST /api/v1/pointing/fit of
  the same session. Observers get no store control (and the server answers them 403); a
  session without an instrument says why nothing can be stored.
- Arc length, research mode (options.fit_pointing_terms): the page's table of terms fitted to
  the arc residuals carries the report's numbers, AN and AW listed as unobservable with their
  reasons; the stored model the readings were corrected by is named with Δ before / after.
- The printable report has the same sections; zh-CN renders them with no untranslated keys.
"""

from __future__ import annotations

import httpx
import pytest
from e2e_support import pdf_text
from review_seed import ARC_FIT_TERMS, pointing_seeded_once, seeded_once, sign_in

DESK = {"width": 1280, "height": 1000}


@pytest.fixture
def seeded(server_url, api_client, make_user, api_token):
    return seeded_once(server_url, api_client, make_user, api_token)


@pytest.fixture
def pm_seeded(server_url, api_client, seeded, api_token):
    return pointing_seeded_once(server_url, api_client, seeded, api_token)


def _signed(x: float, digits: int = 2) -> str:
    return f"{x:+.{digits}f}" if x > 0 else f"{x:.{digits}f}"


def test_supervisor_stores_fit_as_instrument_model(new_context, seeded, api_client, test_output):
    sid = seeded.ta_session
    iid = seeded.instrument_id
    session = api_client.get(f"/api/v1/sessions/{sid}").json()
    serial = api_client.get(f"/api/v1/instruments/{iid}").json()["serial"]
    before = {m["id"] for m in api_client.get(f"/api/v1/instruments/{iid}/pointing-models").json()}
    page = new_context(viewport=DESK).new_page()
    sign_in(page, f"/review/session.html?id={sid}", seeded.supervisor)
    page.wait_for_selector("#pm-models-table, #pm-models-none")
    prefill = page.locator("#pm-store-name").input_value()
    assert serial in prefill and session["started_at"][:10] in prefill and "6 terms" in prefill
    name = f"{prefill} (e2e)"
    page.fill("#pm-store-name", name)
    url = f"/api/v1/instruments/{iid}/pointing-models"
    with page.expect_request(lambda r: r.method == "POST" and r.url.endswith(url)) as sent:
        page.click("#pm-store")
    page.wait_for_selector("#pm-store-msg[data-model-id]")
    mid = int(page.get_attribute("#pm-store-msg", "data-model-id"))
    assert mid not in before
    row = page.locator(f"#pm-models-table tbody tr[data-id='{mid}']")
    row.wait_for()
    # newest first: the model just stored heads the list, without reloading the page
    assert page.locator("#pm-models-table tbody tr").first.get_attribute("data-id") == str(mid)
    assert page.locator("#pm-models-table tbody tr").count() == len(before) + 1

    # independent check: the server's fit of the same session, asked for over the API
    fit = api_client.post("/api/v1/pointing/fit", json={"session_id": sid}).json()
    assert sent.value.post_data_json["name"] == name
    assert sent.value.post_data_json["fit"]["terms"] == fit["terms"]
    models = api_client.get(url).json()
    assert models[0]["id"] == mid
    stored = models[0]
    assert stored["name"] == name and stored["instrument_id"] == iid
    assert stored["terms"] == fit["terms"]  # exactly: the page sent the fit it was given
    assert stored["errors"] == fit["errors"]
    assert stored["n_points"] == fit["n"] and stored["sky_rms_arcsec"] == fit["sky_rms_arcsec"]
    assert stored["source"] == f"session {sid}"
    assert api_client.get(f"/api/v1/pointing-models/{mid}").json()["fit_report"]["terms"] == fit["terms"]

    text = row.inner_text()
    assert name in text and f"session {sid}" in text and f"{fit['sky_rms_arcsec']:.2f}″" in text
    for k, v in fit["terms"].items():
        assert f"{k} {_signed(v)}″ ± {fit['errors'][k]:.2f}″" in text
    # the page's own term table shows the same fit
    shown = page.locator("#pm-terms-table tbody tr").all_inner_texts()
    assert [s.split()[0] for s in shown] == list(fit["terms"])
    page.locator("#pm-models").screenshot(path=str(test_output / "review-pointing-model-stored-list.png"))
    page.screenshot(path=str(test_output / "review-pointing-model-stored.png"), full_page=True)


def test_observer_sees_no_store_control(new_context, seeded, server_url, api_token, test_output):
    sid = seeded.ta_session
    page = new_context(viewport=DESK).new_page()
    sign_in(page, f"/review/session.html?id={sid}", seeded.observer)
    page.wait_for_selector("#pm-models-table, #pm-models-none")
    assert page.locator("#pm-terms-table").is_visible()  # the fit itself is shown to everyone
    assert page.locator("#pm-store").count() == 0 and page.locator("#pm-store-name").count() == 0
    assert page.locator("#pm-store-box").count() == 0
    page.screenshot(path=str(test_output / "review-pointing-model-observer.png"), full_page=True)
    # and the server refuses the observer whatever the page shows
    h = {"Authorization": f"Bearer {api_token(*seeded.observer)}"}
    fit = httpx.post(f"{server_url}/api/v1/pointing/fit", json={"session_id": sid}, headers=h, timeout=60)
    assert fit.status_code == 200, fit.text
    r = httpx.post(f"{server_url}/api/v1/instruments/{seeded.instrument_id}/pointing-models",
                   json={"name": "mine", "fit": fit.json()}, headers=h, timeout=60)
    assert r.status_code == 403, r.text


def test_session_without_instrument_cannot_store(new_context, seeded, pm_seeded):
    page = new_context(viewport=DESK).new_page()
    sign_in(page, f"/review/session.html?id={pm_seeded.ta_no_instrument}", seeded.supervisor)
    page.wait_for_selector("#pm-terms-table")
    assert page.locator("#pm-no-instrument").is_visible()
    assert "names no instrument" in page.locator("#pm-no-instrument").inner_text()
    assert page.locator("#pm-store").count() == 0


def _check_research_tables(page, pm_seeded):
    report = pm_seeded.arc_report
    pf = report["pointing_fit"]
    assert set(pf["unobservable"]) >= {"AN", "AW"}
    assert set(pf["terms"]) | set(pf["unobservable"]) == set(ARC_FIT_TERMS)
    rows = page.locator("#af-terms-table tbody tr")
    assert rows.count() == len(ARC_FIT_TERMS)
    for k, v in pf["terms"].items():
        cells = page.locator(f"#af-terms-table tr.fitted[data-term='{k}'] td").all_inner_texts()
        assert cells[0] == k
        assert cells[1] == f"{v:.3f}" and cells[2] == f"{pf['errors'][k]:.3f}"
        assert cells[3] == f"{pf['leverage'][k]:.3f}"
    for k in pf["unobservable"]:
        row = page.locator(f"#af-terms-table tr.unobservable[data-term='{k}']")
        text = row.inner_text()
        assert "unobservable" in text and pf["unobservable_reasons"][k] in text
        assert row.locator("td").nth(1).inner_text() == "—"
    assert page.locator("#af-rms-before").inner_text() == f"{pf['rms_before_arcsec']:.2f}″"
    assert page.locator("#af-rms-after").inner_text() == f"{pf['rms_after_arcsec']:.2f}″"
    assert page.locator("#af-condition").inner_text() == f"{pf['condition_number']:.1f}"
    warnings = page.locator("#af-warnings li").all_inner_texts()
    assert warnings == pf["warnings"]
    # CA and NPAE are hard to tell apart from arcs: the page names the pair beyond the limit
    strong = sorted({tuple(sorted((a, b))) for a, row in pf["correlations"].items() for b, r in row.items()
                     if abs(r) > pf["settings"]["correlation_limit"]})
    if strong:
        shown = page.locator("#af-correlations").inner_text()
        for a, b in strong:
            assert a in shown and b in shown
    else:
        assert page.locator("#af-correlations").count() == 0
    # the stored model the readings were corrected by, and what it explains
    used = report["pointing_model"]
    assert used["stored_model"]["id"] == pm_seeded.model_id
    assert page.locator("#pointing-model-used").get_attribute("data-model-id") == str(pm_seeded.model_id)
    assert page.locator("#pmu-model").inner_text() == f"{pm_seeded.model_name} (#{pm_seeded.model_id})"
    key = "pointing_error_arcsec"
    assert page.locator("#pmu-before").inner_text() == f"{used['before'][key]:.2f}″"
    assert page.locator("#pmu-after").inner_text() == f"{used['after'][key]:.2f}″"
    assert page.locator("#pmu-explained").inner_text() == f"{used['explained_arcsec'][key]:.2f}″"
    for k, v in pm_seeded.model_terms.items():
        assert f"{k} {_signed(v)}″" in page.locator("#pmu-terms").inner_text()


def test_arc_research_mode_table(new_context, seeded, pm_seeded, api_client, test_output):
    sid = pm_seeded.arc_session
    # the page shows the newest stored reduction: the one the seed made
    stored = api_client.get(f"/api/v1/review/sessions/{sid}").json()["reduction"]["report"]
    assert stored["pointing_fit"]["terms"] == pm_seeded.arc_report["pointing_fit"]["terms"]
    page = new_context(viewport=DESK).new_page()
    sign_in(page, f"/review/session.html?id={sid}", seeded.supervisor)
    page.wait_for_selector("#arc-pointing-fit")
    title = page.locator("#arc-pointing-fit h2").inner_text()
    assert title == "Pointing terms from arc residuals (research mode)"
    _check_research_tables(page, pm_seeded)
    page.locator("#arc-pointing-fit").screenshot(path=str(test_output / "review-arc-research-section.png"))
    page.screenshot(path=str(test_output / "review-arc-research.png"), full_page=True)


def test_arc_research_mode_in_printed_report(new_context, seeded, pm_seeded, test_output):
    page = new_context(viewport={"width": 1100, "height": 1400}).new_page()
    sign_in(page, f"/review/report.html?session={pm_seeded.arc_session}", seeded.supervisor)
    _check_research_tables(page, pm_seeded)
    page.emulate_media(media="print")
    assert page.locator("#af-terms-table").is_visible() and page.locator("#pointing-model-used").is_visible()
    assert not page.locator("header.bar").is_visible()
    page.screenshot(path=str(test_output / "review-arc-research-report-print.png"), full_page=True)
    pdf = page.pdf(path=str(test_output / "review-arc-research-report.pdf"), format="A4",
                   print_background=True)
    text, _ = pdf_text(pdf)
    assert "Pointing terms from arc residuals" in text and pm_seeded.model_name in text
    for k, v in pm_seeded.arc_report["pointing_fit"]["terms"].items():
        assert f"{v:.3f}" in text, k


def test_pointing_model_sections_in_chinese(new_context, seeded, pm_seeded, test_output):
    page = new_context(viewport=DESK, locale="zh-CN").new_page()
    sign_in(page, f"/review/session.html?id={seeded.ta_session}", seeded.supervisor)
    page.wait_for_selector("#pm-models-table, #pm-models-none")
    assert page.locator("#pm-store").inner_text() == "保存为本仪器的指向模型"
    assert "本仪器已保存的指向模型" in page.locator("#pm-models h3").inner_text()
    assert "项" in page.locator("#pm-store-name").input_value()
    missing = page.evaluate("() => window.starcalI18n.missingKeys()")
    assert [k for k in missing if "review." in k] == []
    page.screenshot(path=str(test_output / "review-pointing-model-zh-CN.png"), full_page=True)

    page.goto(f"/review/session.html?id={pm_seeded.arc_session}")
    page.wait_for_selector("body[data-ready='1'] #arc-pointing-fit")
    assert page.locator("#arc-pointing-fit h2").inner_text() == "由角距残差拟合的指向模型项（研究模式）"
    assert page.locator("#pointing-model-used h2").inner_text() == "读数所用的指向模型"
    for k in ("AN", "AW"):
        assert "不可观测" in page.locator(f"#af-terms-table tr[data-term='{k}']").inner_text()
    missing = page.evaluate("() => window.starcalI18n.missingKeys()")
    assert [k for k in missing if "review." in k] == []
    untranslated = page.evaluate("() => window.starcalI18n.untranslatedKeys('zh-CN')")
    assert [k for k in untranslated if k.startswith("review.")] == []
    page.screenshot(path=str(test_output / "review-arc-research-zh-CN.png"), full_page=True)
