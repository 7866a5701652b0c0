// StarCal field service worker: the app shell, the plan (GET /api/v1/planner?...) and the
// catalog subset it carries are kept in Cache Storage, so the app opens and works offline.
// Strategy: pages (navigations) and the API answers kept here go network first (fresh when the
// server answers, the cached copy when it does not); the app's own scripts, styles and images
// come from the cache at once and are refreshed in the background (stale-while-revalidate), so a
// repeat visit over a slow link does not wait a round trip per module; a new version is used
// from the next visit on, and a new CACHE name drops every old file at activation.
// Sightings never pass through here: they wait in the IndexedDB outbox (js/outbox.js).
// The review pages (/review/...) are kept the same way once visited, and /vendor/ files
// (plotly-basic.min.js, 1.19 MB) come from the cache first and are refreshed in the background, so a
// repeat visit does not wait for them and the review pages open offline after one visit.
// Every file a review or admin page loads must be in SHELL or REVIEW (else a repeat visit
// waits a round trip for it): tests/frontend/test_review_preload.py checks the lists.

const CACHE = "starcal-field-v7";
const SHELL = [
  "/", "/index.html", "/i18n.js", "/enums.js", "/servermessages.js", "/night-mode.js", "/css/field.css", "/manifest.webmanifest", "/icon.svg",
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
  "/review/session.js", "/review/sessionview.js", "/review/sessionchecks.js", "/review/early.js", "/review/report.js", "/review/downloads.js", "/review/offline.js",
  "/vendor/plotly-basic.min.js",
  "/admin/", "/admin/index.html", "/admin/admin.css", "/admin/admin.js", "/admin/crud.js", "/admin/files.js",
  "/admin/forms.js", "/admin/keys.js", "/admin/link.js", "/admin/messages.js", "/admin/resources.js",
  "/admin/servererrors.js", "/admin/show.js", "/admin/text.js",
];
const CACHED_API = ["/api/v1/planner", "/api/v1/instruments", "/api/v1/sites", "/api/v1/base-points"];
// the review pages' data (a signed-in reviewer's own answers, by URL): network first, the last
// answer when offline; removed from the cache at sign-out (js/api.js forgetLogin)
const PRIVATE_API = ["/api/v1/review/", "/api/v1/history/", "/api/v1/auth/me"];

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

/** The cached copy at once; the refresh from the network a few seconds later, so it does not
 *  queue in front of the page's own requests on a slow link (the copy is ETag-revalidated). */
async function cacheFirst(request, event, refreshAfterMs = 4000) {
  const cache = await caches.open(CACHE);
  const hit = await cache.match(request, { ignoreVary: true });
  const refresh = () => fetch(request).then((response) => {
    if (response.ok) return cache.put(request, response.clone()).then(() => response);
    return response;
  });
  if (hit) {
    event.waitUntil(new Promise((resolve) => { setTimeout(resolve, refreshAfterMs); }).then(refresh).catch(() => {}));
    return hit;
  }
  return refresh();
}

/** A review page (a static template; its data comes from the API): the kept copy at once
 *  (whatever its ?id=), refreshed in the background; the network the first time. */
async function reviewPage(request, event) {
  const cache = await caches.open(CACHE);
  const url = new URL(request.url);
  const key = url.pathname === "/review/" ? "/review/index.html" : url.pathname;
  const hit = await cache.match(key, { ignoreVary: true });
  if (!hit) return networkFirst(request);
  event.waitUntil(new Promise((resolve) => { setTimeout(resolve, 4000); })
    .then(() => fetch(key)).then((r) => (r.ok ? cache.put(key, r) : undefined)).catch(() => {}));
  return hit;
}

self.addEventListener("fetch", (event) => {
  const { request } = event;
  if (request.method !== "GET") return;
  const url = new URL(request.url);
  if (url.origin !== self.location.origin) return;
  if (url.pathname.startsWith("/api/")) {
    if (CACHED_API.some((p) => url.pathname === p) || PRIVATE_API.some((p) => url.pathname.startsWith(p))) {
      event.respondWith(networkFirst(request));
    }
    return;
  }
  if (url.pathname.startsWith("/vendor/swagger-ui")) return;
  if (url.pathname.startsWith("/vendor/")) {
    event.respondWith(cacheFirst(request, event));
    return;
  }
  if (request.mode === "navigate" && url.pathname.startsWith("/review/")) {
    event.respondWith(reviewPage(request, event));
    return;
  }
  if (request.mode !== "navigate" && ["script", "style", "image", "manifest"].includes(request.destination)) {
    event.respondWith(cacheFirst(request, event));
    return;
  }
  const key = request.mode === "navigate" && (url.pathname === "/" || url.pathname === "/index.html") ? "/" : undefined;
  event.respondWith(networkFirst(request, key));
});
