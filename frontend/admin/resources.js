// The registers and their fields, with the limits the API enforces (backend/starcal/api/schemas.py)
// and who may change them (api/routes/*.py): users are an admin's; instruments, sites (edit, delete),
// base points and campaigns (edit, delete) a supervisor's.
import { t } from "../review/common.js";
import { enumText } from "./show.js";

export const ROLES = ["observer", "supervisor", "admin"];
const KINDS = ["phototheodolite", "total_station", "theodolite", "telescope", "other"];
const RANK = { observer: 0, supervisor: 1, admin: 2 };
export const atLeast = (role, want) => (RANK[role] ?? -1) >= RANK[want];

const enumOptions = (kind, values) => () => values.map((v) => [v, enumText(kind, v)]);
const refOptions = (ctx, list, label) => () => ((ctx.lists || {})[list] || []).map((r) => [r.id, `${r[label]} (#${r.id})`]);
/** The standards of GET /api/v1/rule-sets, each once, and the grades they have. */
const ruleSetOptions = (ctx) => () => [...new Set(((ctx.lists || {}).rule_sets || []).map((r) => r.name))].map((n) => [n, n]);
const gradeOptions = (ctx) => () => [...new Set(((ctx.lists || {}).rule_sets || []).map((r) => r.grade))]
  .sort((a, b) => a - b).map((g) => [g, String(g)]);
const arcsec = (name) => ({ name, type: "number", gt: 0, max: 3600, nullable: true });
const TEXT = (name, maxLength, extra = {}) => ({ name, type: "text", maxLength, ...extra });

export const USERS = {
  key: "users", path: "/api/v1/users", title: "admin.sec.users",
  columns: ["username", "full_name", "role", "active", "created_at"],
  canCreate: (role) => role === "admin", canEdit: (role) => role === "admin", readOnlyNote: "admin.admin_only",
  specs: (_ctx, mode) => [
    { name: "username", type: "text", required: true, maxLength: 64, pattern: /^[A-Za-z0-9_.@-]+$/, patternChars: "_ . @ -", only: "create" },
    TEXT("full_name", 200),
    { name: "role", type: "select", required: true, options: enumOptions("role", ROLES), default: "observer" },
    { name: "active", type: "checkbox", only: "edit" },
    { name: "password", type: "password", required: mode === "create", minLength: 8, maxLength: 200,
      label: (m) => (m === "create" ? "admin.f.password" : "admin.f.new_password"), hint: "admin.users.password_hint" },
  ],
};

export const INSTRUMENTS = {
  key: "instruments", path: "/api/v1/instruments", title: "admin.sec.instruments",
  columns: ["kind", "serial", "model", "owner",
    { name: "camera", render: (r) => (r.camera ? `${r.camera.rotation_deg}° · ${r.camera.plate_scale_arcsec_per_px ?? "—"}″/px` : t("admin.not_set")) },
    "arc_pointing_error_max_arcsec", "pe_rule_set", "pe_grade"],
  canCreate: (role) => atLeast(role, "supervisor"), canEdit: (role) => atLeast(role, "supervisor"),
  canDelete: (role) => atLeast(role, "supervisor"),
  specs: (ctx) => [
    { name: "kind", type: "select", required: true, options: enumOptions("kind", KINDS), default: "theodolite" },
    { name: "serial", type: "text", required: true, maxLength: 100, only: "create" },
    TEXT("model", 200), TEXT("owner", 200),
    arcsec("arc_pointing_error_max_arcsec"), arcsec("arc_sigma_max_arcsec"),
    arcsec("ta_daz_cos_el_rms_max_arcsec"), arcsec("ta_del_rms_max_arcsec"),
    { name: "pe_rule_set", type: "select", nullable: true, options: ruleSetOptions(ctx), hint: "admin.hint.rule_set" },
    { name: "pe_grade", type: "select", cast: "int", nullable: true, options: gradeOptions(ctx) },
    { name: "camera.rotation_deg", type: "number", min: -360, max: 360 },
    { name: "camera.plate_scale_arcsec_per_px", type: "number", gt: 0, max: 3600 },
    { name: "camera.field_of_view_x_arcsec", type: "number", gt: 0, max: 648000 },
    { name: "camera.field_of_view_y_arcsec", type: "number", gt: 0, max: 648000 },
    { name: "no_camera", type: "checkbox", only: "edit", clears: "camera", hint: "admin.hint.no_camera" },
    { name: "notes", type: "textarea", maxLength: 5000, wide: true },
  ],
  validate: (v) => {
    const any = ["plate_scale_arcsec_per_px", "field_of_view_x_arcsec", "field_of_view_y_arcsec"].some((k) => v[`camera.${k}`]);
    return any && !v["camera.rotation_deg"] ? [{ field: "camera.rotation_deg", key: "admin.v.camera_rotation" }] : [];
  },
};

const POSITION = [
  { name: "latitude_deg", type: "number", required: true, min: -90, max: 90 },
  { name: "longitude_deg", type: "number", required: true, min: -180, max: 360 },
  { name: "height_m", type: "number", min: -500, max: 9000 },
];

export const SITES = {
  key: "sites", path: "/api/v1/sites", title: "admin.sec.sites",
  columns: ["name", "latitude_deg", "longitude_deg", "height_m", "approximate", "notes"],
  canCreate: (role) => atLeast(role, "observer"), canEdit: (role) => atLeast(role, "supervisor"),
  canDelete: (role) => atLeast(role, "supervisor"),
  specs: () => [
    { name: "name", type: "text", required: true, maxLength: 200 }, ...POSITION,
    { name: "approximate", type: "checkbox" },
    { name: "notes", type: "textarea", maxLength: 5000, wide: true },
  ],
};

export const BASE_POINTS = {
  key: "base_points", path: "/api/v1/base-points", title: "admin.sec.base_points",
  columns: ["name", "site_id", "latitude_deg", "longitude_deg", "height_m", "coordinates",
    "deflection_xi_arcsec", "deflection_eta_arcsec", "source"],
  canCreate: (role) => atLeast(role, "supervisor"), canEdit: (role) => atLeast(role, "supervisor"),
  canDelete: (role) => atLeast(role, "supervisor"),
  specs: (ctx) => [
    { name: "name", type: "text", required: true, maxLength: 200 },
    { name: "site_id", type: "select", cast: "int", nullable: true, options: refOptions(ctx, "sites", "name") },
    ...POSITION,
    { name: "sigma_latitude_arcsec", type: "number", min: 0, max: 3600, nullable: true },
    { name: "sigma_longitude_s", type: "number", min: 0, max: 3600, nullable: true },
    { name: "deflection_xi_arcsec", type: "number", min: -300, max: 300, nullable: true },
    { name: "deflection_eta_arcsec", type: "number", min: -300, max: 300, nullable: true },
    { name: "source", type: "textarea", maxLength: 5000, wide: true },
  ],
  validate: (v) => {
    const xi = v.deflection_xi_arcsec !== "";
    const eta = v.deflection_eta_arcsec !== "";
    if (xi === eta) return [];
    return [{ field: xi ? "deflection_eta_arcsec" : "deflection_xi_arcsec", key: "admin.v.both_deflection" }];
  },
};

export const CAMPAIGNS = {
  key: "campaigns", path: "/api/v1/campaigns", title: "admin.sec.campaigns",
  columns: ["name", "observer_id", "instrument_id", "base_point_id", "starts_on", "ends_on", "session_ids", "notes"],
  canCreate: (role) => atLeast(role, "supervisor"), canEdit: (role) => atLeast(role, "supervisor"),
  canDelete: (role) => atLeast(role, "supervisor"),
  specs: (ctx) => [
    { name: "name", type: "text", required: true, maxLength: 200 },
    { name: "observer_id", type: "select", cast: "int", nullable: true, options: refOptions(ctx, "users", "username") },
    { name: "instrument_id", type: "select", cast: "int", nullable: true, options: refOptions(ctx, "instruments", "serial") },
    { name: "base_point_id", type: "select", cast: "int", nullable: true, options: refOptions(ctx, "base_points", "name") },
    { name: "starts_on", type: "date", nullable: true },
    { name: "ends_on", type: "date", nullable: true },
    { name: "notes", type: "textarea", maxLength: 5000, wide: true },
  ],
  validate: (v) => (v.starts_on && v.ends_on && v.ends_on < v.starts_on
    ? [{ field: "ends_on", key: "admin.v.ends_before" }] : []),
};

export const REGISTERS = [USERS, INSTRUMENTS, SITES, BASE_POINTS, CAMPAIGNS];
