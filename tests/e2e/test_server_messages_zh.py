"""Server refusals in 简体中文 (issue 13, "Language"): the apps render each problem's ``code``
with its ``params`` from frontend/servermessages.js, not the server's English text.

In a zh-CN browser: the field app's planner refusal (a range with its limit) and an unknown
star (the typed name and the server's suggestions; the banner names the reading "第 1 条观测 ·
目标", not "sightings[0].target"), a review page's 404 (the record kind
translated, the id filled in) and an admin form's 409 (the duplicate name filled in) all read
in Chinese, with none of the English wording of the same answers.
"""

from __future__ import annotations

import re
import uuid

import pytest
from admin_ui import ADMIN, fill, open_admin
from e2e_support import ADMIN_PASSWORD, LANDSCAPE, wait_js
from field_ui import Instrument, compute_plan, enter_sighting, login, open_observe, start_session

pytestmark = pytest.mark.browser

CJK = re.compile(r"[\u4e00-\u9fff]")


def _english_of(answer) -> list[str]:
    return [d["message"] for d in answer.json()["detail"]]


def _no_english(text: str, english: list[str]) -> None:
    assert CJK.search(text), text
    for message in english:  # no phrase of four English words of the server's text shows
        words = re.findall(r"[A-Za-z]+", message)
        for k in range(len(words) - 3):
            phrase = " ".join(words[k:k + 4])
            assert phrase not in " ".join(re.findall(r"[A-Za-z]+", text)), (phrase, text)


def test_field_app_shows_the_servers_refusals_in_chinese_with_their_params(new_context, test_output):
    page = new_context(viewport=LANDSCAPE, locale="zh-CN").new_page()
    login(page)
    assert page.evaluate("document.documentElement.lang") == "zh-CN"
    start_session(page, "arc_length")
    # the planner's 422: window_s over its limit; the limit is the code's param
    page.fill("#plan-window", "1000")
    page.click("#plan-compute")
    slot = page.locator("[data-problem-for=window_s]")
    slot.wait_for()
    assert slot.inner_text() == "应小于或等于 21600"  # English: "Input should be less than or equal to 21600"
    page.fill("#plan-window", "60")
    compute_plan(page)
    # a sighting of an unknown star, refused by the server: the name and the suggestion filled in
    open_observe(page)
    enter_sighting(page, Instrument(seed=4), target="Polarix", reading_of="Polaris")
    slot = page.locator("[data-problem-for=target]")
    slot.wait_for()
    text = slot.inner_text()
    assert text.startswith("未知恒星 'Polarix'。您是否指：") and "Polaris" in text, text
    _no_english(text, ["unknown star 'Polarix'. Did you mean: Polaris? Use a HIP number (e.g. 'HIP 11767'), "
                       "a proper name, a Bayer designation or a Chinese name"])
    # the banner names the refused reading by the tablet's number and its field by the form's label
    banner = page.locator("#banner")
    page.wait_for_function("document.querySelector('#banner').innerText.includes('Polarix')")
    btext = banner.inner_text()
    assert btext.startswith("第 1 条观测 · 目标："), btext
    assert not re.search(r"sightings\[|\btarget\b|_deg\b", btext), btext
    page.screenshot(path=str(test_output / "server-messages-field-zh-CN.png"), full_page=True)


def test_review_and_admin_pages_show_the_servers_refusals_in_chinese(new_context, api_client, test_output):
    page = new_context(viewport=LANDSCAPE, locale="zh-CN").new_page()
    # a review page for a session that does not exist: the server's 404, its kind and id
    missing = 987654
    answer = api_client.get(f"/api/v1/review/sessions/{missing}")
    assert answer.status_code == 404 and answer.json()["detail"][0]["code"] == "record.not_found"
    page.goto(f"/review/session.html?id={missing}&lang=zh-CN")
    page.wait_for_selector("#login-form")
    page.fill("#login-user", "admin")
    page.fill("#login-pass", ADMIN_PASSWORD)
    page.click("#login-submit")
    alert = page.locator("main p.error[role=alert]")
    alert.wait_for()
    text = alert.inner_text()
    assert f"不存在编号为 {missing} 的测段" in text, text
    _no_english(text, _english_of(answer))
    page.screenshot(path=str(test_output / "server-messages-review-zh-CN.png"), full_page=True)

    # an admin form: the server refuses a duplicate name (409), the name filled in
    name = f"Dup {uuid.uuid4().hex[:6]}"
    assert api_client.post("/api/v1/sites", json={"name": name, "latitude_deg": 30.0,
                                                  "longitude_deg": 120.0}).status_code == 201
    again = api_client.post("/api/v1/sites", json={"name": name, "latitude_deg": 30.5,
                                                   "longitude_deg": 120.0})
    assert again.status_code == 409 and again.json()["detail"][0]["code"] == "registers.name_exists"
    open_admin(page, "sites", ADMIN, lang="zh-CN")
    page.click("#new-sites")
    fill(page, "sites", {"name": name, "latitude_deg": "30.5", "longitude_deg": "120"})
    page.click("#save-sites")
    wait_js(page, "document.querySelector('#form-sites')?.dataset.state === 'refused'")
    msg = page.inner_text("#f-sites-name-err")
    assert msg == f"名称：已存在名为 '{name}' 的测站（名称按 Unicode NFKC 规范化后比较）", msg
    _no_english(msg, _english_of(again))
    page.screenshot(path=str(test_output / "server-messages-admin-zh-CN.png"), full_page=True)


def test_pydantic_refusals_read_as_whole_chinese_sentences(new_context, api_client):
    """The server's own answers to an unknown method, an unknown instrument kind and a broken
    JSON body, rendered by the page's servermessages.js: allowed values in the enum words of
    enums.js, the JSON error as a Chinese sentence; no English word of the answers shows."""
    answers = [
        api_client.post("/api/v1/sessions", json={"method": "bogus"}),
        api_client.post("/api/v1/instruments", json={"kind": "sextant",
                                                     "serial": f"x-{uuid.uuid4().hex[:6]}"}),
        api_client.post("/api/v1/sites", content=b'{"name": }', headers={"Content-Type": "application/json"}),
    ]
    items = []
    for answer in answers:
        assert answer.status_code == 422, answer.text
        items += answer.json()["detail"]
    assert [d["code"] for d in items] == ["choice.one_of", "choice.one_of", "request.json_invalid"]
    page = new_context(viewport=LANDSCAPE, locale="zh-CN").new_page()
    page.goto("/review/index.html?lang=zh-CN")
    texts = page.evaluate("async (items) => { const m = await import('/servermessages.js');"
                          " return items.map((d) => m.serverText(d, 'zh-CN')); }", items)
    assert texts == ["取值应为角距法、时角法或等高法", "取值应为光电经纬仪、全站仪、经纬仪、望远镜或其他",
                     "不是有效的 JSON：此处应为一个值（数值、双引号中的文本、true、false、null、列表或对象）"]
    for text, item in zip(texts, items, strict=True):
        _no_english(text, [item["message"]])
        assert not set(re.findall(r"[A-Za-z]{3,}", text)) - {"JSON", "true", "false", "null"}, text
