// Submit for review, withdraw, and the last check before submitting (Results view).
//
// The server's lifecycle (docs/api.md): draft → submitted (frozen) → approved | returned;
// the observer withdraws with PATCH {"status": "draft"}; a returned session takes sightings
// again and is submitted again. Before submitting the tablet syncs, then refuses while any
// sighting is not on the server or was refused by it, and offers "reduce, then submit" when
// the newest stored reduction did not use the session's current sightings (the supervisor
// could not approve it).

import { t } from "../i18n.js";
import * as api from "./api.js";
import "./loop_messages.js";
import * as outbox from "./outbox.js";
import { save, state } from "./state.js";
import { syncNow } from "./sync.js";
import { $, h } from "./ui.js";

export const FROZEN = new Set(["submitted", "approved"]);

export function statusText(status) {
  return t(`loop.status.${status || "pending"}`);
}

/** Keep the server's view of the current session (status, comment) on the tablet. */
export function rememberServerSession(s) {
  if (!state.session || state.session.id !== s.id) return;
  state.session.status = s.status;
  state.session.review_comment = s.review_comment || "";
  state.session.approved_reduction_version = s.approved_reduction_version ?? null;
  state.session.options = s.options || {}; // e.g. mode, max_gap_s (js/pairguard.js)
  save();
}

/** What stands between the current session and a submission: {problems[], unreduced}. */
export async function lastCheck() {
  const s = state.session;
  await syncNow();
  const recs = await outbox.listSightings(s.key);
  const problems = [];
  const rejected = recs.filter((r) => r.rejected).length;
  const unsynced = recs.filter((r) => !r.synced && !r.rejected).length;
  if (rejected) problems.push(t("loop.rejected", { n: rejected }));
  if (s.id === null) return { problems: [t("loop.need_server"), ...problems], unreduced: null };
  if (unsynced) problems.push(t("loop.unsynced", { n: unsynced }));
  const [sightings, reductions] = await Promise.all([
    api.call("GET", `/api/v1/sessions/${s.id}/sightings`),
    api.call("GET", `/api/v1/sessions/${s.id}/reductions`),
  ]);
  if (sightings.status === 0 || reductions.status === 0) return { problems: [t("loop.need_server"), ...problems], unreduced: null };
  if (!sightings.ok) return { problems: [...problems, ...sightings.problems.map((p) => p.message)], unreduced: null };
  if (!reductions.ok) return { problems: [...problems, ...reductions.problems.map((p) => p.message)], unreduced: null };
  const used = sightings.data.filter((x) => !x.excluded).map((x) => x.id).sort((a, b) => a - b);
  if (!used.length) problems.push(t("loop.no_sightings"));
  const newest = reductions.data.reduce((a, b) => (!a || b.version > a.version ? b : a), null);
  const reduced = newest && JSON.stringify([...newest.sighting_ids].sort((a, b) => a - b)) === JSON.stringify(used);
  const unreduced = reduced || !used.length ? null
    : t("loop.unreduced", { n: used.length, v: newest ? newest.version : t("loop.unreduced_none") });
  return { problems, unreduced };
}

function show(lines, { offerReduce = false } = {}) {
  $("#submit-check").replaceChildren(...lines.map((x) => h("li", {}, x)));
  $("#reduce-submit").hidden = !offerReduce;
}

async function setStatus(status) {
  const s = state.session;
  const r = await api.call("PATCH", `/api/v1/sessions/${s.id}`, { status });
  if (!r.ok) {
    show(r.status === 0 ? [t("loop.need_server")] : r.problems.map((p) => p.message));
    return false;
  }
  rememberServerSession(r.data);
  return true;
}

function busy(on) {
  for (const id of ["#submit-session", "#withdraw-session", "#reduce-submit"]) $(id).disabled = on;
  $("#submit-box").setAttribute("aria-busy", String(on));
}

async function submit({ reduceFirst = false } = {}) {
  if (!state.session) return;
  busy(true);
  try {
    show([t("loop.checking")]);
    const check = await lastCheck();
    if (check.problems.length) return show(check.problems);
    if (check.unreduced && !reduceFirst) return show([check.unreduced], { offerReduce: true });
    if (check.unreduced) {
      const red = await api.call("POST", `/api/v1/sessions/${state.session.id}/reduce`, { options: {} });
      if (!red.ok) return show(red.status === 0 ? [t("loop.need_server")] : red.problems.map((p) => p.message));
      document.dispatchEvent(new CustomEvent("starcal:reduced", { detail: red.data }));
    }
    if (await setStatus("submitted")) show([t("loop.submitted", { id: state.session.id })]);
  } finally {
    busy(false);
    renderSubmit();
  }
}

async function withdraw() {
  busy(true);
  try {
    if (await setStatus("draft")) show([t("loop.withdrawn", { id: state.session.id })]);
  } finally {
    busy(false);
    renderSubmit();
  }
}

/** The current session's status, the supervisor's comment, and which button applies. */
export function renderSubmit() {
  const s = state.session;
  $("#submit-box").hidden = !s;
  if (!s) return;
  const status = s.id === null ? null : s.status || "draft";
  const el = $("#session-status");
  el.textContent = t("loop.session_status", { id: s.id ?? t("setup.pending_id"), status: statusText(status) });
  el.dataset.status = status || "pending";
  const comment = $("#review-comment");
  comment.hidden = !(status === "returned" && s.review_comment);
  comment.textContent = comment.hidden ? "" : t("loop.returned_comment", { comment: s.review_comment });
  $("#approved-note").textContent = status === "approved" ? t("loop.approved_note", { v: s.approved_reduction_version ?? "—" }) : "";
  $("#submit-session").hidden = FROZEN.has(status);
  $("#withdraw-session").hidden = status !== "submitted";
  if (FROZEN.has(status)) $("#reduce-submit").hidden = true;
}

/** Read the current session's status from the server (quietly offline). */
export async function refreshSubmit() {
  renderSubmit();
  const s = state.session;
  if (!s || s.id === null) return;
  const r = await api.call("GET", `/api/v1/sessions/${s.id}`);
  if (r.ok) rememberServerSession(r.data);
  renderSubmit();
}

export function initSubmit() {
  $("#submit-session").addEventListener("click", () => submit());
  $("#reduce-submit").addEventListener("click", () => submit({ reduceFirst: true }));
  $("#withdraw-session").addEventListener("click", () => withdraw());
}
