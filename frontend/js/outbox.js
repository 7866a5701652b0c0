// The IndexedDB outbox: every sighting is written here first (with a client_id UUID), then
// sent to the server. The server stores a client_id once per session, so a batch that is
// re-sent after a lost answer, a reload or a server restart is never duplicated.
//
// Record: {client_id, session_key, seq, synced: 0|1, server_session_id, data, created_ms}
// where data is the sighting in the exchange format (target, utc, azimuth_deg, ...).

const DB_NAME = "starcal-field";
const DB_VERSION = 1;
const STORE = "sightings";
let dbPromise = null;

function req(r) {
  return new Promise((resolve, reject) => {
    r.onsuccess = () => resolve(r.result);
    r.onerror = () => reject(r.error);
  });
}

export function openDb() {
  if (!dbPromise) {
    dbPromise = new Promise((resolve, reject) => {
      const r = indexedDB.open(DB_NAME, DB_VERSION);
      r.onupgradeneeded = () => {
        const store = r.result.createObjectStore(STORE, { keyPath: "client_id" });
        store.createIndex("session_key", "session_key");
        store.createIndex("synced", "synced");
      };
      r.onsuccess = () => resolve(r.result);
      r.onerror = () => reject(r.error);
    });
  }
  return dbPromise;
}

async function tx(mode) {
  const db = await openDb();
  return db.transaction(STORE, mode).objectStore(STORE);
}

export function uuid() {
  if (crypto.randomUUID) return crypto.randomUUID();
  const b = crypto.getRandomValues(new Uint8Array(16));
  b[6] = (b[6] & 0x0f) | 0x40;
  b[8] = (b[8] & 0x3f) | 0x80;
  const h = [...b].map((x) => x.toString(16).padStart(2, "0")).join("");
  return `${h.slice(0, 8)}-${h.slice(8, 12)}-${h.slice(12, 16)}-${h.slice(16, 20)}-${h.slice(20)}`;
}

/** Store a new sighting locally (durably, before anything else); returns the record. */
export async function addSighting(sessionKey, serverSessionId, data) {
  const client_id = data.client_id || uuid();
  const all = await listSightings(sessionKey);
  const record = {
    client_id,
    session_key: sessionKey,
    server_session_id: serverSessionId,
    seq: all.length ? Math.max(...all.map((r) => r.seq)) + 1 : 1,
    synced: 0,
    data: { ...data, client_id },
    created_ms: Date.now(),
  };
  const store = await tx("readwrite");
  await req(store.add(record));
  await new Promise((resolve, reject) => {
    store.transaction.oncomplete = resolve;
    store.transaction.onerror = () => reject(store.transaction.error);
  });
  return record;
}

export async function listSightings(sessionKey) {
  const store = await tx("readonly");
  const rows = await req(store.index("session_key").getAll(sessionKey));
  return rows.sort((a, b) => a.seq - b.seq);
}

export async function unsynced() {
  const store = await tx("readonly");
  return req(store.index("synced").getAll(0));
}

export async function unsyncedCount() {
  const store = await tx("readonly");
  return req(store.index("synced").count(0));
}

export async function markSynced(clientIds) {
  const store = await tx("readwrite");
  for (const id of clientIds) {
    const rec = await req(store.get(id));
    if (rec && !rec.synced) {
      rec.synced = 1;
      store.put(rec);
    }
  }
  await new Promise((resolve) => { store.transaction.oncomplete = resolve; });
}

/** Keep the server's 4xx problems with a record; it is left out of later batches until discarded. */
export async function markRejected(clientId, problems) {
  const store = await tx("readwrite");
  const rec = await req(store.get(clientId));
  if (rec) {
    rec.rejected = problems;
    store.put(rec);
  }
  await new Promise((resolve) => { store.transaction.oncomplete = resolve; });
}

/** Remove a sighting the server refused (the crew decides; nothing is removed silently). */
export async function discard(clientId) {
  const store = await tx("readwrite");
  const rec = await req(store.get(clientId));
  if (rec && !rec.synced) store.delete(clientId);
  await new Promise((resolve) => { store.transaction.oncomplete = resolve; });
}

/** Give the records of a session started offline the id the server gave it. */
export async function assignSession(sessionKey, serverSessionId) {
  const rows = await listSightings(sessionKey);
  const store = await tx("readwrite");
  for (const rec of rows) {
    if (rec.server_session_id == null) {
      rec.server_session_id = serverSessionId;
      store.put(rec);
    }
  }
  await new Promise((resolve) => { store.transaction.oncomplete = resolve; });
}

/** Give a sighting still on the tablet another target (the crew's one-touch correction). */
export async function retarget(clientId, target) {
  const store = await tx("readwrite");
  const rec = await req(store.get(clientId));
  if (rec && !rec.synced) {
    rec.data = { ...rec.data, target };
    store.put(rec);
  }
  await new Promise((resolve) => { store.transaction.oncomplete = resolve; });
  return [];
}

/** Note that a stored sighting was excluded on the server (with the reason): the tablet leaves
 *  it out of its own live results, as the server does. */
export async function markExcluded(clientId, reason) {
  const store = await tx("readwrite");
  const rec = await req(store.get(clientId));
  if (rec) {
    rec.excluded = reason;
    store.put(rec);
  }
  await new Promise((resolve) => { store.transaction.oncomplete = resolve; });
}
