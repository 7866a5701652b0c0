// Outbox → server. Runs at start-up, when the browser comes back online, on a timer and after
// every new sighting (Background Sync is not relied on). One batch per session; the answer
// lists the stored records by client_id, and only those are marked synced.

import { call } from "./api.js";
import { markRejected, markSynced, unsynced, unsyncedCount } from "./outbox.js";
import { createPendingSessions } from "./sessions.js";

let running = null;
const listeners = new Set();
export let lastError = null;

export function onSyncChange(fn) {
  listeners.add(fn);
}

async function notify() {
  const n = await unsyncedCount();
  for (const fn of listeners) fn(n, lastError);
}

async function syncBatch(sessionId, records) {
  const body = records.map((r) => r.data);
  const res = await call("POST", `/api/v1/sessions/${sessionId}/sightings`, body);
  if (!res.ok) return res;
  const stored = Array.isArray(res.data) ? res.data : res.data?.sightings || res.data?.items || [res.data];
  const ids = new Set(stored.map((s) => s?.client_id).filter(Boolean));
  await markSynced(records.filter((r) => ids.has(r.client_id)).map((r) => r.client_id));
  return res;
}

/** Send everything unsynced; resolves to the number still unsynced. Never runs twice at once. */
export function syncNow() {
  if (!running) {
    running = (async () => {
      try {
        lastError = null;
        const sessionProblems = await createPendingSessions();
        if (sessionProblems.length) lastError = { status: 422, problems: sessionProblems };
        const pending = await unsynced();
        const bySession = new Map();
        for (const r of pending) {
          if (r.server_session_id == null || r.rejected) continue;
          if (!bySession.has(r.server_session_id)) bySession.set(r.server_session_id, []);
          bySession.get(r.server_session_id).push(r);
        }
        for (const [sid, recs] of bySession) {
          recs.sort((a, b) => a.seq - b.seq);
          for (let i = 0; i < recs.length; i += 200) {
            const batch = recs.slice(i, i + 200);
            let res = await syncBatch(sid, batch);
            if (res.status === 422) {
              // the problems name sightings[k]: keep them aside with their messages, send the rest
              const bad = new Map();
              for (const p of res.problems) {
                const m = /^sightings\[(\d+)\]\.?(.*)$/.exec(p.field || "");
                if (!m) continue;
                const rec = batch[Number(m[1])];
                if (!rec) continue;
                if (!bad.has(rec.client_id)) bad.set(rec.client_id, []);
                bad.get(rec.client_id).push({ field: m[2] || null, message: p.message });
              }
              for (const [cid, problems] of bad) await markRejected(cid, problems);
              const rest = batch.filter((r) => !bad.has(r.client_id));
              // the banner names each by the tablet's own number (seq), the record keeps its field
              const seqOf = new Map(batch.map((r) => [r.client_id, r.seq]));
              const named = [...bad].flatMap(([cid, ps]) => ps.map((p) => ({ ...p,
                field: `sightings[${seqOf.get(cid) - 1}]${p.field ? `.${p.field}` : ""}` })));
              lastError = bad.size ? { status: 422, problems: named, rejected: [...bad.keys()] } : res;
              if (bad.size && rest.length) {
                res = await syncBatch(sid, rest);
                if (!res.ok) lastError = res;
              }
              if (!bad.size) break;
            } else if (!res.ok) {
              lastError = res;
              break;
            }
          }
        }
      } catch (e) {
        lastError = { status: 0, problems: [{ field: null, message: String(e) }] };
      } finally {
        running = null;
        await notify();
      }
      return unsyncedCount();
    })();
  }
  return running;
}

export function startSync(intervalMs = 15000) {
  window.addEventListener("online", () => syncNow());
  setInterval(() => { if (navigator.onLine) syncNow(); }, intervalMs);
  return syncNow();
}

export { notify as refreshSyncStatus };
