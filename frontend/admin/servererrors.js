// The server's error answers ({"detail": [{"field", "message"}]}, English) in the user's
// language: the field by its form label, the message by the patterns the API is known to use
// (pydantic range/length/choice messages and StarCal's own); an unknown message is shown as the
// server wrote it, marked as such. A message that carries a stable `code` is looked up first.
import { language, t } from "../review/common.js";
import { knownCode, serverText } from "../servermessages.js";
import { has } from "./text.js";

const WHAT = {
  site: "admin.sec.sites", "base point": "admin.sec.base_points", instrument: "admin.sec.instruments",
  user: "admin.sec.users", campaign: "admin.sec.campaigns", "station key": "admin.sec.keys",
  catalog: "admin.sec.catalogs", "EOP upload": "admin.sec.eop", observer: "admin.f.observer_id",
};

/**
 * [regexp, key, (match) => params] tried in order; the first that matches wins.
 * @type {Array<[RegExp, string, ((m: RegExpMatchArray) => Record<string, string>)?]>}
 */
const PATTERNS = [
  [/^Input should be less than or equal to (.+)$/, "admin.s.le", (m) => ({ n: m[1] })],
  [/^Input should be greater than or equal to (.+)$/, "admin.s.ge", (m) => ({ n: m[1] })],
  [/^Input should be less than (.+)$/, "admin.s.lt", (m) => ({ n: m[1] })],
  [/^Input should be greater than (.+)$/, "admin.s.gt", (m) => ({ n: m[1] })],
  [/^String should have at least (\d+) characters?$/, "admin.s.minlen", (m) => ({ n: m[1] })],
  [/^String should have at most (\d+) characters?$/, "admin.s.maxlen", (m) => ({ n: m[1] })],
  [/^String should match pattern/, "admin.s.pattern"],
  [/^Input should be a valid (integer|whole)/, "admin.s.integer"],
  [/^Input should be a valid (number|float)/, "admin.s.number"],
  [/^Input should be /, "admin.s.choice"],
  [/^required$/, "admin.s.required"],
  [/^unknown field/, "admin.s.unknown_field"],
  [/^must be a number/, "admin.s.number"],
  [/^must be a whole number/, "admin.s.integer"],
  [/^must be text/, "admin.s.text"],
  [/^must be true or false/, "admin.s.bool"],
  [/^an? (?:site|base point|catalog|campaign) named (.+?) exists/, "admin.s.exists_named", (m) => ({ name: m[1] })],
  [/^user (.+) exists$/, "admin.s.user_exists", (m) => ({ name: m[1] })],
  [/^an instrument with serial (.+) exists$/, "admin.s.serial_exists", (m) => ({ name: m[1] })],
  [/^no (.+) with id (\S+)$/, "admin.s.no_id", (m) => ({ what: WHAT[m[1]] ? t(WHAT[m[1]]) : m[1], id: m[2] })],
  [/^the campaign ends before it starts/, "admin.s.ends_before"],
  [/^give both components of the deflection/, "admin.s.deflection"],
  [/^give the .+ a name that is not only white space/, "admin.s.blank_name"],
  [/^(.+) is the last active admin/, "admin.s.last_admin", (m) => ({ name: m[1] })],
  [/^unknown rule set (.+?); known: (.+)$/, "admin.s.unknown_rule_set", (m) => ({ name: m[1], known: m[2] })],
  [/^give a plain file name/, "admin.s.plain_file"],
  [/^line (\d+): (.+)$/s, "admin.s.line", (m) => ({ n: m[1], rest: m[2] })],
  [/^sign in/, "admin.s.sign_in"],
];

/** The label of a field the server names ("latitude_deg", "camera.rotation_deg", "content: row 3"). */
export function fieldLabel(field) {
  if (!field) return "";
  if (has(`admin.f.${field}`)) return t(`admin.f.${field}`);
  const head = field.split(/[:.[ ]/)[0];
  return has(`admin.f.${head}`) ? `${t(`admin.f.${head}`)} (${field.slice(head.length).replace(/^[:.]\s*/, "")})` : field;
}

/** One server message in the user's language. */
export function serverMessage(item) {
  if (item && item.code) {
    const key = `admin.code.${item.code}`;
    if (has(key)) return t(key, item.params || {});
    if (knownCode(item.code)) return serverText(item, language());
  }
  const message = String((item && item.message) || "");
  for (const [re, key, params] of PATTERNS) {
    const m = message.match(re);
    if (m) return t(key, params ? params(m) : {});
  }
  return t("admin.s.other", { message });
}

/** "Label: message" for each problem of an ApiError's detail (or the error's own text). */
export function problems(err) {
  if (err instanceof TypeError) return [{ field: null, text: t("admin.offline") }];
  if (err && err.status === 403) return [{ field: null, text: t("admin.forbidden") }];
  const detail = Array.isArray(err && err.detail) ? err.detail : [{ field: null, message: (err && err.message) || String(err) }];
  return detail.map((d) => ({
    field: d.field || null,
    text: d.field ? t("admin.err.item", { field: fieldLabel(d.field), message: serverMessage(d) }) : serverMessage(d),
  }));
}
