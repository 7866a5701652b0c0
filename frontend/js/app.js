// StarCal field app: start-up, header (network, unsynced count, clock, language, night mode),
// sign-in, session setup and the stored result. Planning is in plan.js, observing in observe.js.

import { label } from "../enums.js";
import { LANGUAGES, applyI18n, getLanguage, setLanguage, t } from "../i18n.js";
import * as api from "./api.js";
import { formatDms, parseAngle } from "./angles.js";
import * as clock from "./clock.js";
import * as outbox from "./outbox.js";
import { initObserve, refreshObserve } from "./observe.js";
import { initPlan, refreshPlan } from "./plan.js";
import { initNetStatus, probe, render as renderNet } from "./netstatus.js";
import { initRegistry, loadRegistry, pickedIds, pickedSite, renderRegistry } from "./registry.js";
import { refreshSessionList } from "./sessionlist.js";
import { arcMode } from "./pairguard.js";
import { addPending, noteFor } from "./sessions.js";
import { resetSession, save, state } from "./state.js";
import { initSubmit, refreshSubmit } from "./submit.js";
import { onSyncChange, startSync, syncNow } from "./sync.js";
import { $, $$, banner, clearProblems, fmt, h, initHeaderMenu, problemText, readValue, showProblems, table } from "./ui.js";
import { keepAwake } from "./wakelock.js";

const VIEWS = ["login", "setup", "plan", "observe", "results", "sessions"];

export function show(view) {
  for (const v of VIEWS) $(`#view-${v}`).hidden = v !== view;
  for (const b of $$("#tabs button")) b.setAttribute("aria-current", b.dataset.view === view ? "page" : "false");
  $("#tabs").hidden = view === "login";
  $("#logout").hidden = view === "login";
  keepAwake(view === "observe");
  if (view !== "login") {
    state.view = view;
    save();
  }
  if (view === "plan") refreshPlan();
  if (view === "observe") refreshObserve();
  if (view === "setup") refreshSetup();
  if (view === "results") refreshSubmit();
  if (view === "sessions") refreshSessionList(show);
}

// --- header ----------------------------------------------------------------------------

export async function renderUnsynced(n) {
  const count = n ?? (await outbox.unsyncedCount());
  const el = $("#unsynced");
  el.dataset.count = String(count);
  el.textContent = count ? t("status.unsynced", { n: count }) : t("status.synced_all");
}

function renderClock() {
  const c = clock.clockState();
  $("#clock-status").textContent = c
    ? t("status.clock", { ms: Math.round(c.offset_ms), rtt: Math.round(c.rtt_ms / 2) })
    : t("status.clock_unknown");
}

async function measureClock() {
  try {
    await clock.measureOffset("/api/v1/time", 5);
  } catch (_e) { /* offline: the kept offset stays in use */ }
  renderClock();
}

function setNight(on) {
  document.body.classList.toggle("night", on);
  document.documentElement.classList.toggle("night", on); // the page-wide red filter (night-mode.js)
  $("#night").setAttribute("aria-pressed", String(on));
  localStorage.setItem("starcal.night", on ? "1" : "0");
}

function initHeader() {
  initHeaderMenu();
  const sel = $("#lang");
  sel.replaceChildren(...Object.entries(LANGUAGES).map(([k, v]) => h("option", { value: k }, v)));
  sel.value = getLanguage();
  sel.addEventListener("change", () => setLanguage(sel.value));
  document.addEventListener("starcal:language", () => {
    renderAll();
  });
  $("#night").addEventListener("click", () => setNight(!document.body.classList.contains("night")));
  setNight(localStorage.getItem("starcal.night") === "1");
  $("#unsynced").addEventListener("click", () => { probe(); syncNow(); });
  $("#logout").addEventListener("click", () => {
    api.forgetLogin();
    show("login");
  });
  initNetStatus();
  window.addEventListener("online", () => measureClock());
  window.addEventListener("starcal:saved", () => renderUnsynced());
  onSyncChange((n, err) => {
    renderUnsynced(n);
    if (err && err.status === 401) {
      banner(t("errors.auth"));
      show("login");
    } else if (err && err.status >= 400) {
      banner(err.problems.map(problemText).join(" · "));
    }
  });
}

function renderAll() {
  applyI18n(document);
  renderNet();
  renderUnsynced();
  renderClock();
  renderRegistry();
  const view = VIEWS.find((v) => !$(`#view-${v}`).hidden);
  if (view === "plan") refreshPlan();
  if (view === "observe") refreshObserve();
  if (view === "setup") refreshSetup();
  if (view === "results") refreshSubmit();
  if (view === "sessions") refreshSessionList(show);
}

// --- sign-in ---------------------------------------------------------------------------

function initLogin() {
  $("#login-form").addEventListener("submit", async (ev) => {
    ev.preventDefault();
    const form = $("#login-form");
    clearProblems(form);
    const button = $("#login-submit");
    button.disabled = true;
    button.setAttribute("aria-busy", "true");
    button.textContent = t("login.busy");
    let r;
    try {
      r = await api.login($("#login-username").value.trim(), $("#login-password").value);
    } finally {
      button.disabled = false;
      button.removeAttribute("aria-busy");
      button.textContent = t("login.submit");
    }
    if (!r.ok) {
      showProblems(form, r.status === 401 || r.status === 400 ? [{ field: null, message: t("login.failed") }] : r.problems);
      return;
    }
    banner("");
    await afterLogin();
  });
}

let clockTimer = null;

async function afterLogin() {
  measureClock();
  clockTimer ??= setInterval(() => { if (navigator.onLine) measureClock(); }, 10 * 60 * 1000);
  startSync();
  show(state.session ? state.view || "observe" : "setup");
  loadRegistry();
}

// --- session setup ---------------------------------------------------------------------

function refreshSetup() {
  const user = api.user();
  $("#setup-observer").value = user?.username || "";
  const s = state.session;
  const method = s && (s.method === "arc_length"
    ? `${t("setup.method.arc_length")} · ${label("mode", arcMode(s))}` : t(`setup.method.${s.method}`));
  $("#current-session").textContent = s ? t("setup.current", { id: s.id ?? t("setup.pending_id"), method }) : "";
  $("#setup-start").textContent = s ? t("setup.new") : t("setup.start");
  if (s) {
    document.body.dataset.method = s.method;
    $("#meteo-t").value = s.meteo.temperature_c;
    $("#meteo-p").value = s.meteo.pressure_hpa;
    $("#meteo-rh").value = Math.round(s.meteo.relative_humidity * 100);
  }
}

function readMeteo(problems) {
  const tc = readValue($("#meteo-t"), problems);
  const p = readValue($("#meteo-p"), problems);
  const rh = readValue($("#meteo-rh"), problems);
  return { temperature_c: tc, pressure_hpa: p, relative_humidity: rh === null ? null : rh / 100 };
}

function locate() {
  const status = $("#locate-status");
  if (!navigator.geolocation) {
    status.textContent = t("setup.locate_failed", { why: "no geolocation" });
    return;
  }
  status.textContent = t("setup.locating");
  navigator.geolocation.getCurrentPosition(
    (pos) => {
      $("#setup-lat").value = formatDms(pos.coords.latitude, 1);
      $("#setup-lon").value = formatDms(pos.coords.longitude, 1);
      if (pos.coords.altitude !== null && pos.coords.altitude !== undefined) {
        $("#setup-height").value = pos.coords.altitude.toFixed(0);
      }
      $("#setup-approx").checked = true;
      status.textContent = t("setup.located", { acc: Math.round(pos.coords.accuracy) });
    },
    (err) => { status.textContent = t("setup.locate_failed", { why: err.message || err.code }); },
    { enableHighAccuracy: true, timeout: 15000, maximumAge: 60000 },
  );
}

function initSetup() {
  $("#setup-locate").addEventListener("click", locate);
  $("#setup-method").addEventListener("change", () => { document.body.dataset.method = $("#setup-method").value; });
  $("#meteo-update").addEventListener("click", async () => {
    const form = $("#setup-form");
    clearProblems(form);
    const problems = [];
    const meteo = readMeteo(problems);
    if (problems.length) return showProblems(form, problems);
    if (!state.session) return;
    state.session.meteo = meteo;
    save();
    banner(t("setup.meteo_updated"));
    if (state.session.id === null) return; // the sightings carry it; the session is created later
    const r = await api.call("PATCH", `/api/v1/sessions/${state.session.id}`, meteo);
    if (!r.ok && r.status >= 400) showProblems(form, r.problems);
  });
  $("#setup-form").addEventListener("submit", async (ev) => {
    ev.preventDefault();
    const form = $("#setup-form");
    clearProblems(form);
    const problems = [];
    const lat = readValue($("#setup-lat"), problems);
    const lon = readValue($("#setup-lon"), problems);
    const height = readValue($("#setup-height"), problems);
    const meteo = readMeteo(problems);
    if (problems.length) return showProblems(form, problems);
    const method = $("#setup-method").value;
    const instrumentText = $("#setup-instrument-text").value.trim();
    const registered = pickedSite();
    const site = registered
      ? { latitude_deg: registered.latitude_deg, longitude_deg: registered.longitude_deg,
        height_m: registered.height_m, approximate: registered.approximate }
      : { latitude_deg: lat, longitude_deg: lon, height_m: height, approximate: $("#setup-approx").checked };
    /** @type {Record<string, any>} */
    const body = {
      method,
      title: [instrumentText, api.user()?.username].filter(Boolean).join(" · ") || null,
      ...(registered ? {} : { site }), // a registered site goes by its id (pickedIds)
      ...pickedIds(),
      ...meteo,
      // arc length: the reduction mode the crew chose, kept in the session's options (and so
      // in a session created offline, whose body waits in the pending list)
      ...(method === "arc_length" ? { options: { mode: $("#setup-arc-mode").value } } : {}),
    };
    const key = outbox.uuid();
    body.notes = noteFor(key);
    body.started_at = clock.isoUtc(clock.nowMs()); // the tablet's instant, kept when created offline
    const r = await api.call("POST", "/api/v1/sessions", body);
    if (!r.ok && r.status !== 0) {
      if (r.status === 401) { banner(t("errors.auth")); show("login"); return; }
      return showProblems(form, r.problems);
    }
    if (r.status === 0) addPending(key, body); // offline: created on the server by the next sync
    const id = r.ok ? r.data.id : null;
    resetSession({ key, id, method, title: body.title, site, meteo, options: body.options || {},
      created_ms: Date.now(), started_at: body.started_at, status: "draft" });
    document.body.dataset.method = method;
    banner(id === null ? t("setup.pending") : t("setup.started", { id }));
    show(id === null ? "observe" : "plan");
  });
}

// --- stored result ---------------------------------------------------------------------

function initResults() {
  $("#reduce").addEventListener("click", async () => {
    const box = $("#view-results");
    clearProblems(box);
    if (!state.session) return;
    await syncNow();
    const left = (await outbox.listSightings(state.session.key)).filter((r) => !r.synced).length;
    if (left || state.session.id === null) {
      return showProblems(box, [{ field: null, message: t("results.need_sync", { n: left }) }]);
    }
    const r = await api.call("POST", `/api/v1/sessions/${state.session.id}/reduce`, { options: {} });
    if (!r.ok) return showProblems(box, r.problems);
    renderResult(r.data);
  });
}

function renderResult(red) {
  const rep = red.report || {};
  const out = $("#result-summary");
  const lines = [h("p", { class: "note", id: "result-version" }, t("results.stored", { v: red.version }))];
  if (rep.method === "arc_length") {
    lines.push(h("p", { class: "live", id: "result-delta", "data-value": rep.pointing_error_arcsec },
      `${t("results.pointing")} = ${fmt(rep.pointing_error_arcsec, 2)}″, ${t("results.sigma")} = ${fmt(rep.sigma_arcsec, 2)}″, n = ${rep.n_pairs}`));
  } else if (rep.method === "equal_altitude") {
    lines.push(h("p", { class: "live", id: "result-m0", "data-value": rep.unit_weight_rms_arcsec },
      `${t("results.latitude")} ${formatDms(rep.latitude_deg, 2)} (±${fmt(rep.sigma_latitude_arcsec, 2)}″) · `
      + `${t("results.longitude")} ${formatDms(rep.longitude_deg, 2)} (±${fmt(rep.sigma_longitude_s, 3)} s) · `
      + `${t("results.m0")} = ${fmt(rep.unit_weight_rms_arcsec, 2)}″`));
  }
  for (const w of rep.warnings || []) lines.push(h("p", { class: "note" }, w));
  out.replaceChildren(...lines);
  const checks = rep.checks || [];
  table($("#checks-table"), [t("results.rule"), t("results.value"), t("results.limit"), t("results.passed")],
    checks.map((c) => ({ cells: [label("rule", c.rule), typeof c.value === "number" ? fmt(c.value, 3) : String(c.value), `${c.limit} ${c.unit || ""}`, c.passed ? "✓" : "✗"], c })),
    (r) => (r.c.passed ? "" : "flag"));
}

// --- start-up --------------------------------------------------------------------------

async function boot() {
  applyI18n(document);
  document.documentElement.lang = getLanguage();
  initHeader();
  initLogin();
  initRegistry();
  initSetup();
  initPlan();
  initObserve();
  initResults();
  initSubmit();
  document.addEventListener("starcal:reduced", (ev) => renderResult(/** @type {CustomEvent} */ (ev).detail));
  $("#sessions-refresh").addEventListener("click", () => refreshSessionList(show));
  for (const b of $$("#tabs button")) b.addEventListener("click", () => show(b.dataset.view));
  renderClock();
  renderUnsynced();
  if (state.session) document.body.dataset.method = state.session.method;
  else document.body.dataset.method = $("#setup-method").value;
  if (navigator.storage && navigator.storage.persist) {
    navigator.storage.persist().then((ok) => { document.body.dataset.persisted = String(ok); }).catch(() => {});
  }
  if ("serviceWorker" in navigator) {
    navigator.serviceWorker.register("/sw.js", { scope: "/" }).catch(() => {});
  }
  if (api.token()) await afterLogin();
  else show("login");
  document.body.dataset.ready = "true";
}

window.starcalField = { state, outbox, syncNow, parseAngle, nowMs: clock.nowMs };
boot();
