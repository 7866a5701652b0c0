// The connection badge tells the truth: "online" only when the StarCal server answered, not
// when the browser merely has a network (navigator.onLine). Every API answer (or network
// failure) reports here through api.onReachability; a probe of GET /api/v1/health runs at
// start-up, on the browser's online/offline events and every 30 s.

import { t } from "../i18n.js";
import "./aid_messages.js";
import { onReachability } from "./api.js";
import { $ } from "./ui.js";

let reachable = null; // null: not known yet
let probing = null;

export function render() {
  const el = $("#net-status");
  const state = !navigator.onLine ? "offline" : reachable === false ? "server-down" : reachable ? "online" : "checking";
  el.dataset.online = String(state === "online");
  el.dataset.state = state;
  el.textContent = t({ offline: "status.offline", "server-down": "status.server_down", online: "status.online", checking: "status.checking" }[state]);
  el.title = state === "server-down" ? t("status.server_down_title") : "";
}

export function probe() {
  probing ??= (async () => {
    try {
      const r = await fetch("/api/v1/health", { cache: "no-store" });
      reachable = r.ok;
    } catch (_e) {
      reachable = false;
    } finally {
      probing = null;
      render();
    }
  })();
  return probing;
}

export function initNetStatus() {
  onReachability((ok) => {
    reachable = ok;
    render();
  });
  window.addEventListener("online", () => probe());
  window.addEventListener("offline", () => { reachable = false; render(); });
  setInterval(() => probe(), 30_000);
  render();
  probe();
}
