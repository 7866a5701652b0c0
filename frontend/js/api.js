// Calls to the StarCal REST API with the kept bearer token. Every answer is normalised to
// {ok, status, data, problems: [{field, message}]}; network failures give status 0.

import { serverText } from "../servermessages.js";

const TOKEN_KEY = "starcal.token";
const USER_KEY = "starcal.user";

export function token() {
  return localStorage.getItem(TOKEN_KEY);
}

export function user() {
  try { return JSON.parse(localStorage.getItem(USER_KEY)) || null; } catch (_e) { return null; }
}

export function keepLogin(accessToken, username) {
  localStorage.setItem(TOKEN_KEY, accessToken);
  localStorage.setItem(USER_KEY, JSON.stringify({ username }));
}

export function forgetLogin() {
  localStorage.removeItem(TOKEN_KEY);
  localStorage.removeItem(USER_KEY);
}

/** FastAPI/StarCal error bodies → [{field, message}]; a coded problem's message is in the user's language */
export function problemsOf(body) {
  const detail = body && body.detail !== undefined ? body.detail : body;
  if (typeof detail === "string") return [{ field: null, message: detail }];
  if (Array.isArray(detail)) {
    return detail.map((d) => {
      if (d && d.loc) {
        const loc = d.loc.filter((p) => p !== "body" && p !== "query");
        const field = loc.reduce((acc, p) => (typeof p === "number" ? `${acc}[${p}]` : acc ? `${acc}.${p}` : p), "");
        return { field: field || null, message: d.msg || String(d) };
      }
      if (d && d.code) return { field: d.field ?? null, message: serverText(d), code: d.code, params: d.params || {} };
      return { field: d?.field ?? null, message: d?.message ?? String(d) };
    });
  }
  if (detail && typeof detail === "object" && detail.message) return [{ field: detail.field ?? null, message: detail.message }];
  return [{ field: null, message: JSON.stringify(detail) }];
}

const reachability = new Set();

/** fn(ok) after every API exchange: true when the server answered, false on a network failure.
 *  Answers the service worker may give from its cache (plan, instruments) do not count. */
export function onReachability(fn) {
  reachability.add(fn);
}

function reached(path, ok) {
  if (ok && /^\/api\/v1\/(planner|instruments)(\?|$)/.test(path)) return;
  for (const fn of reachability) fn(ok);
}

export async function call(method, path, body = undefined, { form = false } = {}) {
  const headers = {};
  const t = token();
  if (t) headers.Authorization = `Bearer ${t}`;
  let payload;
  if (body !== undefined) {
    if (form) {
      payload = new URLSearchParams(body);
      headers["Content-Type"] = "application/x-www-form-urlencoded";
    } else {
      payload = JSON.stringify(body);
      headers["Content-Type"] = "application/json";
    }
  }
  let r;
  try {
    r = await fetch(path, { method, headers, body: payload, cache: "no-store" });
  } catch (_e) {
    reached(path, false);
    return { ok: false, status: 0, data: null, problems: [{ field: null, message: "network" }] };
  }
  reached(path, true);
  let data = null;
  const text = await r.text();
  try { data = text ? JSON.parse(text) : null; } catch (_e) { data = text; }
  return { ok: r.ok, status: r.status, data, problems: r.ok ? [] : problemsOf(data) };
}

export async function login(username, password) {
  const r = await call("POST", "/api/v1/auth/token", { username, password, grant_type: "password" }, { form: true });
  if (r.ok && r.data?.access_token) keepLogin(r.data.access_token, username);
  return r;
}
