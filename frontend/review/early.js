// A review page's data asked before anything else (a classic script at the top of <head>, no
// inline code): the page's own API answers are its only network wait on a repeat visit (the
// worker gives the scripts and plotly.js from its cache), so they should not also wait for
// plotly.js to be parsed and the module graph to be loaded. The requests are the same as
// js/api.js would send (bearer token, Accept JSON, cache "no-store", through the service
// worker: network first, its kept answer only when the server cannot be reached); js/api.js
// takes each answer once, for its first GET of that exact URL with the same token, and asks the
// server again for every later one (after a sign-in, a decision, an exclusion, a new filter).
//
// The URLs are the script's data-early attribute, space-separated templates, filled from the
// page's query string:
//   {name}   the digits of ?name= (session.html's {id}, report.html's {session}); the template
//            is left out when the page has none;
//   {query}  the query string without "lang": only the keys of data-early-keys, in that order,
//            empty ones dropped, when the attribute is given (dashboard.js's query(stateFromUrl()));
//            else every key in the page's own order (report.js);
//   [a|b]    (a prefix) only when ?a= or ?b= is given and not empty; [!a] only when it is not.
// A page must ask exactly these URLs first, or the early answers are not used (no harm but a
// wasted request): tests/frontend/test_review_preload.py checks the templates against the pages.
(function () {
  var script = document.currentScript;
  var params = new URLSearchParams(location.search);
  var token = null;
  try { token = localStorage.getItem("starcal.token"); } catch (_e) { token = null; }
  if (!script || !token || typeof fetch !== "function") return;
  var given = function (k) { return !!params.get(k); };
  var keys = script.getAttribute("data-early-keys");
  var query = new URLSearchParams();
  if (keys !== null) {
    keys.split(/\s+/).filter(Boolean).forEach(function (k) { if (given(k)) query.append(k, params.get(k) || ""); });
  } else {
    params.forEach(function (v, k) { if (k !== "lang") query.append(k, v); });
  }
  var early = new Map();
  (script.getAttribute("data-early") || "").split(/\s+/).filter(Boolean).forEach(function (template) {
    var cond = /^\[(!?)([\w|]+)\]/.exec(template);
    if (cond) {
      var any = cond[2].split("|").some(given);
      if (cond[1] ? any : !any) return;
      template = template.slice(cond[0].length);
    }
    var missing = false;
    var path = template.replace(/\{(\w+)\}/g, function (_m, name) {
      if (name === "query") return query.toString();
      var v = params.get(name);
      if (!v || !/^\d+$/.test(v)) { missing = true; return ""; }
      return String(Number(v)); // as the page writes it: Number(params.get(name))
    });
    if (missing || early.has(path)) return;
    var answer = fetch(path, { headers: { Accept: "application/json", Authorization: "Bearer " + token }, cache: "no-store" });
    answer.catch(function () { /* taken and handled by js/api.js, or never needed */ });
    early.set(path, { token: token, answer: answer });
  });
  window.starcalEarly = early;
}());
