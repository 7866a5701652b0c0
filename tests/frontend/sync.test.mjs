// frontend/js/sync.js (+ sessions.js) against a fake StarCal server that stores a client_id
// once per session, as the real one does: batches of 200, a lost answer re-sent, a 422 naming
// sightings[k] kept aside with its message, a session started offline created first.
// The truth is the server's own ledger: 0 lost, 0 duplicated.
import assert from "node:assert/strict";
import { test } from "node:test";
import "./env.mjs";
import * as outbox from "../../frontend/js/outbox.js";
import { addPending, noteFor } from "../../frontend/js/sessions.js";
import { lastError, syncNow } from "../../frontend/js/sync.js";

const server = { sessions: new Map([[5, { id: 5, method: "arc_length", notes: "", rows: new Map() }]]), posts: [], loseNextAnswer: false, down: false };

function json(status, body) {
  return new Response(JSON.stringify(body), { status, headers: { "content-type": "application/json" } });
}

globalThis.fetch = async (url, init = {}) => {
  if (server.down) throw new TypeError("Failed to fetch");
  const { pathname, searchParams } = new URL(url, "http://tablet.local");
  const method = init.method || "GET";
  if (pathname === "/api/v1/sessions" && method === "GET") {
    return json(200, [...server.sessions.values()].filter((s) => s.method === searchParams.get("method"))
      .map(({ rows, ...s }) => s));
  }
  if (pathname === "/api/v1/sessions" && method === "POST") {
    const body = JSON.parse(init.body);
    const id = Math.max(...server.sessions.keys()) + 1;
    server.sessions.set(id, { id, method: body.method, notes: body.notes, rows: new Map() });
    return json(201, { id, method: body.method, notes: body.notes });
  }
  const m = /^\/api\/v1\/sessions\/(\d+)\/sightings$/.exec(pathname);
  if (m && method === "POST") {
    const s = server.sessions.get(Number(m[1]));
    const batch = JSON.parse(init.body);
    server.posts.push(batch.length);
    const bad = batch.map((x, k) => [x, k]).filter(([x]) => !(x.azimuth_deg >= 0 && x.azimuth_deg < 360));
    if (bad.length) {
      return json(422, { detail: bad.map(([, k]) => ({ loc: ["body", "sightings", k, "azimuth_deg"], msg: "azimuth_deg must be in [0, 360)" })) });
    }
    for (const x of batch) if (!s.rows.has(x.client_id)) s.rows.set(x.client_id, x);
    if (server.loseNextAnswer) { server.loseNextAnswer = false; throw new TypeError("Failed to fetch"); }
    return json(201, batch.map((x) => ({ client_id: x.client_id, id: 1 })));
  }
  return json(404, { detail: "not found" });
};

const sighting = (i, az = (i * 13.7) % 360) => ({ target: "Vega", utc: new Date(Date.UTC(2026, 11, 14, 13, 0, 0, i * 1000)).toISOString(),
  azimuth_deg: az, elevation_deg: 40, face: "L" });

test("450 sightings go in batches of 200, each stored once, all marked synced", async () => {
  for (let i = 0; i < 450; i++) await outbox.addSighting("k5", 5, sighting(i));
  assert.equal(await syncNow(), 0);
  assert.deepEqual(server.posts, [200, 200, 50]);
  assert.equal(server.sessions.get(5).rows.size, 450);
  assert.equal(lastError, null);
});

test("a lost answer is re-sent and still stored once; offline keeps everything", async () => {
  for (let i = 450; i < 500; i++) await outbox.addSighting("k5", 5, sighting(i));
  server.loseNextAnswer = true;
  assert.equal(await syncNow(), 50); // stored on the server, but the tablet never heard so
  assert.equal(lastError.status, 0);
  server.down = true;
  assert.equal(await syncNow(), 50);
  server.down = false;
  assert.equal(await syncNow(), 0);
  assert.equal(server.sessions.get(5).rows.size, 500);
  const ids = (await outbox.listSightings("k5")).map((r) => r.client_id).sort();
  assert.deepEqual([...server.sessions.get(5).rows.keys()].sort(), ids);
});

test("a refused reading is kept aside with the server's message; the rest of its batch is sent", async () => {
  server.posts.length = 0;
  for (let i = 500; i < 510; i++) await outbox.addSighting("k5", 5, sighting(i, i === 503 ? 361 : 12));
  assert.equal(await syncNow(), 1);
  assert.deepEqual(server.posts, [10, 9]);
  assert.equal(server.sessions.get(5).rows.size, 509);
  const bad = (await outbox.unsynced())[0];
  assert.equal(bad.data.azimuth_deg, 361);
  assert.deepEqual(bad.rejected, [{ field: "azimuth_deg", message: "azimuth_deg must be in [0, 360)" }]);
  assert.deepEqual(lastError.rejected, [bad.client_id]);
  // the banner's problem names the reading by the tablet's own number (seq), not the batch index
  assert.deepEqual(lastError.problems, [{ field: `sightings[${bad.seq - 1}].azimuth_deg`, message: "azimuth_deg must be in [0, 360)" }]);
  server.posts.length = 0;
  assert.equal(await syncNow(), 1); // never re-sent until the crew discards or fixes it
  assert.deepEqual(server.posts, []);
});

test("a session started offline is created once (found again by its note), then its sightings sent", async () => {
  addPending("k-off", { method: "arc_length", notes: noteFor("k-off") });
  for (let i = 0; i < 30; i++) await outbox.addSighting("k-off", null, sighting(i));
  server.down = true;
  assert.equal(await syncNow(), 31);
  server.down = false;
  assert.equal(await syncNow(), 1); // the refused one of the test before stays
  const created = [...server.sessions.values()].filter((s) => s.notes === noteFor("k-off"));
  assert.equal(created.length, 1);
  assert.equal(created[0].rows.size, 30);
  assert.deepEqual((await outbox.listSightings("k-off")).map((r) => r.server_session_id), Array(30).fill(created[0].id));
});
