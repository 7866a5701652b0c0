// The one StarCal REST client and token store of both apps (the field app at / and the review
// pages at /review/, which re-export it from review/common.js): one sign-in serves both.
// Two ways to call:
// - call(): every answer normalised to {ok, status, data, problems: [{field, message}]};
//   network failures give status 0 (the field app, which must keep working offline);
// - request(): the body of a 2xx answer, or an ApiError thrown (the review pages).

import { serverText } from "../servermessages.js";

const TOKEN_KEY = "starcal.token";
const USER_KEY = "starcal.user";

/**
 * @typedef {{field: string|null, message: string, code?: string, params?: Record<string, any>}} Problem
 *   One thing the server refused, naming the field when it can.
 * @typedef {{ok: boolean, status: number, data: any, problems: Problem[]}} Answer
 *   A normalised answer of call(); status 0 when the server could not be reached.
 * @typedef {{username: string}} KeptUser
 * @typedef {{form?: boolean}} CallOptions
 * @typedef {{method?: string, body?: any, form?: Record<string, string>}} RequestOptions
 * @typedef {{access_token: string, token_type: string}} TokenOut  POST /api/v1/auth/token
 * @typedef {{id: number, username: string, role: "observer"|"supervisor"|"admin", full_name?: string|null}} UserOut
 *   GET /api/v1/auth/me
 */

/** @returns {string|null} the kept bearer token */
export function token() {
  return localStorage.getItem(TOKEN_KEY);
}

/** @returns {KeptUser|null} */
export function user() {
  try { return JSON.parse(localStorage.getItem(USER_KEY) || "null") || null; } catch (_e) { return null; }
}

/** @param {string} accessToken @param {string} username */
export function keepLogin(accessToken, username) {
  localStorage.setItem(TOKEN_KEY, accessToken);
  localStorage.setItem(USER_KEY, JSON.stringify({ username }));
}

/** The review data the service worker keeps for offline visits (sw.js PRIVATE_API). */
const PRIVATE_API = ["/api/v1/review/", "/api/v1/history/", "/api/v1/auth/me"];

/** Sign out: the token, and the signed-in account's answers kept for offline use. */
export async function forgetLogin() {
  localStorage.removeItem(TOKEN_KEY);
  localStorage.removeItem(USER_KEY);
  if (typeof caches === "undefined") return;
  try {
    for (const name of await caches.keys()) {
      const cache = await caches.open(name);
      for (const req of await cache.keys()) {
        if (PRIVATE_API.some((p) => new URL(req.url).pathname.startsWith(p))) await cache.delete(req);
      }
    }
  } catch (_e) { /* no Cache Storage here: nothing kept */ }
}

/**
 * FastAPI/StarCal error bodies → [{field, message}]; a coded problem's message is in the
 * user's language (servermessages.js), with its code and params kept beside it
 * @param {any} body
 * @returns {Problem[]}
 */
export function problemsOf(body) {
  const detail = body && body.detail !== undefined ? body.detail : body;
  if (typeof detail === "string") return [{ field: null, message: detail }];
  if (Array.isArray(detail)) {
    return detail.map((d) => {
      if (d && d.loc) {
        /** @type {(string|number)[]} */
        const loc = d.loc.filter((/** @type {string|number} */ p) => p !== "body" && p !== "query");
        const field = loc.reduce((/** @type {string} */ acc, p) => (typeof p === "number" ? `${acc}[${p}]` : acc ? `${acc}.${p}` : p), "");
        return { field: field || null, message: d.msg || String(d) };
      }
      if (d && d.code) return { field: d.field ?? null, message: serverText(d), code: d.code, params: d.params || {} };
      return { field: d?.field ?? null, message: d?.message ?? String(d) };
    });
  }
  if (detail && typeof detail === "object" && detail.message) return [{ field: detail.field ?? null, message: detail.message }];
  return [{ field: null, message: JSON.stringify(detail) }];
}

/** A refused request of request(): ``status`` (0: unreachable), ``detail`` as the server said it. */
export class ApiError extends Error {
  /** @param {number} status @param {any} detail */
  constructor(status, detail) {
    const msg = Array.isArray(detail)
      ? detail.map((d) => (d.field ? `${d.field}: ${serverText(d)}` : d.code || d.message ? serverText(d) : d.msg || JSON.stringify(d))).join("; ")
      : String(detail);
    super(msg);
    this.status = status;
    this.detail = detail;
  }
}

/** @type {Set<(ok: boolean) => void>} */
const reachability = new Set();

/** fn(ok) after every API exchange: true when the server answered, false on a network failure.
 *  Answers the service worker may give from its cache (plan, instruments) do not count.
 *  @param {(ok: boolean) => void} fn */
export function onReachability(fn) {
  reachability.add(fn);
}

/** @param {string} path @param {boolean} ok */
function reached(path, ok) {
  if (ok && /^\/api\/v1\/(planner|instruments)(\?|$)/.test(path)) return;
  for (const fn of reachability) fn(ok);
}

/**
 * The answer review/early.js asked for ``path`` before the modules loaded (the same request:
 * token, Accept, no-store), taken once; null when there is none or the token has changed since.
 * @param {string} path @param {string|null} t the token this exchange sends
 * @returns {Promise<Response>|null}
 */
function takeEarly(path, t) {
  const early = typeof window !== "undefined" ? window.starcalEarly : undefined;
  const kept = early && early.get(path);
  if (!kept) return null;
  early.delete(path);
  return kept.token === t ? kept.answer : null;
}

/**
 * One exchange with the bearer token: the Response and its parsed body; throws the fetch
 * error when the server cannot be reached.
 * @param {string} method @param {string} path
 * @param {any} body JSON body, or the form fields when ``form``
 * @param {boolean} form
 * @returns {Promise<{response: Response, data: any}>}
 */
async function exchange(method, path, body, form) {
  /** @type {Record<string, string>} */
  const headers = { Accept: "application/json" };
  const t = token();
  if (t) headers.Authorization = `Bearer ${t}`;
  /** @type {string|URLSearchParams|undefined} */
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
  let response;
  try {
    const early = method === "GET" && body === undefined ? takeEarly(path, t) : null;
    response = await (early || fetch(path, { method, headers, body: payload, cache: "no-store" }));
  } catch (err) {
    reached(path, false);
    throw err;
  }
  reached(path, true);
  let data = null;
  const text = await response.text();
  try { data = text ? JSON.parse(text) : null; } catch (_e) { data = text; }
  return { response, data };
}

/**
 * @param {string} method @param {string} path @param {any} [body] @param {CallOptions} [options]
 * @returns {Promise<Answer>}
 */
export async function call(method, path, body = undefined, { form = false } = {}) {
  let r;
  try {
    r = await exchange(method, path, body, form);
  } catch (_e) {
    return { ok: false, status: 0, data: null, problems: [{ field: null, message: "network" }] };
  }
  const { response, data } = r;
  return { ok: response.ok, status: response.status, data, problems: response.ok ? [] : problemsOf(data) };
}

/**
 * The body of a 2xx answer; otherwise an ApiError (the fetch error when unreachable).
 * @param {string} path @param {RequestOptions} [options]
 * @returns {Promise<any>}
 */
export async function request(path, { method = "GET", body, form } = {}) {
  const { response, data } = await exchange(method, path, form ?? body, form !== undefined);
  if (!response.ok) throw new ApiError(response.status, (data && data.detail) || response.statusText);
  return data;
}

/**
 * Sign in (OAuth2 password form) and keep the token; the normalised answer.
 * @param {string} username @param {string} password
 * @returns {Promise<Answer>}
 */
export async function login(username, password) {
  const r = await call("POST", "/api/v1/auth/token", { username, password, grant_type: "password" }, { form: true });
  if (r.ok && r.data?.access_token) keepLogin(r.data.access_token, username);
  return r;
}

/**
 * Sign in and keep the token, or throw an ApiError (the review pages' way).
 * @param {string} username @param {string} password
 * @returns {Promise<TokenOut>}
 */
export async function signIn(username, password) {
  /** @type {TokenOut} */
  const tok = await request("/api/v1/auth/token", { method: "POST", form: { username, password, grant_type: "password" } });
  keepLogin(tok.access_token, username);
  return tok;
}

/** @returns {Promise<UserOut|null>} the signed-in account, null when not signed in or unreachable */
export async function me() {
  try { return await request("/api/v1/auth/me"); } catch (_e) { return null; }
}
