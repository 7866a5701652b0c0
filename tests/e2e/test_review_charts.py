"""The review pages in Chromium: the plotly graph divs hold the traces and points the stored
reports imply, the history charts carry the numbers and control limits of the seeded sessions,
exclusions show their reasons, and the pages render in zh-CN without untranslated keys."""

from __future__ import annotations

import re
import statistics

import numpy as np
import pytest
from review_seed import plot_data, seeded_once, sign_in


@pytest.fixture
def seeded(server_url, api_client, make_user, api_token):
    return seeded_once(server_url, api_client, make_user, api_token)


DESK = {"width": 1280, "height": 1000}


def _flagged(pair) -> bool:
    return bool(pair.get("rejected") or pair.get("excluded") or pair.get("within_tolerance") is False)


def test_arc_length_session_charts(new_context, seeded, test_output):
    page = new_context(viewport=DESK).new_page()
    sid = seeded.arc_sessions[0]
    report = seeded.reports[sid]
    sign_in(page, f"/review/session.html?id={sid}", seeded.observer)
    pairs = report["pairs"]
    n_flagged = sum(_flagged(p) for p in pairs)
    for div in ("chart-arc-az", "chart-arc-el", "chart-arc-time"):
        traces = plot_data(page, div)
        assert len(traces) == 2
        assert len(traces[0]["y"]) == len(pairs) - n_flagged
        assert len(traces[1]["y"]) == n_flagged
        got = sorted(traces[0]["y"] + traces[1]["y"])
        np.testing.assert_allclose(got, sorted(p["residual_arcsec"] for p in pairs), rtol=0, atol=1e-9)
    # the azimuth chart places each pair at its star sighting's azimuth
    sightings = page.evaluate("() => Array.from(document.querySelectorAll('#sightings-table tbody tr'))"
                              ".map(r => Number(r.children[3].textContent))")
    star_az = sorted(round(sightings[p["star_sightings"][0]], 3) for p in pairs)
    az = plot_data(page, "chart-arc-az")
    np.testing.assert_allclose(sorted(az[0]["x"] + az[1]["x"]), star_az, atol=1e-3)
    assert page.locator("#res-delta").inner_text().startswith(f"{report['pointing_error_arcsec']:.2f}")
    excluded = page.locator("#sightings-table tr.excluded")
    assert excluded.count() == 1
    assert seeded.excluded_reason in excluded.inner_text()
    assert "exclude" in page.locator("#audit-table").inner_text()
    page.screenshot(path=str(test_output / "review-session-arc.png"), full_page=True)


def sky_xy(az_deg: list[float], el_deg: list[float]) -> tuple[np.ndarray, np.ndarray]:
    """Where a sky plot puts (azimuth, elevation): radius 90° − E, azimuth clockwise from north (up)."""
    r = 90.0 - np.asarray(el_deg)
    a = np.radians(az_deg)
    return r * np.sin(a), r * np.cos(a)


def test_time_angle_and_equal_altitude_charts(new_context, seeded, api_client, test_output):
    page = new_context(viewport=DESK).new_page()
    sid = seeded.ta_session
    rows = seeded.reports[sid]["sightings"]
    sign_in(page, f"/review/session.html?id={sid}", seeded.observer)
    for div in ("chart-ta-az", "chart-ta-el"):
        traces = plot_data(page, div)
        assert [t["name"] for t in traces] == ["ΔA·cosE", "ΔE"]
        np.testing.assert_allclose(traces[0]["y"], [r["daz_cos_el_arcsec"] for r in rows])
        np.testing.assert_allclose(traces[1]["y"], [r["del_arcsec"] for r in rows])
    compass = plot_data(page, "chart-ta-compass")
    # a sky plot on cartesian axes (plotly's basic bundle): zenith at 0, north up, east right
    assert len(compass) == 2 and compass[0]["type"] == "scatter"
    x, y = sky_xy([r["azimuth_deg"] for r in rows], [r["elevation_deg"] for r in rows])
    np.testing.assert_allclose(compass[0]["x"], x, atol=1e-9)
    np.testing.assert_allclose(compass[0]["y"], y, atol=1e-9)
    # the pointing-model section: the server's fit of this session, before and after on the sky
    fit = api_client.post("/api/v1/pointing/fit", json={"session_id": sid}).json()
    sky = plot_data(page, "chart-pm-sky")
    assert len(sky) == 2
    before = fit["residuals_before"]
    after = fit["residuals"]
    x, _ = sky_xy([r["azimuth_deg"] for r in before], [r["elevation_deg"] for r in before])
    np.testing.assert_allclose(sky[0]["x"], x, atol=1e-9)
    _, y = sky_xy([r["azimuth_deg"] for r in after], [r["elevation_deg"] for r in after])
    np.testing.assert_allclose(sky[1]["y"], y, atol=1e-9)
    assert len(sky[1]["y"]) == fit["n"]
    terms = plot_data(page, "chart-pm-terms")
    assert terms[0]["x"] == list(fit["terms"]) and len(terms[0]["x"]) == 6
    np.testing.assert_allclose(terms[0]["y"], list(fit["terms"].values()))
    assert f"{fit['sky_rms_arcsec']:.2f}″ rms" in page.locator("#pm-rms").inner_text()
    page.screenshot(path=str(test_output / "review-session-time-angle.png"), full_page=True)

    sid = seeded.ea_sessions[0]
    report = seeded.reports[sid]
    page.goto(f"/review/session.html?id={sid}")
    page.wait_for_selector("body[data-ready='1']")
    stars = plot_data(page, "chart-ea-stars")
    assert len(stars) == len(report["groups"])
    for trace, group in zip(stars, report["groups"], strict=True):
        assert len(trace["y"]) == len(group["stars"])
        np.testing.assert_allclose(trace["y"], [s["mean_residual_arcsec"] for s in group["stars"]])
    quads = plot_data(page, "chart-ea-quadrants")
    assert [q["name"] for q in quads] == ["NE", "SE", "SW", "NW"]
    assert [q["y"][0] for q in quads] == [report["groups"][0]["stars_per_quadrant"][k]
                                          for k in ("NE", "SE", "SW", "NW")]
    dev = plot_data(page, "chart-ea-groups")
    assert len(dev) == 2
    np.testing.assert_allclose(dev[0]["y"], [d["longitude_s"] for d in report["point"]["deviations"]])
    n_checks = len(report["checks"])
    assert page.locator("#checks-table tbody tr").count() == n_checks
    n_failed = sum(not c["passed"] for c in report["checks"])
    assert page.locator("#checks-table tbody tr.rejected").count() == n_failed
    assert page.locator("#res-pe").inner_text().startswith(f"{report['personal_equation_s']:.3f}")
    page.screenshot(path=str(test_output / "review-session-equal-altitude.png"), full_page=True)


def test_history_dashboard_two_clicks(new_context, seeded, api_client, test_output):
    page = new_context(viewport=DESK).new_page()
    sign_in(page, "/review/index.html", seeded.supervisor)
    # the landing page lists the calibrations that lapse soon (or have), across the fleet
    assert seeded.observer[0] in page.locator("#expiry-table").inner_text()
    page.click(f"#pick-instrument button[data-id='{seeded.instrument_id}']")  # click 1
    page.wait_for_selector("body[data-ready='1'] #verdict")
    started = {s: api_client.get(f"/api/v1/sessions/{s}").json()["started_at"] for s in seeded.arc_sessions}
    in_time_order = sorted(seeded.arc_sessions, key=lambda s: started[s])
    delta = np.array([seeded.reports[s]["pointing_error_arcsec"] for s in in_time_order])
    traces = plot_data(page, f"chart-pointing-{seeded.instrument_id}-arc_delta")
    assert len(traces) == 4  # values, centre, ±2σ̂, ±3σ̂
    np.testing.assert_allclose(traces[0]["y"], delta)
    # the control limits: median and 1.4826·MAD of the approved nights (statistics module)
    approved = [seeded.reports[s]["pointing_error_arcsec"] for s in in_time_order
                if api_client.get(f"/api/v1/sessions/{s}").json()["status"] == "approved"]
    med = statistics.median(approved)
    sd = 1.482602218505602 * statistics.median([abs(x - med) for x in approved])
    np.testing.assert_allclose(traces[1]["y"], [med] * 2)
    hi2, lo2 = traces[2]["y"][0], traces[2]["y"][3]
    assert hi2 == pytest.approx(med + 2 * sd) and lo2 == pytest.approx(med - 2 * sd)
    assert traces[3]["y"][0] == pytest.approx(med + 3 * sd)
    assert page.locator("#verdict-control").get_attribute("data-ok") == "null"  # < 8 approved nights

    pe = np.array([seeded.reports[s]["personal_equation_s"] for s in seeded.ea_sessions])
    pe_traces = plot_data(page, "chart-pe")
    np.testing.assert_allclose(pe_traces[0]["y"], pe)
    change = plot_data(page, "chart-change")
    np.testing.assert_allclose(change[0]["y"], np.diff(pe), atol=1e-9)
    assert change[1]["y"][0] == pytest.approx(0.08)  # grade 2 band of the rule set
    camp = page.locator("#campaigns-table tbody tr")
    assert camp.count() == 1
    assert f"{pe[2] - pe[1]:.3f}" in camp.inner_text()
    assert page.locator("#expiry-table tbody tr").count() == 1
    verdict = page.locator("#verdict")
    assert verdict.get_attribute("data-ok") in ("true", "false")
    # the newest calibration is 350 days old: it lapses within the 30-day warning window
    assert re.search(r"expires in 1[56] days", page.locator("#warnings").inner_text())
    assert "expiring" in page.locator("#expiry-table").inner_text()
    page.screenshot(path=str(test_output / "review-dashboard-instrument.png"), full_page=True)

    page.click(f"#pick-observer button[data-id='{seeded.observer_id}']")
    page.wait_for_selector("body[data-ready='1'] #verdict")
    assert "observer_id" in page.url
    np.testing.assert_allclose(plot_data(page, "chart-pe")[0]["y"], pe)
    page.screenshot(path=str(test_output / "review-dashboard-observer.png"), full_page=True)


def test_review_pages_in_chinese(new_context, seeded, test_output):
    page = new_context(viewport=DESK, locale="zh-CN").new_page()
    sign_in(page, f"/review/index.html?instrument_id={seeded.instrument_id}", seeded.supervisor)
    assert page.locator("h1").first.inner_text() == "标定历史"
    assert re.search(r"标定将于 1[56] 天后到期", page.locator("#warnings").inner_text())
    sid = seeded.ea_sessions[1]
    page.goto(f"/review/session.html?id={sid}")
    page.wait_for_selector("body[data-ready='1']")
    assert "规范检核" in page.inner_text("main")
    missing = page.evaluate("() => window.starcalI18n.missingKeys()")
    assert [k for k in missing if "review." in k] == []
    untranslated = page.evaluate("() => window.starcalI18n.untranslatedKeys('zh-CN')")
    assert [k for k in untranslated if k.startswith("review.")] == []
    page.screenshot(path=str(test_output / "review-session-zh-CN.png"), full_page=True)
