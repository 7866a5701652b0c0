"""Driving the field app like a crew does, and the readings a real instrument would give.

Readings are made at the instant the app's Mark button took (read back from the page), for
the true site, with StarCal's vectorized observed places (refracted with the session's
meteo), an elevation index error and noise: so the server's reductions have a meaning.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np
from astropy.time import Time
from e2e_support import ADMIN_PASSWORD, wait_js
from starcal.astro import Meteo, Site, observed_places
from starcal.astro.stars import resolve_targets

TRUE_SITE = Site(40.0, 116.3, 50.0)
METEO = Meteo(pressure_hpa=1013.0, temperature_c=10.0, relative_humidity=0.5, wavelength_um=0.55)


@dataclass
class Instrument:
    """A simulated instrument: index errors (arcsec) and reading noise (arcsec, 1σ)."""

    ia_arcsec: float = 40.0
    ie_arcsec: float = 12.0
    noise_arcsec: float = 1.0
    seed: int = 1

    def __post_init__(self):
        self.rng = np.random.default_rng(self.seed)

    def read(self, target: str, utc_iso: str, site: Site = TRUE_SITE) -> tuple[float, float]:
        """(azimuth_deg, elevation_deg) as read for ``target`` at ``utc_iso``."""
        stars = resolve_targets([target])
        op = observed_places(stars, Time([utc_iso.rstrip("Z")], scale="utc"), site, meteo=METEO)
        noise = self.rng.normal(0.0, self.noise_arcsec, 2) / 3600.0
        az = float(op.azimuth_deg[0]) + self.ia_arcsec / 3600.0 + noise[0] / np.cos(op.elevation_rad[0])
        el = float(op.elevation_deg[0]) + self.ie_arcsec / 3600.0 + noise[1]
        return az % 360.0, el


def dms(deg: float, decimals: int = 2) -> str:
    """Degrees as the crew types them: "40 01 23.45" (DMS with spaces), signed."""
    sign = "-" if deg < 0 else ""
    total = round(abs(deg) * 3600 * 10**decimals)
    s = total % (60 * 10**decimals) / 10**decimals
    total //= 60 * 10**decimals
    return f"{sign}{total // 60} {total % 60:02d} {s:0{3 + decimals}.{decimals}f}"


def dms_to_deg(text: str) -> float:
    sign = -1.0 if text.strip().startswith("-") else 1.0
    d, m, s = (abs(float(x)) for x in text.split())
    return sign * (d + m / 60 + s / 3600)


def login(page, username: str = "admin", password: str = ADMIN_PASSWORD) -> None:
    page.goto("/")
    page.wait_for_selector("body[data-ready=true]")
    page.fill("#login-username", username)
    page.fill("#login-password", password)
    page.click("#login-submit")
    page.wait_for_selector("#view-setup:not([hidden])")


def start_session(page, method: str, site: Site = TRUE_SITE, lat_text: str | None = None,
                  lon_text: str | None = None) -> int:
    """Fill the setup form (latitude in DMS, longitude decimal unless given) and start."""
    page.click("#tabs button[data-view=setup]")
    page.select_option("#setup-method", method)
    page.fill("#setup-instrument-text", "TS-30 #4711")
    page.fill("#setup-lat", lat_text or dms(site.latitude_deg))
    page.fill("#setup-lon", lon_text or f"{site.longitude_deg:.6f}")
    page.fill("#setup-height", f"{site.height_m:.0f}")
    page.fill("#meteo-t", f"{METEO.temperature_c:g}")
    page.fill("#meteo-p", f"{METEO.pressure_hpa:g}")
    page.fill("#meteo-rh", f"{METEO.relative_humidity * 100:g}")
    page.click("#setup-start")
    page.wait_for_selector("#view-plan:not([hidden])")
    return int(page.evaluate("window.starcalField.state.session.id"))


def open_observe(page) -> None:
    """Switch to the Observe view and wait until it has rendered from the outbox (asynchronous)."""
    before = int(page.evaluate("Number(document.querySelector('#view-observe').dataset.renders || 0)"))
    page.click("#tabs button[data-view=observe]")
    wait_js(page, f"Number(document.querySelector('#view-observe').dataset.renders || 0) > {before}")


def compute_plan(page, **fields) -> dict:
    """Plan from now (the app's corrected clock) with the given form fields (id → text)."""
    page.click("#plan-now")
    for sel, value in fields.items():
        page.fill(sel, str(value))
    page.click("#plan-compute")
    page.wait_for_selector("#plan-table tbody tr")
    return page.evaluate("window.starcalField.state.plan")


def saves(page) -> int:
    return int(page.evaluate("Number(document.body.dataset.saves || 0)"))


def enter_sighting(page, instrument: Instrument, target: str | None = None, as_dms: bool = False,
                   face: str = "L", reading_of: str | None = None) -> dict:
    """Mark, read the instrument at the marked instant, type the readings, save; wait until done.

    ``reading_of``: the star actually sighted when the typed target is a typo.
    """
    if target is not None:
        page.fill("#obs-target", target)
        page.dispatch_event("#obs-target", "change")
    else:  # the app offers the next target once its (asynchronous) refresh has run
        wait_js(page, "document.querySelector('#obs-target').value.trim() !== ''")
    target = page.input_value("#obs-target")
    page.click("#mark")
    utc = page.get_attribute("#marked-utc", "data-utc")
    az, el = instrument.read(reading_of or target, utc)
    az_text, el_text = (dms(az), dms(el)) if as_dms else (f"{az:.6f}", f"{el:.6f}")
    page.fill("#obs-az", az_text)
    page.fill("#obs-el", el_text)
    page.click(f"#face-{face}")
    before = saves(page)
    page.click("#save-sighting")
    wait_js(page, f"Number(document.body.dataset.saves || 0) > {before}")
    return {"target": target, "utc": utc, "azimuth_deg": dms_to_deg(az_text) if as_dms else float(az_text),
            "elevation_deg": dms_to_deg(el_text) if as_dms else float(el_text), "face": face}


def unsynced(page) -> int:
    return int(page.get_attribute("#unsynced", "data-count"))


def set_session_options(page, api_client, session_id: int, options: dict) -> None:
    """Set the session's method options on the server (as a supervisor would) and let the tablet
    read them back through its Sessions list, as it does whenever the list is read."""
    r = api_client.patch(f"/api/v1/sessions/{session_id}", json={"options": options})
    assert r.status_code == 200, r.text
    page.click("#tabs button[data-view=sessions]")
    for key, value in options.items():
        kept = f"(window.starcalField.state.session.options || {{}})[{json.dumps(key)}]"
        wait_js(page, f"JSON.stringify({kept}) === {json.dumps(json.dumps(value))}")


def register_site(api_client, site_name: str, tag: str) -> tuple[dict, dict, dict]:
    """Register, over REST, a site named ``site_name`` at the true site, a base point on it
    ("Pillar A <tag>") and a theodolite (serial "R<tag>"): the ids a tablet can pick."""
    site = api_client.post("/api/v1/sites", json={
        "name": site_name, "latitude_deg": TRUE_SITE.latitude_deg,
        "longitude_deg": TRUE_SITE.longitude_deg, "height_m": TRUE_SITE.height_m}).json()
    bp = api_client.post("/api/v1/base-points", json={
        "name": f"Pillar A {tag}", "site_id": site["id"], "latitude_deg": 40.00012,
        "longitude_deg": 116.30021, "height_m": 51.0}).json()
    inst = api_client.post("/api/v1/instruments", json={
        "kind": "theodolite", "model": "T3", "serial": f"R{tag}"}).json()
    for row in (site, bp, inst):
        assert "id" in row, row
    return site, bp, inst


def reload_offline(ctx, page) -> None:
    """Offline after one visit: the network off, the field app reloaded from the service
    worker, ready, saying it is offline, with the kept register lists in its pickers."""
    wait_js(page, "navigator.serviceWorker && navigator.serviceWorker.controller !== null")
    ctx.set_offline(True)
    page.reload()
    page.wait_for_selector("body[data-ready=true]")
    page.wait_for_selector("#net-status[data-online=false]")
    wait_js(page, "Number(document.body.dataset.registry || 0) > 0")
