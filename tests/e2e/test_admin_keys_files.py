"""Administration pages, station keys and uploads: a station key is shown once, authenticates a
request as X-API-Key, is never retrievable again and stops working when revoked; a catalog CSV
uploaded through the page is the catalog the API serves; an IERS finals2000A file uploaded and
then an earlier upload activated change what /api/v1/eop reports in use."""

from __future__ import annotations

import uuid

import httpx
import pytest
from admin_ui import ADMIN, PHONE, SMALL, fill, no_sideways_overflow, open_admin, submit
from astropy.time import Time
from astropy.utils import iers
from e2e_support import LANDSCAPE, wait_js

pytestmark = pytest.mark.browser


def test_a_station_key_is_shown_once_authenticates_and_is_gone_after(new_context, server_url, api_client,
                                                                     make_user, test_output):
    observer, _pw = make_user("observer")
    observer_id = next(u["id"] for u in api_client.get("/api/v1/users").json() if u["username"] == observer)
    ctx = new_context(viewport=LANDSCAPE)
    page = ctx.new_page()
    open_admin(page, "keys", ADMIN)
    name = f"pier-{uuid.uuid4().hex[:6]}"
    page.click("#new-keys")
    fill(page, "keys", {"name": name, "scope": "read", "user_id": observer_id})
    page.click("#save-keys")
    page.wait_for_selector("#key-once")
    secret = page.input_value("#key-secret")
    key_id = int(page.get_attribute("#key-once", "data-key-id"))
    assert "you will not see it again" in page.inner_text("#key-once")
    page.screenshot(path=str(test_output / "admin-station-key-once.png"), full_page=True)

    # the key is the observer's, read-only: it reads, and it may not write
    me = httpx.get(f"{server_url}/api/v1/auth/me", headers={"X-API-Key": secret})
    assert me.status_code == 200 and me.json()["username"] == observer, me.text
    assert httpx.post(f"{server_url}/api/v1/sites", headers={"X-API-Key": secret},
                      json={"name": "x", "latitude_deg": 1.0, "longitude_deg": 1.0}).status_code == 403
    listed = api_client.get("/api/v1/api-keys")
    assert secret not in listed.text
    row = next(k for k in listed.json() if k["id"] == key_id)
    assert row["name"] == name and row["scope"] == "read" and row["user_id"] == observer_id
    assert row["revoked_at"] is None and secret.startswith(f"sk_{row['prefix']}_")

    # copy puts it on the clipboard
    ctx.grant_permissions(["clipboard-read", "clipboard-write"])
    page.click("#key-copy")
    page.wait_for_selector("#key-copy-status:has-text('Copied')")
    assert page.evaluate("navigator.clipboard.readText()") == secret

    # once the box is closed (or the page reloaded) the secret is nowhere on the page
    page.click("#key-done")
    wait_js(page, "document.getElementById('key-once') === null && document.body.dataset.ready === '1'")
    assert secret not in page.content()
    page.reload()
    page.wait_for_selector("body[data-ready='1'] #list-keys")
    assert secret not in page.content()
    tr = f"#list-keys tr[data-id='{key_id}']"
    assert page.inner_text(f"{tr} td[data-field='scope']") == "Read only"
    assert page.inner_text(f"{tr} td[data-field='user_id']") == f"{observer} (#{observer_id})"

    # revoke: the first press asks, the second revokes; the key stops working at once
    page.click(f"{tr} button.revoke")
    assert page.inner_text(f"{tr} button.revoke").startswith("Revoke now")
    page.click(f"{tr} button.revoke")
    page.wait_for_selector(f"{tr}.revoked")
    assert httpx.get(f"{server_url}/api/v1/auth/me", headers={"X-API-Key": secret}).status_code == 401
    assert next(k for k in api_client.get("/api/v1/api-keys").json() if k["id"] == key_id)["revoked_at"]


def test_a_catalog_uploaded_through_the_page_is_the_catalog_the_api_serves(new_context, api_client, tmp_path):
    name = f"desk_{uuid.uuid4().hex[:6]}"
    path = tmp_path / f"{name}.csv"
    path.write_text("hip,name,ra_deg,dec_deg,mag\n11767,Polaris,37.95456067,89.26410897,1.97\n"
                    "91262,Vega,279.23473479,38.78368896,0.03\n32349,Sirius,101.28715533,-16.71611586,-1.46\n")
    page = new_context(viewport=LANDSCAPE).new_page()
    open_admin(page, "catalogs", ADMIN)
    page.click("#new-catalogs")
    page.set_input_files("#f-catalogs-content", str(path))
    assert page.input_value("#f-catalogs-name") == name  # filled from the file's name
    assert page.input_value("#f-catalogs-format") == "csv"
    cat_id = submit(page, "catalogs")
    cat = api_client.get(f"/api/v1/catalogs/{cat_id}").json()
    assert (cat["name"], cat["source_format"], cat["n_stars"]) == (name, "csv", 3)
    stars = api_client.get(f"/api/v1/catalogs/{cat_id}/stars").json()
    want = [(32349, "Sirius", 101.28715533, -16.71611586, -1.46),
            (91262, "Vega", 279.23473479, 38.78368896, 0.03),
            (11767, "Polaris", 37.95456067, 89.26410897, 1.97)]  # brightest first
    assert [(s["hip"], s["name"]) for s in stars] == [w[:2] for w in want]
    for s, w in zip(stars, want, strict=True):  # stored in radians: the degrees come back to 1e-12°
        assert (s["ra_deg"], s["dec_deg"], s["mag"]) == pytest.approx(w[2:], abs=1e-12)
    assert page.inner_text(f"#list-catalogs tr[data-id='{cat_id}'] td[data-field='n_stars']") == "3"
    # a bad file: the server names the row and column, at the file field
    bad = tmp_path / "bad.csv"
    bad.write_text("hip,name,ra_deg,dec_deg\n1,X,400,10\n")
    page.click("#new-catalogs")
    page.set_input_files("#f-catalogs-content", str(bad))
    page.click("#save-catalogs")
    page.wait_for_selector("#form-catalogs[data-state='refused']")
    assert page.inner_text("#f-catalogs-content-err").startswith("File content (")


def test_an_iers_upload_and_an_activation_change_the_earth_orientation_in_use(new_context, api_client,
                                                                             tmp_path, test_output):
    # the bundled finals2000A table, whole (so every other test's nights stay covered) and
    # without its first day (another file, the same values)
    lines = open(iers.IERS_A_FILE).read().splitlines()  # noqa: SIM115
    first = tmp_path / "finals2000A.data"
    first.write_text("\n".join(lines) + "\n")
    second = tmp_path / "finals2000A-b.data"
    second.write_text("\n".join(lines[1:]) + "\n")
    page = new_context(viewport=LANDSCAPE).new_page()
    open_admin(page, "eop", ADMIN)
    ids = []
    for path in (first, second):
        page.click("#new-eop")
        page.set_input_files("#f-eop-content", str(path))
        assert page.input_value("#f-eop-filename") == path.name
        ids.append(submit(page, "eop"))
        state = api_client.get("/api/v1/eop").json()
        assert [u["id"] for u in state if u["active"]] == [ids[-1]]
    row = next(u for u in api_client.get("/api/v1/eop").json() if u["id"] == ids[0])
    assert row["filename"] == first.name and row["mjd_first"] == float(lines[0][7:15])
    tr = f"#list-eop tr[data-id='{ids[0]}']"
    assert page.inner_text(f"{tr} td[data-field='coverage']").startswith("1973-01-02 to ")
    # measured until / predicted from: the server's fields, as astropy reads the same file
    table = iers.IERS_A.open(str(first))
    p = table.meta["predictive_index"]
    mjd = table["MJD"].value
    until, since = (Time(mjd[i], format="mjd", scale="utc").strftime("%Y-%m-%d") for i in (p - 1, p))
    assert (row["measured_until_mjd"], row["predicted_from_mjd"]) == (mjd[p - 1], mjd[p])
    assert page.inner_text(f"{tr} td[data-field='measured_until']") == until
    assert page.inner_text(f"{tr} td[data-field='predicted_from']") == since
    assert page.locator(f"#list-eop tr[data-id='{ids[1]}'] button.activate").count() == 0  # in use
    page.click(f"{tr} button.activate")
    page.wait_for_selector(f"{tr}.active")
    state = api_client.get("/api/v1/eop").json()
    assert [u["id"] for u in state if u["active"]] == [ids[0]]
    assert page.get_attribute("#status-eop", "data-id") == str(ids[0])
    page.screenshot(path=str(test_output / "admin-eop-tablet.png"), full_page=True)
    (test_output / "admin").mkdir(exist_ok=True)
    page.screenshot(path=str(test_output / "admin" / "eop-measured-predicted.png"), full_page=True)
    # a file that is not an IERS table: the server's answer, at the file field
    junk = tmp_path / "junk.data"
    junk.write_text("not an IERS file\n")
    page.click("#new-eop")
    page.set_input_files("#f-eop-content", str(junk))
    page.click("#save-eop")
    page.wait_for_selector("#form-eop[data-state='refused']")
    assert page.inner_text("#f-eop-content-err")
    assert [u["id"] for u in api_client.get("/api/v1/eop").json() if u["active"]] == [ids[0]]


def test_make_a_catalog_the_default_and_delete_an_unused_one(new_context, api_client, make_user, tmp_path,
                                                             test_output):
    """"Make default" leaves exactly one default (new sessions get it); the built-in and the
    default catalog have no Delete; an unused catalog is deleted; one a session uses is refused
    with the server's message at its row."""
    csv = "hip,name,ra_deg,dec_deg,mag\n11767,Polaris,37.95456067,89.26410897,1.97\n"
    made = [api_client.post("/api/v1/catalogs", json={"name": f"keep_{uuid.uuid4().hex[:6]}", "format": "csv",
                                                      "content": csv}).json() for _ in range(2)]
    used, unused = made
    r = api_client.post("/api/v1/sessions", json={"method": "arc_length", "catalog_id": used["id"]})
    r.raise_for_status()
    builtin = next(c for c in api_client.get("/api/v1/catalogs").json() if c["source_format"] == "hipparcos2")
    default_before = [c["id"] for c in api_client.get("/api/v1/catalogs").json() if c["is_default"]]
    page = new_context(viewport=LANDSCAPE).new_page()
    open_admin(page, "catalogs", make_user("supervisor"))
    try:
        assert page.locator(f"#list-catalogs tr[data-id='{builtin['id']}'] button.delete").count() == 0
        tr = f"#list-catalogs tr[data-id='{used['id']}']"
        page.click(f"{tr} button.make-default")
        page.wait_for_selector(f"{tr}.active")
        assert page.inner_text("#status-catalogs").startswith(f"Catalog {used['name']} is the default now")
        assert [c["id"] for c in api_client.get("/api/v1/catalogs").json() if c["is_default"]] == [used["id"]]
        assert page.locator(f"{tr} button.delete, {tr} button.make-default").count() == 0
        assert page.locator("#list-catalogs tr.active").count() == 1
        new = api_client.post("/api/v1/sessions", json={"method": "arc_length"}).json()
        assert new["catalog_id"] == used["id"]
        (test_output / "admin").mkdir(exist_ok=True)
        page.screenshot(path=str(test_output / "admin" / "catalogs-default.png"), full_page=True)
        # back to the built-in one: the used catalog may now be asked to go, and is refused
        page.click(f"#list-catalogs tr[data-id='{builtin['id']}'] button.make-default")
        page.wait_for_selector(f"#list-catalogs tr[data-id='{builtin['id']}'].active")
        page.click(f"{tr} button.delete")
        page.click(f"{tr} button.delete")
        page.wait_for_selector(f"{tr} .delete-refused")
        msg = page.inner_text(f"{tr} .delete-refused")
        assert msg.startswith(f"catalog '{used['name']}' is used by 2 session(s)"), msg
        assert api_client.get(f"/api/v1/catalogs/{used['id']}").status_code == 200
        tr = f"#list-catalogs tr[data-id='{unused['id']}']"
        page.click(f"{tr} button.delete")
        page.click(f"{tr} button.delete")
        wait_js(page, f"document.querySelector(\"{tr}\") === null")
        assert api_client.get(f"/api/v1/catalogs/{unused['id']}").status_code == 404
    finally:  # the other tests' sessions get the default they had
        for cat_id in default_before:
            api_client.patch(f"/api/v1/catalogs/{cat_id}", json={"is_default": True}).raise_for_status()


def test_rename_and_describe_a_catalog_and_a_taken_name_is_refused_at_the_field(new_context, api_client,
                                                                               make_user, test_output):
    """Edit on a catalog row renames and describes it (the REST GET then says the same); the
    form fits a tablet and a phone with 44 px controls; a name another catalog has is refused
    (409 registers.catalog_exists) at the name field, in zh-CN from its code; a null name (422
    registers.null_required, sent past the browser's check) is shown at the field too."""
    csv = "hip,name,ra_deg,dec_deg,mag\n11767,Polaris,37.95456067,89.26410897,1.97\n"
    tag = uuid.uuid4().hex[:6]
    first, second = [api_client.post("/api/v1/catalogs", json={
        "name": f"{n}_{tag}", "format": "csv", "content": csv, "description": f"{n} as uploaded"}).json()
        for n in ("first", "second")]
    out = test_output / "admin"
    out.mkdir(exist_ok=True)
    supervisor = make_user("supervisor")
    page = new_context(viewport=LANDSCAPE).new_page()
    open_admin(page, "catalogs", supervisor)
    tr = f"#list-catalogs tr[data-id='{first['id']}']"
    page.click(f"{tr} button.edit")
    page.wait_for_selector("#form-catalogs[data-mode='edit']")
    assert page.input_value("#f-catalogs-name") == first["name"]
    assert page.input_value("#f-catalogs-description") == "first as uploaded"
    assert page.locator("#f-catalogs-content, #f-catalogs-format").count() == 0  # the file stays as it is
    assert page.evaluate(SMALL) == []
    page.screenshot(path=str(out / "catalog-edit-tablet.png"), full_page=True)
    renamed = f"renamed_{tag}"
    fill(page, "catalogs", {"name": renamed, "description": "Bright stars for the pier, 2026"})
    assert submit(page, "catalogs") == first["id"]
    assert page.inner_text("#status-catalogs") == f"Catalog {renamed} saved."
    assert page.inner_text(f"{tr} td[data-field='name']") == renamed
    got = api_client.get(f"/api/v1/catalogs/{first['id']}").json()
    assert (got["name"], got["description"]) == (renamed, "Bright stars for the pier, 2026")
    assert got["n_stars"] == 1 and got["is_default"] == first["is_default"]

    # a 422 from the server (a null name: the browser's own check never sends one) at the field
    def null_name(route):
        if route.request.method == "PATCH":
            route.continue_(post_data='{"name": null}')
        else:
            route.continue_()

    page.route(f"**/api/v1/catalogs/{first['id']}", null_name)
    page.click(f"{tr} button.edit")
    page.fill("#f-catalogs-name", f"other_{tag}")
    page.click("#save-catalogs")
    page.wait_for_selector("#form-catalogs[data-state='refused']")
    cleared = page.inner_text("#f-catalogs-name-err")
    assert cleared.startswith("Name: name cannot be cleared"), cleared
    assert page.get_attribute("#f-catalogs-name", "aria-invalid") == "true"
    page.unroute(f"**/api/v1/catalogs/{first['id']}")
    assert api_client.get(f"/api/v1/catalogs/{first['id']}").json()["name"] == renamed

    # a phone: the edit form fits, its controls are 44 px
    phone = new_context(viewport=PHONE).new_page()
    open_admin(phone, "catalogs", supervisor)
    phone.click(f"{tr} button.edit")
    phone.wait_for_selector("#form-catalogs[data-mode='edit']")
    width, viewport = no_sideways_overflow(phone)
    assert width <= viewport, f"{width} px wide in {viewport} px"
    assert phone.evaluate(SMALL) == []
    phone.screenshot(path=str(out / "catalog-edit-phone.png"), full_page=True)

    # zh-CN: the other catalog given the taken name is refused at its name field, from the code
    zh = new_context(viewport=LANDSCAPE, locale="zh-CN").new_page()
    open_admin(zh, "catalogs", supervisor, lang="zh-CN")
    other = f"#list-catalogs tr[data-id='{second['id']}']"
    assert zh.inner_text(f"{other} button.edit") == "编辑"
    zh.click(f"{other} button.edit")
    zh.wait_for_selector("#form-catalogs[data-mode='edit']")
    zh.fill("#f-catalogs-name", renamed)
    answer = []
    zh.on("response", lambda r: answer.append(r) if r.request.method == "PATCH" else None)
    zh.click("#save-catalogs")
    zh.wait_for_selector("#form-catalogs[data-state='refused']")
    assert answer and answer[0].status == 409
    detail = answer[0].json()["detail"]
    assert [(d["field"], d["code"], d["params"]) for d in detail] == [
        ("name", "registers.catalog_exists", {"other": renamed})]
    msg = zh.inner_text("#f-catalogs-name-err")
    assert msg == f"名称：已存在名为 '{renamed}' 的星表（名称按 Unicode NFKC 规范化后比较）", msg
    assert zh.get_attribute("#f-catalogs-name", "aria-invalid") == "true"
    assert "exists" not in zh.inner_text("#form-catalogs")
    zh.screenshot(path=str(out / "catalog-rename-taken-zh-CN.png"), full_page=True)
    assert api_client.get(f"/api/v1/catalogs/{second['id']}").json()["name"] == second["name"]
