"""No raw enum value in the zh-CN interface: the tablet's set-up and Sessions views, the review
dashboard (charts included), a session page with its audit table (an exclusion, a reduction,
status changes) and the printable report are read in zh-CN, and their visible text (and the
text plotly draws in the charts: axis dates, legends) must not carry a server value as it is
("arc_length", "approved", "compensated", "status:submitted", "create"...) nor an English
month name, nor a rule id of a shipped rule set ("personal_equation_change_max"; the ids come
from the backend's rule sets, so a new rule is checked without editing this file). The same walk
in English does see the words, so the check can fail; the rule ids are in the pages (the checks
table's data-rule), so the rule check can fail too."""

from __future__ import annotations

import re

import pytest
from e2e_support import ADMIN_PASSWORD, LANDSCAPE
from field_ui import login
from review_seed import seeded_once, sign_in
from starcal.standards.checker import list_rule_sets, load_rule_set

pytestmark = pytest.mark.browser

RAW = re.compile(
    r"\b(arc_length|time_angle|equal_altitude|draft|submitted|approved|returned|compensated|classic"
    r"|create|update|exclude|include|status:\w+|four-eyes-override|sessions|sightings|reductions"
    r"|bracketed|preceding|following|observer|supervisor|admin)\b"
    r"|\b(Jan|Feb|Mar|Apr|May|Jun|Jul|Aug|Sep|Oct|Nov|Dec)\b")

RULE_IDS = sorted({r.id for s in list_rule_sets() for r in load_rule_set(s["name"], s["grade"]).rules})
RULE = re.compile(r"\b(" + "|".join(map(re.escape, RULE_IDS)) + r")\b")


def _visible(page, names: list[str]) -> str:
    """The page's visible text and the text of its plotly charts, account names left out."""
    charts = page.locator(".js-plotly-plot svg text").all_text_contents()
    text = page.inner_text("body") + "\n" + "\n".join(charts)
    for name in sorted(names, key=len, reverse=True):
        text = text.replace(name, "«name»")
    return text


def _raw_tokens(page, names: list[str]) -> list[str]:
    text = _visible(page, names)
    return sorted({m.group(0) for pattern in (RAW, RULE) for m in pattern.finditer(text)})


def _rule_ids_in_page(page) -> set[str]:
    """The rule ids the page holds (the checks table's data-rule), shown or not."""
    return set(page.eval_on_selector_all("[data-rule]", "ns => ns.map(n => n.dataset.rule)"))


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
        found[f"rule ids in session {sid}"] = sorted(_rule_ids_in_page(page))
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
    held = {tok for k, toks in english.items() if k.startswith("rule ids") for tok in toks}
    assert len(RULE_IDS) >= 20 and held and held <= set(RULE_IDS), (RULE_IDS, held)  # the rules are there
    chinese = _walk(page, seeded, _free_text(api_client, seeded), "zh-CN", test_output)
    assert {k: v for k, v in chinese.items() if k.startswith("rule ids")} == {
        k: v for k, v in english.items() if k.startswith("rule ids")}
    shown = {k: v for k, v in chinese.items() if not k.startswith("rule ids")}
    assert shown == {k: [] for k in shown}, shown
    assert ADMIN_PASSWORD not in page.inner_text("body")
