// The Sessions view: the signed-in observer's sessions on the server (GET /api/v1/sessions
// filtered by /auth/me) with the ones still only on this tablet, their status and the
// supervisor's comment; "Open" makes one the current session (with its own plan, if this
// tablet made one). The last list read is kept for offline use.

import { t } from "../i18n.js";
import * as api from "./api.js";
import "./loop_messages.js";
import { registeredSite } from "./registry.js";
import { pendingSessions } from "./sessions.js";
import { resetSession, save, state } from "./state.js";
import { rememberServerSession, statusText } from "./submit.js";
import { $, h, table } from "./ui.js";

const KEPT = "starcal.session_list";
const KEY_IN_NOTES = /StarCal field app session ([0-9a-f-]{36})/;

function kept() {
  try { return JSON.parse(localStorage.getItem(KEPT)) || []; } catch (_e) { return []; }
}

async function readList() {
  let me = null;
  const who = await api.call("GET", "/api/v1/auth/me");
  if (who.ok) me = who.data;
  if (!me) return { rows: kept(), offline: who.status === 0, problems: who.status === 0 ? [] : who.problems };
  const r = await api.call("GET", `/api/v1/sessions?observer_id=${me.id}&limit=200`);
  if (!r.ok) return { rows: kept(), offline: r.status === 0, problems: r.status === 0 ? [] : r.problems };
  localStorage.setItem(KEPT, JSON.stringify(r.data));
  return { rows: r.data, offline: false, problems: [] };
}

function sessionFromServer(s) {
  const key = KEY_IN_NOTES.exec(s.notes || "")?.[1] || `server-${s.id}`;
  return {
    key, id: s.id, method: s.method, title: s.title, site: s.site || registeredSite(s.site_id), status: s.status,
    options: s.options || {},
    review_comment: s.review_comment || "", approved_reduction_version: s.approved_reduction_version ?? null,
    meteo: { temperature_c: s.temperature_c ?? 10, pressure_hpa: s.pressure_hpa ?? 1013, relative_humidity: s.relative_humidity ?? 0.5 },
    started_at: s.started_at, created_ms: Date.parse(s.created_at),
  };
}

function open(s, onOpen) {
  if (state.session?.id === s.id) rememberServerSession(s);
  else {
    resetSession(sessionFromServer(s));
    if (s.method === "arc_length") state.arc.step = s.n_sightings; // the guided sequence goes on
    save();
  }
  document.body.dataset.method = s.method;
  onOpen(s.status === "returned" ? "results" : "observe");
}

export async function refreshSessionList(onOpen) {
  const status = $("#sessions-status");
  status.textContent = t("loop.listing");
  const { rows, offline, problems } = await readList();
  status.textContent = offline ? t("loop.offline_list") : problems.map((p) => p.message).join(" · ");
  const tabletOnly = pendingSessions().map((p) => ({ pending: true, key: p.key, method: p.body.method, started_at: p.body.started_at }));
  const all = [...tabletOnly, ...rows];
  $("#sessions-none").hidden = all.length > 0;
  table($("#sessions-table"),
    [t("loop.col.id"), t("loop.col.method"), t("loop.col.started"), t("loop.col.sightings"), t("loop.col.status"), t("loop.col.comment"), ""],
    all.map((s) => {
      const current = s.pending ? state.session?.key === s.key : state.session?.id === s.id;
      const action = s.pending ? h("span", { class: "note" }, t("loop.tablet_only"))
        : h("button", { type: "button", class: "open-session", "data-session-id": String(s.id) }, t("loop.open"));
      if (!s.pending) action.addEventListener("click", () => open(s, onOpen));
      const statusCell = h("span", { class: `status status-${s.pending ? "pending" : s.status}`, "data-status": s.pending ? "pending" : s.status },
        s.pending ? statusText(null) : statusText(s.status), current ? ` (${t("loop.current")})` : "");
      return {
        s, current,
        cells: [s.pending ? "—" : s.id, t(`setup.method.${s.method}`), (s.started_at || s.created_at || "").slice(0, 16).replace("T", " "),
          s.pending ? "—" : s.n_sightings, statusCell, s.review_comment || "", action],
      };
    }),
    (r) => [r.current ? "current" : "", r.s.status === "returned" ? "flag" : ""].filter(Boolean).join(" "));
  const heads = [...$("#sessions-table").querySelectorAll("thead th")].map((th) => th.textContent);
  for (const tr of $("#sessions-table").querySelectorAll("tbody tr")) {
    tr.setAttribute("data-row", "session");
    // each cell names its column: a phone shows a row as a card (css/field.css), the header hidden
    tr.querySelectorAll("td").forEach((td, i) => td.setAttribute("data-label", heads[i] || ""));
  }
  const current = rows.find((s) => s.id === state.session?.id);
  if (current) rememberServerSession(current);
}
