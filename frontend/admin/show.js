// How the administration tables show a stored value: enums in words of the user's language
// (never the raw "supervisor" or "total_station"), yes/no, UTC instants, references by name.
import { t } from "../review/common.js";
import { has } from "./text.js";

const ENUMS = { role: "admin.role", kind: "admin.kind", scope: "admin.scope", source_format: "admin.format",
  format: "admin.format", coordinates: "admin.coords" };
const REFS = { site_id: ["sites", "name"], instrument_id: ["instruments", "serial"],
  base_point_id: ["base_points", "name"], observer_id: ["users", "username"], user_id: ["users", "username"] };

export function enumText(kind, value) {
  const key = `${ENUMS[kind]}.${value}`;
  return has(key) ? t(key) : String(value);
}

/** "2026-12-16 18:05 UTC" from an ISO instant. */
export function utc(iso) {
  if (!iso) return t("admin.not_set");
  const d = new Date(iso);
  if (Number.isNaN(d.getTime())) return String(iso);
  return `${d.toISOString().slice(0, 16).replace("T", " ")} UTC`;
}

/** A calendar date from a modified Julian date. */
export function mjdDate(mjd) {
  if (mjd === null || mjd === undefined) return t("admin.not_set");
  return new Date((mjd - 40587) * 86400000).toISOString().slice(0, 10);
}

export function cell(name, value, ctx = {}) {
  if (value === null || value === undefined || value === "") return t("admin.not_set");
  if (ENUMS[name]) return enumText(name, value);
  if (typeof value === "boolean") return t(value ? "admin.yes" : "admin.no");
  if (REFS[name]) {
    const [list, label] = REFS[name];
    const row = ((ctx.lists || {})[list] || []).find((r) => r.id === value);
    return row ? `${row[label]} (#${value})` : `#${value}`;
  }
  if (name.endsWith("_at")) return utc(value);
  if (Array.isArray(value)) return value.length ? value.join(", ") : t("admin.not_set");
  return String(value);
}

/** Replace ``node``'s children with ``children``, leaving out the null ones. */
export function put(node, ...children) {
  node.replaceChildren(...children.filter((c) => c !== null && c !== undefined && c !== false));
}
