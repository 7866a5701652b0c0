// Keep the screen on while the Observe view is open (Screen Wake Lock API, where the browser
// has it). The lock is let go by the browser when the page is hidden, so it is asked for
// again when the page comes back. body[data-wake-lock] says held / released / unavailable /
// refused, and #wake-status tells the crew what to do when it cannot be held.

import { t } from "../i18n.js";
import "./aid_messages.js";

let lock = null;
let wanted = false;

function say(state, text = "") {
  document.body.dataset.wakeLock = state;
  const el = document.querySelector("#wake-status");
  if (el) el.textContent = text;
}

async function acquire() {
  if (!wanted || lock) return;
  if (!("wakeLock" in navigator)) return say("unavailable", t("wake.unavailable"));
  try {
    lock = await navigator.wakeLock.request("screen");
    say("held", t("wake.held"));
    lock.addEventListener("release", () => {
      lock = null;
      if (wanted) say("released");
    });
  } catch (e) {
    say("refused", t("wake.refused", { why: e?.name || String(e) }));
  }
}

export function keepAwake(on) {
  wanted = on;
  if (on) acquire();
  else if (lock) {
    const l = lock;
    lock = null;
    l.release().catch(() => {});
    say("released");
  } else if (document.body.dataset.wakeLock) say("released");
}

document.addEventListener("visibilitychange", () => {
  if (document.visibilityState === "visible") acquire();
});
