"""Administration pages, the registers: an admin creates an instrument (limits and camera), a
site, a base point, a campaign and a user through the forms, and each record the REST API then
returns equals what was typed, field by field; edits go as PATCH (a user deactivated, a
password reset that then signs in). Roles: an observer is told "not allowed", a supervisor
reads the users but gets no admin-only buttons."""

from __future__ import annotations

import uuid

import httpx
import pytest
from admin_ui import ADMIN, create, fill, go, open_admin, submit
from e2e_support import LANDSCAPE, wait_js

pytestmark = pytest.mark.browser


def _get(api_client, path: str) -> dict:
    r = api_client.get(path)
    assert r.status_code == 200, r.text
    return r.json()


@pytest.mark.both_engines
def test_admin_creates_every_register_record_and_the_api_returns_it(new_context, api_client, make_user,
                                                                      server_url, test_output):
    tag = uuid.uuid4().hex[:6]
    observer, _pw = make_user("observer")
    observer_id = next(u["id"] for u in _get(api_client, "/api/v1/users") if u["username"] == observer)
    page = new_context(viewport=LANDSCAPE).new_page()
    open_admin(page, "instruments", ADMIN)

    instrument = {"kind": "total_station", "serial": f"TS-{tag}", "model": "TM50", "owner": "Survey unit 3",
                  "arc_pointing_error_max_arcsec": 4.5, "arc_sigma_max_arcsec": 2.25,
                  "ta_daz_cos_el_rms_max_arcsec": 3.0, "ta_del_rms_max_arcsec": 3.5,
                  "pe_rule_set": "GB/T 17943-2000", "pe_grade": 1, "notes": "east pier"}
    camera = {"rotation_deg": -12.75, "plate_scale_arcsec_per_px": 1.85, "field_of_view_x_arcsec": 2400.0,
              "field_of_view_y_arcsec": 1800.0}
    ins_id = create(page, "instruments", {**instrument, **{f"camera.{k}": v for k, v in camera.items()}})
    got = _get(api_client, f"/api/v1/instruments/{ins_id}")
    assert {k: got[k] for k in instrument} == instrument
    assert got["camera"] == camera
    row = page.locator(f"#list-instruments tr[data-id='{ins_id}']")
    assert row.locator("td[data-field='serial']").inner_text() == instrument["serial"]
    assert row.locator("td[data-field='kind']").inner_text() == "Total station"
    assert "null" not in page.inner_text("#admin-section")
    page.screenshot(path=str(test_output / "admin-instruments-tablet.png"), full_page=True)
    # an edit: a limit emptied is cleared (null), the grade and the camera's plate scale change
    page.click(f"#list-instruments button.edit[data-id='{ins_id}']")
    assert page.input_value("#f-instruments-camera-rotation_deg") == "-12.75"  # the stored values
    fill(page, "instruments", {"arc_sigma_max_arcsec": "", "pe_grade": 2,
                               "camera.plate_scale_arcsec_per_px": "2.5"})
    assert submit(page, "instruments") == ins_id
    got = _get(api_client, f"/api/v1/instruments/{ins_id}")
    assert got["arc_sigma_max_arcsec"] is None and got["pe_grade"] == 2
    assert got["camera"] == {**camera, "plate_scale_arcsec_per_px": 2.5}
    assert got["arc_pointing_error_max_arcsec"] == 4.5 and got["model"] == "TM50"
    # "No camera" sends camera: null and the server clears it; the rest stays
    page.click(f"#list-instruments button.edit[data-id='{ins_id}']")
    fill(page, "instruments", {"no_camera": True})
    assert submit(page, "instruments") == ins_id
    got = _get(api_client, f"/api/v1/instruments/{ins_id}")
    assert got["camera"] is None and got["pe_grade"] == 2 and got["model"] == "TM50"

    go(page, "sites")
    site = {"name": f"Sheshan {tag}", "latitude_deg": 31.0962, "longitude_deg": 121.1869, "height_m": 99.5,
            "approximate": True, "notes": "GNSS, 2026-12"}
    site_id = create(page, "sites", site)
    got = _get(api_client, f"/api/v1/sites/{site_id}")
    assert {k: got[k] for k in site} == site
    page.screenshot(path=str(test_output / "admin-sites-tablet.png"), full_page=True)

    go(page, "base-points")
    bp = {"name": f"BP-{tag}", "site_id": site_id, "latitude_deg": 31.09601, "longitude_deg": 121.18702,
          "height_m": 100.25, "sigma_latitude_arcsec": 0.3, "sigma_longitude_s": 0.02,
          "deflection_xi_arcsec": 3.1, "deflection_eta_arcsec": -2.4, "source": "levelled 2026"}
    bp_id = create(page, "base_points", bp)
    got = _get(api_client, f"/api/v1/base-points/{bp_id}")
    assert {k: got[k] for k in bp} == bp
    assert got["coordinates"] == "geodetic"
    assert page.locator(f"#list-base_points tr[data-id='{bp_id}'] td[data-field='site_id']").inner_text() \
        == f"{site['name']} (#{site_id})"
    # the site select emptied sends site_id: null: the base point belongs to no site
    page.click(f"#list-base_points button.edit[data-id='{bp_id}']")
    fill(page, "base_points", {"site_id": ""})
    assert submit(page, "base_points") == bp_id
    got = _get(api_client, f"/api/v1/base-points/{bp_id}")
    assert got["site_id"] is None and got["name"] == bp["name"] and got["deflection_xi_arcsec"] == 3.1

    go(page, "campaigns")
    campaign = {"name": f"Winter {tag}", "observer_id": observer_id, "instrument_id": ins_id,
                "base_point_id": bp_id, "starts_on": "2026-12-01", "ends_on": "2027-01-31",
                "notes": "pre/post"}
    camp_id = create(page, "campaigns", campaign)
    got = _get(api_client, f"/api/v1/campaigns/{camp_id}")
    assert {k: got[k] for k in campaign} == campaign
    # an edit is a PATCH of what changed: clearing the base point sends null
    page.click(f"#list-campaigns button.edit[data-id='{camp_id}']")
    fill(page, "campaigns", {"base_point_id": "", "ends_on": "2027-02-15"})
    assert submit(page, "campaigns") == camp_id
    got = _get(api_client, f"/api/v1/campaigns/{camp_id}")
    assert got["base_point_id"] is None and got["ends_on"] == "2027-02-15"
    assert got["observer_id"] == observer_id

    go(page, "users")
    user = {"username": f"lead-{tag}", "full_name": "Li Wei", "role": "supervisor"}
    password = f"pw-{uuid.uuid4().hex[:12]}"
    user_id = create(page, "users", {**user, "password": password})
    got = next(u for u in _get(api_client, "/api/v1/users") if u["id"] == user_id)
    assert {k: got[k] for k in user} == user and got["active"] is True
    r = httpx.post(f"{server_url}/api/v1/auth/token",
                   data={"username": user["username"], "password": password})
    assert r.status_code == 200, r.text
    page.screenshot(path=str(test_output / "admin-users-tablet.png"), full_page=True)
    # reset the password (PATCH password only): the new one signs in, the old one no longer
    new_password = f"pw-{uuid.uuid4().hex[:12]}"
    page.click(f"#list-users button.edit[data-id='{user_id}']")
    fill(page, "users", {"password": new_password})
    submit(page, "users")
    assert httpx.post(f"{server_url}/api/v1/auth/token",
                      data={"username": user["username"], "password": new_password}).status_code == 200
    assert httpx.post(f"{server_url}/api/v1/auth/token",
                      data={"username": user["username"], "password": password}).status_code == 401
    # deactivate and demote
    page.click(f"#list-users button.edit[data-id='{user_id}']")
    fill(page, "users", {"active": False, "role": "observer"})
    submit(page, "users")
    got = next(u for u in _get(api_client, "/api/v1/users") if u["id"] == user_id)
    assert got["active"] is False and got["role"] == "observer" and got["full_name"] == "Li Wei"
    assert page.locator(f"#list-users tr[data-id='{user_id}'] td[data-field='active']").inner_text() == "no"

    # an edit of the site changes only what was changed
    go(page, "sites")
    page.click(f"#list-sites button.edit[data-id='{site_id}']")
    fill(page, "sites", {"height_m": "101", "approximate": False})
    submit(page, "sites")
    got = _get(api_client, f"/api/v1/sites/{site_id}")
    assert got["height_m"] == 101.0 and got["approximate"] is False
    assert got["latitude_deg"] == site["latitude_deg"] and got["notes"] == site["notes"]


def test_a_bad_input_is_caught_in_the_browser_and_the_servers_field_message_shows_in_chinese(
        new_context, api_client, test_output):
    tag = uuid.uuid4().hex[:6]
    name = f"Dup {tag}"
    assert api_client.post("/api/v1/sites", json={"name": name, "latitude_deg": 30.0,
                                                  "longitude_deg": 120.0}).status_code == 201
    page = new_context(viewport=LANDSCAPE, locale="zh-CN").new_page()
    open_admin(page, "sites", ADMIN, lang="zh-CN")
    page.click("#new-sites")
    fill(page, "sites", {"name": name, "latitude_deg": "95", "longitude_deg": "120"})
    page.click("#save-sites")
    page.wait_for_selector("#form-sites[data-state='invalid']")
    assert page.inner_text("#f-sites-latitude_deg-err") == "纬度（°，北为正）：不得大于 90。"
    # the browser let a valid latitude through; the server refuses the duplicate name (409)
    fill(page, "sites", {"latitude_deg": "30.5"})
    page.click("#save-sites")
    page.wait_for_selector("#form-sites[data-state='refused']")
    msg = page.inner_text("#f-sites-name-err")
    assert msg.startswith("名称：已存在名为 ") and name in msg, msg
    assert page.get_attribute("#f-sites-name", "aria-invalid") == "true"
    assert "服务器拒绝了此请求" in page.inner_text("#err-sites")
    page.screenshot(path=str(test_output / "admin-error-zh-CN.png"), full_page=True)

    # the rule set is picked from GET /api/v1/rule-sets (no free text); a rule the browser does
    # not know (a serial taken): the server's message, naming its field, in Chinese
    r = api_client.post("/api/v1/instruments", json={"kind": "theodolite", "serial": f"X-{tag}"})
    assert r.status_code == 201, r.text
    go(page, "instruments")
    page.click("#new-instruments")
    names = sorted({s["name"] for s in _get(api_client, "/api/v1/rule-sets")})
    assert page.eval_on_selector_all("#f-instruments-pe_rule_set option", "os => os.map(o => o.value)") \
        == ["", *names]
    fill(page, "instruments", {"serial": f"X-{tag}", "pe_rule_set": names[0]})
    page.click("#save-instruments")
    page.wait_for_selector("#form-instruments[data-state='refused']")
    msg = page.inner_text("#f-instruments-serial-err")
    assert msg == f"出厂编号：出厂编号为 'X-{tag}' 的仪器已存在", msg

    # the zh-CN pages show no raw enum value and miss no text
    go(page, "users")
    roles = page.locator("#list-users td[data-field='role']").all_inner_texts()
    assert roles and set(roles) <= {"管理员", "审核员", "观测员"}, roles
    page.click("#new-users")
    options = page.locator("#f-users-role option").all_inner_texts()
    assert options == ["观测员", "审核员", "管理员"], options
    text = page.evaluate("""(() => { const c = document.querySelector('main').cloneNode(true);
        for (const n of c.querySelectorAll("td[data-field='username']")) n.remove();  // names, not roles
        return c.textContent; })()""")
    for raw in ("supervisor", "observer", "total_station", "phototheodolite", "ingest"):
        assert raw not in text, raw
    assert page.evaluate("window.starcalI18n.missingKeys()") == []
    assert page.evaluate("window.starcalI18n.untranslatedKeys('zh-CN')") == []


def test_roles_an_observer_is_told_not_allowed_and_a_supervisor_sees_no_admin_only_actions(
        new_context, make_user, api_client):
    observer = make_user("observer")
    page = new_context(viewport=LANDSCAPE).new_page()
    page.goto("/admin/index.html#users")
    page.wait_for_selector("#login-form")
    page.fill("#login-user", observer[0])
    page.fill("#login-pass", observer[1])
    page.click("#login-submit")
    page.wait_for_selector("#not-allowed")
    assert "Not allowed" in page.inner_text("#not-allowed")
    assert page.locator("form, #admin-nav").count() == 0

    supervisor = make_user("supervisor")
    page = new_context(viewport=LANDSCAPE).new_page()
    open_admin(page, "users", supervisor)
    assert page.locator("#list-users tbody tr").count() == len(api_client.get("/api/v1/users").json())
    assert page.locator("#new-users, #list-users button.edit").count() == 0
    assert page.is_visible("#readonly-users")
    go(page, "instruments")  # a supervisor's register: New and Edit are there
    assert page.is_visible("#new-instruments")
    go(page, "eop")
    assert page.locator("button.activate").count() == 0 and page.is_visible("#eop-admin-activates")
    go(page, "keys")  # keys for their own account only: no account picker
    page.click("#new-keys")
    assert page.locator("#f-keys-user_id").count() == 0
    wait_js(page, "document.getElementById('form-keys') !== null")


def test_delete_an_unused_record_and_see_why_a_used_one_is_not(new_context, make_user, api_client,
                                                               test_output):
    """Delete asks once more, then the row is gone (the API answers 404); a site a base point and
    a session use is refused by the server, whose message (with the counts) shows at the row, in
    English and in Chinese, and the site stays."""
    tag = uuid.uuid4().hex[:6]
    used = api_client.post("/api/v1/sites", json={"name": f"Xinglong {tag}", "latitude_deg": 40.39,
                                                  "longitude_deg": 117.58}).json()
    for path, body in (("/api/v1/base-points", {"name": f"XL-BP {tag}", "site_id": used["id"],
                                                "latitude_deg": 40.39, "longitude_deg": 117.58}),
                       ("/api/v1/sessions", {"method": "arc_length", "site_id": used["id"]})):
        api_client.post(path, json=body).raise_for_status()
    unused = api_client.post("/api/v1/sites", json={"name": f"Spare {tag}", "latitude_deg": 30.0,
                                                    "longitude_deg": 120.0}).json()
    out = test_output / "admin"
    out.mkdir(exist_ok=True)
    page = new_context(viewport=LANDSCAPE).new_page()
    open_admin(page, "sites", make_user("supervisor"))
    row = f"#list-sites tr[data-id='{unused['id']}']"
    page.click(f"{row} button.delete")
    assert page.inner_text(f"{row} button.delete") == "Delete now (cannot be undone)"
    assert api_client.get(f"/api/v1/sites/{unused['id']}").status_code == 200  # one press deletes nothing
    page.click(f"{row} button.delete")
    wait_js(page, f"document.querySelector(\"{row}\") === null && "
                  f"document.getElementById('status-sites')?.dataset.id === '{unused['id']}'")
    assert page.inner_text("#status-sites") == f"Deleted #{unused['id']}."
    assert api_client.get(f"/api/v1/sites/{unused['id']}").status_code == 404

    row = f"#list-sites tr[data-id='{used['id']}']"
    page.click(f"{row} button.delete")
    page.click(f"{row} button.delete")
    page.wait_for_selector(f"{row} .delete-refused")
    msg = page.inner_text(f"{row} .delete-refused")
    assert msg.startswith(f"site 'Xinglong {tag}' is used by 1 session(s) and 1 base point(s)"), msg
    assert page.inner_text(f"{row} button.delete") == "Delete"  # disarmed again
    assert api_client.get(f"/api/v1/sites/{used['id']}").json() == used
    page.screenshot(path=str(out / "delete-refused-sites.png"), full_page=True)
    # every register a supervisor keeps has the button; users (an admin's) have none
    for section, key in (("instruments", "instruments"), ("base-points", "base_points"),
                         ("campaigns", "campaigns")):
        go(page, section)
        n = page.locator(f"#list-{key} tbody tr").count()
        assert n and page.locator(f"#list-{key} tbody tr button.delete").count() == n
    go(page, "users")
    assert page.locator("#list-users button.delete").count() == 0

    zh = new_context(viewport=LANDSCAPE, locale="zh-CN").new_page()
    open_admin(zh, "sites", ADMIN, lang="zh-CN")
    zh.click(f"{row} button.delete")
    assert zh.inner_text(f"{row} button.delete") == "立即删除（不可撤销）"
    zh.click(f"{row} button.delete")
    zh.wait_for_selector(f"{row} .delete-refused")
    msg = zh.inner_text(f"{row} .delete-refused")
    assert msg.startswith(f"测站 'Xinglong {tag}' 被 1 个测段和 1 个基准点引用"), msg
    zh.screenshot(path=str(out / "delete-refused-sites-zh-CN.png"), full_page=True)
