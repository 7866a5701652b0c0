// The browser globals the pure frontend modules touch, for node --test: an in-memory
// localStorage, IndexedDB from fake-indexeddb (a W3C-conformant implementation), and the
// truth file the pytest wrapper (test_node_units.py) wrote with values computed in Python.
import "fake-indexeddb/auto";
import { readFileSync } from "node:fs";

class MemoryStorage {
  constructor() { this.items = new Map(); }
  getItem(k) { return this.items.has(k) ? this.items.get(k) : null; }
  setItem(k, v) { this.items.set(k, String(v)); }
  removeItem(k) { this.items.delete(k); }
  clear() { this.items.clear(); }
}
globalThis.localStorage = new MemoryStorage();

/** The truth the Python wrapper computed for this test file (STARCAL_TRUTH). */
export function truth() {
  const path = process.env.STARCAL_TRUTH;
  if (!path) throw new Error("STARCAL_TRUTH is not set: run these through pytest tests/frontend/test_node_units.py");
  return JSON.parse(readFileSync(path, "utf8"));
}
