// StarCal field service worker: the app shell, the plan (GET /api/v1/planner?...) and the
// catalog subset it carries are kept in Cache Storage, so the app opens and works offline.
// Strategy: network first (fresh when the server answers), the cached copy when it does not.
// Sightings never pass through here: they wait in the IndexedDB outbox (js/outbox.js).

const CACHE = "starcal-field-v2";
const SHELL = [
  "/", "/index.html", "/i18n.js", "/night.js", "/css/field.css", "/manifest.webmanifest", "/icon.svg",
  "/js/app.js", "/js/api.js", "/js/angles.js", "/js/clock.js", "/js/outbox.js", "/js/sync.js",
  "/js/state.js", "/js/ui.js", "/js/plan.js", "/js/observe.js", "/js/sessions.js", "/js/arcmath.js",
  "/js/loop_messages.js", "/js/submit.js", "/js/sessionlist.js",
  "/js/aid_messages.js", "/js/wakelock.js", "/js/netstatus.js",
];
const CACHED_API = ["/api/v1/planner", "/api/v1/instruments"];

self.addEventListener("install", (event) => {
  event.waitUntil(caches.open(CACHE).then((c) => c.addAll(SHELL)).then(() => self.skipWaiting()));
});

self.addEventListener("activate", (event) => {
  event.waitUntil((async () => {
    for (const key of await caches.keys()) if (key !== CACHE) await caches.delete(key);
    await self.clients.claim();
  })());
});

async function networkFirst(request, cacheKey) {
  const cache = await caches.open(CACHE);
  try {
    const response = await fetch(request);
    if (response.ok) cache.put(cacheKey || request, response.clone());
    return response;
  } catch (err) {
    const hit = await cache.match(cacheKey || request, { ignoreVary: true });
    if (hit) return hit;
    if (request.mode === "navigate") {
      const shell = await cache.match("/");
      if (shell) return shell;
    }
    throw err;
  }
}

self.addEventListener("fetch", (event) => {
  const { request } = event;
  if (request.method !== "GET") return;
  const url = new URL(request.url);
  if (url.origin !== self.location.origin) return;
  if (url.pathname.startsWith("/api/")) {
    if (CACHED_API.some((p) => url.pathname === p)) event.respondWith(networkFirst(request));
    return;
  }
  if (url.pathname.startsWith("/review/") || url.pathname.startsWith("/vendor/")) return;
  const key = request.mode === "navigate" && (url.pathname === "/" || url.pathname === "/index.html") ? "/" : undefined;
  event.respondWith(networkFirst(request, key));
});
