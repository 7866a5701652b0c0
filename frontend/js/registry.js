// Registered sites, base points and instruments on the session set-up: read from the register
// (GET /api/v1/sites, /api/v1/base-points, /api/v1/instruments), the last lists read kept in
// localStorage so the pickers work offline. A picked site fills (and locks) the coordinates
// and the session is created with its id; "typed below" keeps the inline site.

import { t } from "../i18n.js";
import { call } from "./api.js";
import { formatDms } from "./angles.js";
import { $, h } from "./ui.js";
import "./registry_messages.js";

const LISTS = { sites: "/api/v1/sites", base_points: "/api/v1/base-points", instruments: "/api/v1/instruments" };
const lists = { sites: [], base_points: [], instruments: [] };
const COORDS = ["#setup-lat", "#setup-lon", "#setup-height"];

function kept(name) {
  try { return JSON.parse(localStorage.getItem(`starcal.${name}`)) || []; } catch (_e) { return []; }
}

async function read(name) {
  const r = await call("GET", LISTS[name]);
  if (r.ok && Array.isArray(r.data)) {
    localStorage.setItem(`starcal.${name}`, JSON.stringify(r.data));
    return r.data;
  }
  return kept(name);
}

function option(value, text, key) {
  return h("option", { value, "data-i18n": key }, key ? t(key) : text);
}

function fillInstruments() {
  const sel = $("#setup-instrument");
  const was = sel.value;
  sel.replaceChildren(option("", "", "setup.instrument_none"),
    ...lists.instruments.map((i) => option(String(i.id), `${i.kind} ${i.model || ""} #${i.serial}`)));
  sel.value = lists.instruments.some((i) => String(i.id) === was) ? was : "";
}

function fillSites() {
  const sel = $("#setup-site");
  const was = sel.value;
  sel.replaceChildren(option("", "", "registry.site_typed"),
    ...lists.sites.map((s) => option(String(s.id),
      `${s.name} (${formatDms(s.latitude_deg, 0)}, ${formatDms(s.longitude_deg, 0)})`)));
  sel.value = lists.sites.some((s) => String(s.id) === was) ? was : "";
}

function fillBasePoints() {
  const sel = $("#setup-base-point");
  const was = sel.value;
  const site = $("#setup-site").value;
  const shown = lists.base_points.filter((b) => !site || b.site_id === null || String(b.site_id) === site);
  sel.replaceChildren(option("", "", "registry.base_point_none"),
    ...shown.map((b) => option(String(b.id), b.name)));
  sel.value = shown.some((b) => String(b.id) === was) ? was : "";
}

/** A registered site's coordinates by id from the kept list ({} when unknown to this tablet). */
export function registeredSite(id) {
  const s = (lists.sites.length ? lists.sites : kept("sites")).find((x) => x.id === id);
  return s ? { latitude_deg: s.latitude_deg, longitude_deg: s.longitude_deg, height_m: s.height_m, approximate: s.approximate } : {};
}

/** The picked registered site, or null (coordinates typed). */
export function pickedSite() {
  const id = $("#setup-site").value;
  return lists.sites.find((s) => String(s.id) === id) || null;
}

/** The ids the session is created with: {site_id?, base_point_id?, instrument_id?}. */
export function pickedIds() {
  const out = {};
  const site = pickedSite();
  if (site) out.site_id = site.id;
  const bp = $("#setup-base-point").value;
  if (bp) out.base_point_id = Number(bp);
  const inst = $("#setup-instrument").value;
  if (inst) out.instrument_id = Number(inst);
  return out;
}

function onSite() {
  const site = pickedSite();
  for (const sel of COORDS) $(sel).readOnly = Boolean(site);
  $("#setup-approx").disabled = Boolean(site);
  $("#setup-locate").disabled = Boolean(site);
  if (site) {
    $("#setup-lat").value = formatDms(site.latitude_deg, 2);
    $("#setup-lon").value = formatDms(site.longitude_deg, 2);
    $("#setup-height").value = String(site.height_m);
    $("#setup-approx").checked = site.approximate;
  }
  $("#site-source").textContent = site ? t("registry.site_locked", { name: site.name }) : "";
  fillBasePoints();
}

function onBasePoint() {
  const bp = lists.base_points.find((b) => String(b.id) === $("#setup-base-point").value);
  if (bp && bp.site_id !== null && !$("#setup-site").value && lists.sites.some((s) => s.id === bp.site_id)) {
    $("#setup-site").value = String(bp.site_id);
    onSite();
  }
}

/** Read the three lists (the kept ones when the server cannot be reached) and fill the pickers. */
export async function loadRegistry() {
  const [sites, basePoints, instruments] = await Promise.all(Object.keys(LISTS).map(read));
  Object.assign(lists, { sites, base_points: basePoints, instruments });
  fillInstruments();
  fillSites();
  onSite();
  document.body.dataset.registry = String(sites.length + basePoints.length + instruments.length);
}

/** Redraw the picker texts in the current language. */
export function renderRegistry() {
  fillSites();
  fillBasePoints();
  const site = pickedSite();
  $("#site-source").textContent = site ? t("registry.site_locked", { name: site.name }) : "";
}

export function initRegistry() {
  for (const name of Object.keys(LISTS)) lists[name] = kept(name);
  $("#setup-site").addEventListener("change", onSite);
  $("#setup-base-point").addEventListener("change", onBasePoint);
}
