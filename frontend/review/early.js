// The session review page's data asked before anything else (a classic script at the top of
// <head>, no inline code): the page's own API answers are its only network wait on a repeat
// visit (the worker gives the scripts and plotly.js from its cache), so they should not also
// wait for plotly.js to be parsed and the module graph to be loaded. The URLs are the script's
// data-early attribute, space-separated, "{id}" replaced by the page's ?id=. The requests are
// the same as js/api.js would send (bearer token, Accept JSON, cache "no-store", through the
// service worker: network first, its kept answer only when the server cannot be reached);
// js/api.js takes each answer once, for its first GET of that URL with the same token, and
// asks the server again for every later one (after a sign-in, a decision, an exclusion).
(function () {
  var script = document.currentScript;
  var id = new URLSearchParams(location.search).get("id");
  var token = null;
  try { token = localStorage.getItem("starcal.token"); } catch (_e) { token = null; }
  if (!script || !id || !/^\d+$/.test(id) || !token || typeof fetch !== "function") return;
  var early = new Map();
  (script.getAttribute("data-early") || "").split(/\s+/).filter(Boolean).forEach(function (pattern) {
    var path = pattern.replace("{id}", id);
    var answer = fetch(path, { headers: { Accept: "application/json", Authorization: "Bearer " + token }, cache: "no-store" });
    answer.catch(function () { /* taken and handled by js/api.js, or never needed */ });
    early.set(path, { token: token, answer: answer });
  });
  window.starcalEarly = early;
}());
