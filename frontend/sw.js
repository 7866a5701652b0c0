// StarCal field service worker: the app shell, the plan (GET /api/v1/planner?...) and the
// catalog subset it carries are kept in Cache Storage, so the app opens and works offline.
// Strategy: network first (fresh when the server answers), the cached copy when it does not.
// Sightings never pass through here: they wait in the IndexedDB outbox (js/outbox.js).
// The review pages (/review/...) are kept the same way once visited, and /vendor/ files
// (plotly.js, 4.8 MB) come from the cache first and are refreshed in the background, so a
// repeat visit does not wait for them and the review pages open offline after one visit.

const CACHE = "starcal-field-v5";
const SHELL = [
  "/", "/index.html", "/i18n.js", "/enums.js", "/night.js", "/css/field.css", "/manifest.webmanifest", "/icon.svg",
  "/js/app.js", "/js/api.js", "/js/angles.js", "/js/clock.js", "/js/outbox.js", "/js/sync.js",
  "/js/state.js", "/js/ui.js", "/js/plan.js", "/js/observe.js", "/js/sessions.js", "/js/arcmath.js",
  "/js/loop_messages.js", "/js/submit.js", "/js/sessionlist.js",
  "/js/aid_messages.js", "/js/wakelock.js", "/js/netstatus.js", "/js/pointnow.js", "/js/wrongstar.js",
  "/js/registry.js", "/js/registry_messages.js", "/js/crossings.js", "/js/crossing_messages.js",
  "/js/pairguard.js", "/js/guard_messages.js",
];
// kept too, but not required for the field app to install (a failure here is tolerated)
const REVIEW = [
  "/review/", "/review/index.html", "/review/session.html", "/review/report.html", "/review/review.css",
  "/review/common.js", "/review/messages.js", "/review/charts.js", "/review/dashboard.js", "/review/historyview.js",
  "/review/session.js", "/review/sessionview.js", "/review/report.js", "/review/downloads.js", "/review/offline.js",
  "/vendor/plotly.min.js",
];
const CACHED_API = ["/api/v1/planner", "/api/v1/instruments", "/api/v1/sites", "/api/v1/base-points"];

self.addEventListener("install", (event) => {
  event.waitUntil(caches.open(CACHE)
    .then((c) => c.addAll(SHELL).then(() => c.addAll(REVIEW).catch(() => {})))
    .then(() => self.skipWaiting()));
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
    const hit = await cache.match(cacheKey || request, { ignoreVary: true })
      // a review page asked with another ?id= than the one kept: the page itself is the same
      || (new URL(request.url).pathname.startsWith("/review/") && await cache.match(request, { ignoreSearch: true, ignoreVary: true }));
    if (hit) return hit;
    if (request.mode === "navigate") {
      const shell = await cache.match("/");
      if (shell) return shell;
    }
    throw err;
  }
}

async function cacheFirst(request, event) {
  const cache = await caches.open(CACHE);
  const hit = await cache.match(request, { ignoreVary: true });
  const refresh = fetch(request).then((response) => {
    if (response.ok) return cache.put(request, response.clone()).then(() => response);
    return response;
  });
  if (hit) {
    event.waitUntil(refresh.catch(() => {}));
    return hit;
  }
  return refresh;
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
  if (url.pathname.startsWith("/vendor/swagger-ui")) return;
  if (url.pathname.startsWith("/vendor/")) {
    event.respondWith(cacheFirst(request, event));
    return;
  }
  const key = request.mode === "navigate" && (url.pathname === "/" || url.pathname === "/index.html") ? "/" : undefined;
  event.respondWith(networkFirst(request, key));
});
