// The StarCal API shapes the frontend reads (backend/starcal/api/schemas.py, routes/review.py),
// for `tsc --checkJs` through JSDoc: `@param {import("../types/api").AuditEntry} e`.

export type Method = "arc_length" | "time_angle" | "equal_altitude";
export type Status = "draft" | "submitted" | "approved" | "returned";
export type Role = "observer" | "supervisor" | "admin";

/** SessionOut */
export interface SessionOut {
  id: number;
  title: string;
  method: Method;
  status: Status;
  observer_id: number;
  observer: string;
  instrument_id: number | null;
  site_id: number | null;
  site: Record<string, any> | null;
  base_point_id: number | null;
  campaign_id: number | null;
  campaign_phase: "pre" | "post" | null;
  options: Record<string, any>;
  temperature_c: number | null;
  pressure_hpa: number | null;
  relative_humidity: number | null;
  notes: string;
  started_at: string | null;
  created_at: string;
  review_comment?: string | null;
  reviewed_at?: string | null;
  approved_reduction_version?: number | null;
  n_sightings?: number;
  [more: string]: any;
}

/** SightingOut */
export interface SightingOut {
  id: number;
  session_id: number;
  client_id: string | null;
  target: string;
  utc: string | null;
  azimuth_deg: number;
  elevation_deg: number;
  face: string | null;
  group: string | null;
  raw: Record<string, any>;
  excluded: boolean;
  exclusion_reason: string | null;
  [more: string]: any;
}

/** AuditOut; a batch of sightings stored by one request: after = {session_id, count, ids} */
export interface AuditEntry {
  id: number;
  at: string;
  user_id: number | null;
  username: string;
  api_key_id: number | null;
  action: string;
  entity: string;
  entity_id: number | null;
  before: Record<string, any> | null;
  after: (Record<string, any> & { count?: number; ids?: number[]; reason?: string; status?: Status }) | null;
}

/** GET /api/v1/review/sessions/{id} */
export interface ReviewBundle {
  session: SessionOut;
  names: Record<string, any>;
  sightings: SightingOut[];
  reduction: { version: number; report: Record<string, any>; options: Record<string, any>; [more: string]: any } | null;
  versions: { version: number; created_at: string; created_by_id: number | null }[];
  audit: AuditEntry[];
  approved: { version: number; report_sha256: string; verified: boolean } | null;
  can_review: boolean;
  immutable: boolean;
  viewer: { user_id: number; username: string; role: Role };
  software_version: string;
}

/** POST /api/v1/review/sessions/{id}/decision (DecisionIn) */
export interface DecisionIn {
  decision: "approve" | "return";
  comment: string;
  override_reason?: string;
}
