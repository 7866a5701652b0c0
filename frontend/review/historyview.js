// History views shared by the dashboard and the printable history report.
import { label, ruleList } from "../enums.js";
import { el, fmt, passFail, t, table2 } from "./common.js";
import { changeChart, controlChart, draw } from "./charts.js";

export function nameOf(names, kind, id) {
  return (names && names[kind] && names[kind][String(id)]) || (id == null ? "—" : `#${id}`);
}

/** The two verdicts of the latest sessions: in specification (the instruments' own limits and
 * the rule set) and in statistical control (robust limits from the other approved sessions). */
export function verdictCard(summary, pe, st) {
  const observerView = st.observer_id && !st.instrument_id;
  if (!summary.n_sessions) {
    return el("div", { class: "verdict none", id: "verdict" }, t("review.no_data"));
  }
  let ok;
  let label;
  if (observerView) {
    ok = pe.series.length > 0 && pe.series.every((s) => s.stable);
    label = ok ? t("review.stable") : t("review.unstable");
  } else {
    ok = summary.in_spec;
    label = ok === null ? t("review.spec_no_limits") : ok ? t("review.in_spec") : t("review.out_of_spec");
  }
  const ctl = summary.in_control;
  const ctlLabel = ctl === null ? t("review.not_enough_history") : ctl ? t("review.in_control") : t("review.out_of_control");
  const cls = (v) => (v === null ? "none" : v ? "ok" : "bad");
  const list = (id, title, items) => (items.length ? el("div", { class: "card", id }, el("h3", {}, title),
    el("ul", {}, items.map((r) => el("li", {}, problemText(summary.names, r))))) : null);
  return el("div", {},
    el("div", { class: "verdicts" },
      el("div", { class: `verdict ${cls(ok)}`, id: "verdict", dataset: { ok: String(ok) } },
        `${t("review.verdict_spec_card")}: ${label}`),
      el("div", { class: `verdict ${cls(ctl)}`, id: "verdict-control", dataset: { ok: String(ctl) } },
        `${t("review.verdict_control_card")}: ${ctlLabel}`)),
    list("reasons", t("review.reasons"), summary.reason_details),
    list("control-reasons", t("review.control_reasons"), summary.control_details || []),
    list("warnings", t("review.warnings"), summary.warning_details));
}

/** A verdict word of one session: spec (in/out/unknown/no_limits) or control (in/warning/out/…). */
export function verdictBadge(kind, value) {
  if (value === null || value === undefined) return "—";
  const cls = { in: "pass", out: "fail", warning: "status-expiring" }[value] || "muted";
  return el("span", { class: `${cls} verdict-${kind}`, dataset: { verdict: value || "" } }, t(`review.${kind}_${value}`));
}

/**
 * The personal equation's rule source ("GB/T 17943-2000 grade 2: personal_equation_change_max,
 * calibration_interval_max", services/history.py pe_rules) with the rules in words.
 * @param {{source?: string, grade?: number} | null | undefined} rules
 */
export function ruleSourceText(rules) {
  const source = String((rules && rules.source) || "");
  const m = source.match(/^(.*?) grade (\d+): (.*)$/);
  if (!m) return ruleList(source);
  return `${m[1]} ${t("review.grade")} ${m[2]}: ${ruleList(m[3])}`;
}

/** A server problem {code, parameters} in the page's language, with display names. */
export function problemText(names, d) {
  const params = { ...d, instrument: nameOf(names, "instruments", d.instrument_id),
    observer: nameOf(names, "observers", d.observer_id),
    quantity: d.quantity ? t(QUANTITY_LABEL[d.quantity]) : "",
    rules: ruleList(d.rules), failed: Array.isArray(d.failed) ? ruleList(d.failed.join(", ")) : d.failed };
  const text = t(`review.reason.${d.code}`, params);
  return text === `review.reason.${d.code}` ? d.text : text;
}

/** Robust control limits drawn as the chart's centre line and bands (median ± 2σ̂ / 3σ̂). */
function chartLimits(l) {
  return l ? { ...l, mean: l.median } : null;
}

const QUANTITY_LABEL = { arc_delta: "review.arc_delta", ta_daz_cos_el: "review.ta_daz_cos_el", ta_del: "review.ta_del" };

function openSessionOnClick(div) {
  div.on("plotly_click", (ev) => {
    const id = ev.points && ev.points[0] && ev.points[0].customdata;
    if (id) location.href = `session.html?id=${id}`;
  });
}

function limitsRow(label, l, digits) {
  return { attrs: { dataset: { enough: String(l.enough) } }, cells: [label, `${l.n}${l.enough ? "" : ` (${t("review.not_enough_history")})`}`,
    fmt(l.median, digits), fmt(l.sigma, digits), `${fmt(l.lower_2sigma, digits)} … ${fmt(l.upper_2sigma, digits)}`,
    `${fmt(l.lower_3sigma, digits)} … ${fmt(l.upper_3sigma, digits)}`] };
}

/** Control limits from the approved sessions: n, median, σ̂ = 1.4826·MAD, ±2σ̂, ±3σ̂. */
export function limitsTable(rows, id) {
  return el("div", {}, table2([t("review.series"), t("review.n_approved"), t("review.median"), "σ̂", t("review.control_2s"),
    t("review.control_3s")], rows, { id }), el("p", { class: "muted" }, t("review.control_note")));
}

export async function pointingCharts(container, pointing, { staticPlot = false } = {}) {
  container.append(el("h2", {}, t("review.pointing_chart")));
  if (!pointing.series.length) { container.append(el("p", {}, t("review.no_data"))); return; }
  const grid = el("div", { class: "charts" });
  container.append(grid);
  const divs = pointing.series.map((s) => el("div", { class: "chart", id: `chart-pointing-${s.instrument_id}-${s.quantity}`,
    dataset: { points: String(s.points.length) } }));
  grid.append(...divs);
  for (const [i, s] of pointing.series.entries()) {
    const label = t(QUANTITY_LABEL[s.quantity]);
    const title = `${nameOf(pointing.names, "instruments", s.instrument_id)} — ${label}`;
    await draw(divs[i], controlChart(s.points, chartLimits(s.control_limits), { y: "value_arcsec", sigma: "sigma_arcsec", title,
      yTitle: "″", name: label, text: (p) => `#${p.session_id} ${nameOf(pointing.names, "observers", p.observer_id)}` }), { staticPlot });
    if (!staticPlot) openSessionOnClick(divs[i]);
  }
  container.append(limitsTable(pointing.series.map((s) => limitsRow(
    `${nameOf(pointing.names, "instruments", s.instrument_id)} — ${t(QUANTITY_LABEL[s.quantity])} (″)`, s.control_limits, 2)), "pointing-limits"));
}

function seriesLabel(names, s) {
  return `${nameOf(names, "observers", s.observer_id)} @ ${nameOf(names, "instruments", s.instrument_id)}`;
}

function peInfo(s, names) {
  return el("p", { class: "pe-info" },
    `${t("review.grade")} ${s.grade}${s.grade_assumed ? " (?)" : ""} · ${t("review.limit")} ±${s.rules.change_limit_s} s · `,
    `${t("review.expires")}: ${s.validity.expires_at.slice(0, 10)} `,
    el("span", { class: `status-${s.validity.status}` }, t(`review.${s.validity.status}`)),
    " · ", s.stable ? el("span", { class: "pass" }, t("review.stable")) : el("span", { class: "fail" }, t("review.unstable")),
    s.problem_details.length ? ` — ${s.problem_details.map((d) => problemText(names, { ...d, observer_id: s.observer_id,
      instrument_id: s.instrument_id })).join("; ")}` : "");
}

async function drawSeries(pe, s, peDiv, chDiv, staticPlot) {
  peDiv.dataset.points = String(s.points.length);
  chDiv.dataset.points = String(s.changes.length);
  await draw(peDiv, controlChart(s.points, chartLimits(s.control_limits), { y: "personal_equation_s", sigma: "sigma_s",
    title: `${t("review.pe_chart_of")} ${seriesLabel(pe.names, s)}`, yTitle: "dλ (s)", name: "dλ" }), { staticPlot });
  if (!staticPlot) openSessionOnClick(peDiv);
  await draw(chDiv, changeChart(s.changes, t("review.change_chart")), { staticPlot });
}

/** Personal-equation control chart and change chart: one series chosen from a list, or all
 * of them one after the other (``all``, for the printed report). */
export async function peCharts(container, pe, { all = false, staticPlot = false } = {}) {
  container.append(el("h2", {}, t("review.pe_chart")));
  if (!pe.series.length) { container.append(el("p", {}, t("review.no_data"))); return; }
  if (all) {
    for (const [i, s] of pe.series.entries()) {
      const peDiv = el("div", { class: "chart", id: `chart-pe-${i}` });
      const chDiv = el("div", { class: "chart", id: `chart-change-${i}` });
      container.append(el("h3", {}, seriesLabel(pe.names, s)), peInfo(s, pe.names), peDiv, chDiv);
      await drawSeries(pe, s, peDiv, chDiv, staticPlot);
    }
  } else {
    const chooser = el("select", { id: "pe-series", "aria-label": t("review.series") },
      pe.series.map((s, i) => el("option", { value: String(i) }, seriesLabel(pe.names, s))));
    const peDiv = el("div", { class: "chart", id: "chart-pe" });
    const chDiv = el("div", { class: "chart", id: "chart-change" });
    const info = el("div", { id: "pe-info" });
    container.append(el("label", {}, t("review.series"), chooser), info, el("div", { class: "charts" }, peDiv, chDiv));
    const show = async () => {
      const s = pe.series[Number(chooser.value)];
      info.replaceChildren(peInfo(s, pe.names));
      await drawSeries(pe, s, peDiv, chDiv, false);
    };
    chooser.addEventListener("change", show);
    await show();
  }
  container.append(limitsTable(pe.series.map((s) => limitsRow(`${seriesLabel(pe.names, s)} (s)`, s.control_limits, 3)), "pe-limits"));
}

export function campaignsTable(camp) {
  const rows = camp.campaigns.filter((c) => c.change).map((c) => ({ cells: [
    c.name, nameOf(camp.names, "observers", c.observer_id), nameOf(camp.names, "instruments", c.instrument_id),
    c.pre.at.slice(0, 10), fmt(c.pre.personal_equation_s, 3), c.post.at.slice(0, 10), fmt(c.post.personal_equation_s, 3),
    fmt(c.change.change_s, 3), `±${c.change.limit_s}`, fmt(c.change.mean_s, 3), passFail(c.change.passed)] }));
  return el("section", { id: "campaigns" }, el("h2", {}, t("review.pre_post")),
    rows.length ? table2([t("review.campaign"), t("review.observer"), t("review.instrument"), t("review.date"),
      t("review.pre"), t("review.date"), t("review.post"), t("review.change"), t("review.limit"), t("review.mean"),
      t("review.result")], rows.slice(-30).reverse(), { id: "campaigns-table" }) : el("p", {}, t("review.no_data")));
}

export function expiryTable(exp) {
  const rows = exp.items.map((i) => ({ attrs: { class: `row-${i.status}` }, cells: [
    nameOf(exp.names, "observers", i.observer_id), nameOf(exp.names, "instruments", i.instrument_id),
    i.calibrated_at.slice(0, 10), fmt(i.personal_equation_s, 3), i.expires_at.slice(0, 10), fmt(i.days_left, 0),
    el("span", { class: `status-${i.status}` }, t(`review.${i.status}`))] }));
  return el("section", { id: "expiry" }, el("h2", {}, t("review.expiry")),
    rows.length ? table2([t("review.observer"), t("review.instrument"), t("review.date"), t("review.pe"),
      t("review.expires"), t("review.days_left"), t("review.status")], rows, { id: "expiry-table" })
      : el("p", {}, t("review.no_data")));
}

export function sessionsTable(pointing, pe) {
  const pts = [...pointing.series.flatMap((s) => s.points.map((p) => ({ ...p, method: s.method, instrument_id: s.instrument_id }))),
    ...pe.series.flatMap((s) => s.points)];
  const seen = new Map();
  for (const p of pts) seen.set(p.session_id, p);
  const latest = [...seen.values()].sort((a, b) => (a.at < b.at ? 1 : -1)).slice(0, 40);
  return el("section", { id: "sessions" }, el("h2", {}, t("review.sessions")),
    table2([t("review.date"), t("review.method"), t("review.observer"), t("review.instrument"), t("review.status"),
      t("review.verdict_spec"), t("review.verdict_control"), ""],
      latest.map((p) => ({ attrs: { dataset: { session: String(p.session_id) } }, cells: [p.at.slice(0, 16).replace("T", " "), label("method", p.method),
        nameOf(pointing.names, "observers", p.observer_id) || p.observer_id,
        nameOf(pointing.names, "instruments", p.instrument_id), label("status", p.status), verdictBadge("spec", p.spec),
        verdictBadge("control", p.control), el("a", { href: `session.html?id=${p.session_id}` }, t("review.open"))] })),
      { id: "sessions-table" }));
}


/** Every number behind the charts, as tables (the printed proof). */
export function pointingTables(pointing) {
  return el("section", { id: "pointing-tables" }, pointing.series.map((s) => el("div", {},
    el("h3", {}, `${nameOf(pointing.names, "instruments", s.instrument_id)} — ${t(QUANTITY_LABEL[s.quantity])}`),
    table2([t("review.date"), t("review.session"), t("review.observer"), "″", "σ (″)", "n", t("review.verdict_spec"),
      t("review.verdict_control")],
      s.points.map((p) => ({ attrs: { class: p.control === "out" || p.spec === "out" ? "rejected" : "" }, cells: [p.at.slice(0, 10), `#${p.session_id}`,
        nameOf(pointing.names, "observers", p.observer_id), fmt(p.value_arcsec, 2), fmt(p.sigma_arcsec, 2), String(p.n ?? ""),
        verdictBadge("spec", p.spec), verdictBadge("control", p.control)] })), { class: "pointing-table" }))));
}

/** The UTC date `months` calendar months after the instant `iso` (the day clamped to the month's
 * end), as the server counts the rule set's interval (starcal.standards.months). */
export function addCalendarMonths(iso, months) {
  const d = new Date(iso);
  const total = d.getUTCMonth() + months;
  const year = d.getUTCFullYear() + Math.floor(total / 12);
  const month = ((total % 12) + 12) % 12;
  const lastDay = new Date(Date.UTC(year, month + 1, 0)).getUTCDate();
  return new Date(Date.UTC(year, month, Math.min(d.getUTCDate(), lastDay))).toISOString().slice(0, 10);
}

export function peTables(pe) {
  return el("section", { id: "pe-tables" }, pe.series.map((s) => {
    const change = new Map(s.changes.map((c) => [c.after_session_id, c]));
    return el("div", {}, el("h3", {}, seriesLabel(pe.names, s)),
      table2([t("review.date"), t("review.expires"), t("review.session"), t("review.pe"), t("review.sigma_s"), t("review.change"),
        t("review.limit"), t("review.result"), t("review.verdict_spec"), t("review.verdict_control")],
      s.points.map((p) => {
        const c = change.get(p.session_id);
        const until = addCalendarMonths(p.at, s.rules.validity_months);
        return { attrs: { class: c && !c.passed ? "rejected" : "" }, cells: [p.at.slice(0, 10), until, `#${p.session_id}`,
          fmt(p.personal_equation_s, 3), fmt(p.sigma_s, 3), c ? fmt(c.change_s, 3) : "", c ? `±${c.limit_s}` : "",
          c ? passFail(c.passed) : "", verdictBadge("spec", p.spec), verdictBadge("control", p.control)] };
      }), { class: "pe-table" }));
  }));
}
