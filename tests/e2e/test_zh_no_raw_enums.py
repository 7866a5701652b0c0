"""No raw enum value in the zh-CN interface: the tablet's set-up and Sessions views, the review
dashboard (charts included), a session page with its audit table (an exclusion, a reduction,
status changes) and the printable report are read in zh-CN, and their visible text (and the
text plotly draws in the charts: axis dates, legends) must not carry a server value as it is
("arc_length", "approved", "compensated", "status:submitted", "create"...) nor an English
month name. The same walk in English does see the words, so the check can fail."""

from __future__ import annotations

import re

import pytest
from e2e_support import ADMIN_PASSWORD, LANDSCAPE
from field_ui import login
from review_seed import seeded_once, sign_in

pytestmark = pytest.mark.browser

RAW = re.compile(
    r"\b(arc_length|time_angle|equal_altitude|draft|submitted|approved|returned|compensated|classic"
    r"|create|update|exclude|include|status:\w+|four-eyes-override|sessions|sightings|reductions"
    r"|bracketed|preceding|following|observer|supervisor|admin)\b"
    r"|\b(Jan|Feb|Mar|Apr|May|Jun|Jul|Aug|Sep|Oct|Nov|Dec)\b")


def _visible(page, names: list[str]) -> str:
    """The page's visible text and the text of its plotly charts, account names left out."""
    charts = page.locator(".js-plotly-plot svg text").all_text_contents()
    text = page.inner_text("body") + "\n" + "\n".join(charts)
    for name in sorted(names, key=len, reverse=True):
        text = text.replace(name, "«name»")
    return text


def _raw_tokens(page, names: list[str]) -> list[str]:
    text = _visible(page, names)
    return sorted({m.group(0) for m in RAW.finditer(text)})


def _free_text(api_client, seeded) -> list[str]:
    """What people wrote (account names, review comments of any test), left out of the check."""
    comments = [s["review_comment"] for s in api_client.get("/api/v1/sessions?limit=500").json()
                if s.get("review_comment")]
    users = [u["username"] for u in api_client.get("/api/v1/users").json()]  # other tests' accounts too
    return [seeded.observer[0], seeded.supervisor[0], *users, *comments]


def _walk(page, seeded, names: list[str], lang: str, test_output) -> dict[str, list[str]]:
    q = f"lang={lang}"
    found = {}
    sign_in(page, f"/review/index.html?{q}", seeded.supervisor)
    page.click(f"#pick-instrument button[data-id='{seeded.instrument_id}']")
    page.wait_for_selector("body[data-ready='1'] #verdict")
    page.wait_for_selector(".js-plotly-plot")
    page.wait_for_selector("#sessions-table")
    found["dashboard"] = _raw_tokens(page, names)
    page.screenshot(path=str(test_output / f"enums-{lang}-dashboard.png"), full_page=True)
    for sid in (seeded.arc_sessions[0], seeded.ta_session, seeded.ea_sessions[-1]):
        sign_in(page, f"/review/session.html?id={sid}&{q}", seeded.supervisor)
        page.wait_for_selector("#audit-table")
        page.wait_for_selector(".js-plotly-plot")
        found[f"session {sid}"] = _raw_tokens(page, names)
    page.screenshot(path=str(test_output / f"enums-{lang}-session.png"), full_page=True)
    sign_in(page, f"/review/report.html?session={seeded.arc_sessions[0]}&{q}", seeded.supervisor)
    found["report"] = _raw_tokens(page, names)
    page.screenshot(path=str(test_output / f"enums-{lang}-report.png"), full_page=True)
    return found


def test_zh_cn_pages_show_no_raw_enum_values(new_context, server_url, api_client, make_user, api_token,
                                             test_output):
    seeded = seeded_once(server_url, api_client, make_user, api_token)
    # the field app in zh-CN: set-up (arc-length mode control) and the Sessions list
    tablet = new_context(viewport=LANDSCAPE, locale="zh-CN").new_page()
    login(tablet, *seeded.observer)  # the observer's sessions: submitted, approved
    tablet.click("#tabs button[data-view=setup]")
    tablet.select_option("#setup-method", "arc_length")
    assert _raw_tokens(tablet, _free_text(api_client, seeded)) == [], "field set-up"
    tablet.click("#tabs button[data-view=sessions]")
    tablet.wait_for_selector("#sessions-table tbody tr")
    assert _raw_tokens(tablet, _free_text(api_client, seeded)) == [], "field sessions"
    tablet.screenshot(path=str(test_output / "enums-zh-CN-field-sessions.png"), full_page=True)

    page = new_context(viewport=LANDSCAPE).new_page()
    english = _walk(page, seeded, _free_text(api_client, seeded), "en", test_output)
    # the English walk sees the words the check looks for (the check can fail)
    seen = {tok for toks in english.values() for tok in toks}
    assert {"approved", "submitted"} <= seen, english
    assert any(RAW.fullmatch(tok) and tok[0].isupper() for tok in seen), english  # a month name
    chinese = _walk(page, seeded, _free_text(api_client, seeded), "zh-CN", test_output)
    assert chinese == {k: [] for k in chinese}, chinese
    assert ADMIN_PASSWORD not in page.inner_text("body")
