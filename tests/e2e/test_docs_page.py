"""/docs (Swagger UI from the swagger-ui-bundle package) works under the app's
Content-Security-Policy: the operations render and "Try it out" reaches the API (the
new_context fixture fails the test on any policy violation)."""

from __future__ import annotations

from playwright.sync_api import expect


def test_swagger_ui_renders_and_calls_the_api(new_context):
    page = new_context(viewport={"width": 1280, "height": 900}).new_page()
    page.goto("/docs")
    expect(page.locator(".opblock").first).to_be_visible()
    health = page.locator(".opblock", has_text="/api/v1/health").first
    health.locator(".opblock-summary").click()
    page.get_by_role("button", name="Try it out").first.click()
    page.get_by_role("button", name="Execute").first.click()
    status = page.locator(".live-responses-table tr.response .response-col_status").first
    expect(status).to_contain_text("200")
