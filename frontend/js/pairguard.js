// The limit the arc-length pair timer holds a Polaris → star gap against. The tablet records
// UTC with every sighting, so the server reduces in compensated mode unless the session's
// options say "classic": there the stars' motion is computed and the limit is the drift guard
// (options.max_gap_s, default 324 s = the server's MAX_GAP_S, its gap warning), not the
// classic untimed tolerance of the pair (7 s for some stars, which would alarm needlessly).

import { t } from "../i18n.js";
import "./guard_messages.js";

/** The server's default options.max_gap_s (backend/starcal/reductions/arc_length.py). */
export const MAX_GAP_S = 324;

export function arcMode(session) {
  return session?.options?.mode === "classic" ? "classic" : "compensated";
}

/** {mode, limit_s} for a pair whose classic tolerance is ``tolerance_s`` (null if unknown). */
export function pairLimit(session, tolerance_s) {
  const mode = arcMode(session);
  if (mode === "classic") return { mode, limit_s: tolerance_s };
  const g = Number(session?.options?.max_gap_s);
  return { mode, limit_s: Number.isFinite(g) && g >= 0 ? g : MAX_GAP_S };
}

/** The running timer's text. */
export function timerText(lim, s) {
  const key = lim.mode === "classic" ? "arc.pair_timer" : "guard.timer";
  return t(key, { s: s.toFixed(1), tol: lim.limit_s ?? "—", max: lim.limit_s });
}

/** The verdict on a saved pair: "! …" when over the limit, "" when no limit is known. */
export function pairVerdict(lim, dt) {
  if (dt === null || lim.limit_s === null) return "";
  const over = dt > lim.limit_s;
  if (lim.mode === "classic") {
    return over ? `! ${t("arc.out_of_window", { dt: dt.toFixed(1), tol: lim.limit_s })}`
      : t("arc.in_window", { dt: dt.toFixed(1), tol: lim.limit_s });
  }
  return over ? `! ${t("guard.over", { dt: dt.toFixed(1), max: lim.limit_s })}`
    : t("guard.within", { dt: dt.toFixed(1), max: lim.limit_s });
}
