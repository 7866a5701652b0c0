// frontend/js/outbox.js on fake-indexeddb: every sighting is kept in order, each state change
// (synced, rejected, excluded, retargeted, discarded, assigned) touches only what it should.
import assert from "node:assert/strict";
import { test } from "node:test";
import "./env.mjs";
import * as outbox from "../../frontend/js/outbox.js";

const sighting = (i) => ({ target: i % 2 ? "Polaris" : "Vega", utc: new Date(Date.UTC(2026, 11, 14, 13, 0, i)).toISOString(),
  azimuth_deg: 10 + i / 7, elevation_deg: 40 + i / 11, face: "L" });

test("sightings are kept in order with seq 1..n and a v4 UUID client_id each", async () => {
  const n = 137;
  for (let i = 0; i < n; i++) await outbox.addSighting("night-a", 5, sighting(i));
  await outbox.addSighting("night-b", null, sighting(0));
  const rows = await outbox.listSightings("night-a");
  assert.equal(rows.length, n);
  assert.deepEqual(rows.map((r) => r.seq), Array.from({ length: n }, (_, i) => i + 1));
  assert.deepEqual(rows.map((r) => r.data.azimuth_deg), Array.from({ length: n }, (_, i) => 10 + i / 7));
  assert.equal(new Set(rows.map((r) => r.client_id)).size, n);
  for (const r of rows) {
    assert.match(r.client_id, /^[0-9a-f]{8}-[0-9a-f]{4}-4[0-9a-f]{3}-[89ab][0-9a-f]{3}-[0-9a-f]{12}$/);
    assert.equal(r.data.client_id, r.client_id);
  }
  assert.equal(await outbox.unsyncedCount(), n + 1);
});

test("markSynced, discard and retarget touch only what they should", async () => {
  const rows = await outbox.listSightings("night-a");
  await outbox.markSynced(rows.slice(0, 100).map((r) => r.client_id));
  assert.equal(await outbox.unsyncedCount(), 38);
  await outbox.discard(rows[0].client_id); // synced: never removed
  await outbox.discard(rows[136].client_id); // unsynced: removed at the crew's word
  assert.equal((await outbox.listSightings("night-a")).length, 136);
  await outbox.retarget(rows[1].client_id, "Deneb"); // synced: the server has it, no change here
  await outbox.retarget(rows[120].client_id, "Deneb");
  const after = new Map((await outbox.listSightings("night-a")).map((r) => [r.client_id, r]));
  assert.equal(after.get(rows[1].client_id).data.target, rows[1].data.target);
  assert.equal(after.get(rows[120].client_id).data.target, "Deneb");
  assert.equal(await outbox.unsyncedCount(), 37);
});

test("rejected and excluded marks are kept with their reasons; a session started offline gets its id", async () => {
  const rows = await outbox.listSightings("night-a");
  await outbox.markRejected(rows[110].client_id, [{ field: "azimuth_deg", message: "must be < 360" }]);
  await outbox.markExcluded(rows[5].client_id, "cloud");
  const after = new Map((await outbox.listSightings("night-a")).map((r) => [r.client_id, r]));
  assert.deepEqual(after.get(rows[110].client_id).rejected, [{ field: "azimuth_deg", message: "must be < 360" }]);
  assert.equal(after.get(rows[5].client_id).excluded, "cloud");
  await outbox.assignSession("night-b", 9);
  assert.deepEqual((await outbox.listSightings("night-b")).map((r) => r.server_session_id), [9]);
  await outbox.assignSession("night-b", 10); // an id once given is never replaced
  assert.deepEqual((await outbox.listSightings("night-b")).map((r) => r.server_session_id), [9]);
});
