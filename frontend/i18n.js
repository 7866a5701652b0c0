// StarCal's one message table (English and 简体中文) and its t() function.
//
// Every piece of text the app shows goes through t(key, params). Keys are dotted
// ("arc.mark"); params fill {name} placeholders: t("sync.unsynced", {n: 3}).
//
// Other pages (e.g. frontend/review/) add their own keys from a second file:
//
//     import { registerMessages, t, setLanguage } from "../i18n.js";
//     registerMessages({ en: { "review.title": "History" }, "zh-CN": { "review.title": "历史" } });
//
// (`register` is the same function.) A key registered twice keeps the last text.
//
// Language: the user's choice is kept in localStorage "starcal.lang"; the default comes from
// the browser (navigator.languages): any "zh*" gives zh-CN, anything else English.
// applyI18n(root) fills elements marked data-i18n (text), data-i18n-placeholder,
// data-i18n-title and data-i18n-aria-label. Keys that are missing in the current language are
// collected in missingKeys() (tests assert it stays empty), and fall back to English.

export const LANGUAGES = { en: "English", "zh-CN": "简体中文" };
const STORAGE_KEY = "starcal.lang";

const TABLE = {
  en: {
    "app.title": "StarCal field",
    "app.subtitle": "Instrument calibration against the stars",
    "nav.setup": "Session",
    "nav.plan": "Plan",
    "nav.observe": "Observe",
    "nav.results": "Results",
    "common.save": "Save",
    "common.cancel": "Cancel",
    "common.close": "Close",
    "common.yes": "yes",
    "common.no": "no",
    "common.none": "—",
    "common.loading": "Working…",
    "common.error": "Error",
    "common.offline_needed": "This needs the server; you are offline. Everything you enter is kept.",
    "status.online": "online",
    "status.offline": "offline",
    "status.unsynced": "Unsynced: {n}",
    "status.synced_all": "All synced",
    "status.sync_now": "Sync now",
    "status.clock": "Clock offset {ms} ms (±{rtt} ms)",
    "status.clock_unknown": "Clock offset not measured",
    "status.night": "Night mode",
    "status.review": "Review",
    "status.language": "Language",
    "status.menu": "Language, night mode, review, sign out",
    "status.logout": "Sign out",
    "status.persisted": "Storage persistent",
    "status.not_persisted": "Storage may be evicted",
    "login.title": "Sign in",
    "login.username": "User name",
    "login.password": "Password",
    "login.submit": "Sign in",
    "login.failed": "Sign-in failed: check the user name and password.",
    "login.offline_kept": "Signed in as {user} (token kept for offline use)",
    "setup.title": "Session setup",
    "setup.method": "Method",
    "setup.method.arc_length": "Star arc length (Polaris → star → Polaris)",
    "setup.method.equal_altitude": "Multi-star equal altitude",
    "setup.method.time_angle": "Time angle (pointing model)",
    "setup.instrument": "Instrument",
    "setup.instrument_none": "(not in the register)",
    "setup.instrument_text": "Instrument (type / serial)",
    "setup.observer": "Observer",
    "setup.site": "Site",
    "setup.latitude": "Latitude (N +)",
    "setup.longitude": "Longitude (E +)",
    "setup.height": "Height (m)",
    "setup.approximate": "Site is approximate (tablet GNSS / map)",
    "setup.locate": "Use the tablet's position",
    "setup.locating": "Asking the tablet for its position…",
    "setup.located": "Position from the tablet: ±{acc} m",
    "setup.locate_failed": "No position from the tablet ({why}); type it in.",
    "setup.angle_hint": "DMS (40 01 23.4 or 40°01′23.4″) or decimal degrees",
    "setup.meteo": "Meteo (edit as the night goes on)",
    "setup.temperature": "Temperature (°C)",
    "setup.pressure": "Pressure (hPa)",
    "setup.humidity": "Relative humidity (%)",
    "setup.start": "Start session",
    "setup.started": "Session {id} started",
    "setup.current": "Current session: {id} · {method}",
    "setup.arc_mode": "Arc-length reduction",
    "setup.arc_mode.compensated": "Compensated: every reading's UTC, the stars' motion computed",
    "setup.arc_mode.classic": "Classic: untimed pairs within each star's tolerance",
    "setup.pending": "Session kept on the tablet: it is created on the server as soon as it can be reached.",
    "setup.pending_id": "(not yet on the server)",
    "setup.update_meteo": "Update meteo",
    "setup.meteo_updated": "Meteo updated: applies to the next sightings",
    "setup.new": "New session",
    "plan.title": "Plan",
    "plan.start": "Start (UTC)",
    "plan.now": "Now",
    "plan.window": "Window (min)",
    "plan.min_el": "Lowest elevation (°)",
    "plan.max_el": "Highest elevation (°)",
    "plan.n_stars": "Stars",
    "plan.max_mag": "Faintest magnitude",
    "plan.far": "Only stars more than 90° from Polaris (the paper's preference)",
    "plan.altitude": "Altitude (° as read)",
    "plan.compute": "Compute plan",
    "plan.cached": "Plan from {when} (kept for offline use)",
    "plan.none": "No plan yet.",
    "plan.star": "Star",
    "plan.mag": "Mag",
    "plan.az": "Az (°)",
    "plan.el": "El (°)",
    "plan.arc": "Arc to Polaris (°)",
    "plan.tol1": "Untimed tolerance 1″ (s)",
    "plan.tol05": "0.5″ (s)",
    "plan.long": "long",
    "plan.crossing": "Crossing (UTC)",
    "plan.quadrant": "Quadrant",
    "plan.rate": "Rate (°/min)",
    "plan.rising": "rising",
    "plan.setting": "setting",
    "plan.timeline": "Crossings over the hour",
    "plan.quadrants": "Per quadrant: {counts}",
    "plan.polaris": "Polaris at Az {az}°, El {el}°",
    "observe.no_session": "Start a session first.",
    "observe.next": "Next: {target}",
    "observe.next_polaris": "Sight Polaris",
    "observe.next_star": "Sight star {i}: {target}",
    "observe.where": "Az ≈ {az}°, El ≈ {el}°",
    "observe.done": "Sequence complete. Add more stars or reduce the session.",
    "observe.target": "Target",
    "observe.mark": "Mark",
    "observe.marked": "Marked {utc}",
    "observe.azimuth": "Azimuth",
    "observe.elevation": "Elevation",
    "observe.face": "Face",
    "observe.face_l": "L",
    "observe.face_r": "R",
    "observe.save": "Save sighting",
    "observe.discard": "Discard mark",
    "observe.skip": "Skip this star",
    "observe.saved": "Saved {target} ({n} sightings)",
    "observe.must_mark": "Press Mark at the instant of the sighting first.",
    "observe.sightings": "Sightings",
    "observe.discard_rejected": "refused by the server: discard",
    "arc.pair_timer": "Since Polaris: {s} s · tolerance {tol} s",
    "arc.pair_timer_idle": "Pair timer starts when Polaris is marked",
    "arc.out_of_window": "Out of the untimed window: {dt} s > {tol} s (fine in compensated mode; flagged for classic)",
    "arc.in_window": "Within the untimed window ({dt} s ≤ {tol} s)",
    "arc.pairs": "Pairs",
    "arc.residual": "Residual (″)",
    "arc.dt": "Δt (s)",
    "arc.pending": "pending (offline)",
    "arc.summary": "Δ = {delta}″, σ = {sigma}″, n = {n}",
    "arc.summary_provisional": "≈ Δ = {delta}″, σ = {sigma}″, n = {n} (provisional, computed on the tablet)",
    "arc.provisional_legend": "≈ provisional: computed on the tablet (face left, from the plan's ephemeris); the server's value replaces it when online",
    "arc.provisional_title": "Provisional, computed on the tablet; the server's value replaces it when online. d − K = {dk}″",
    "arc.coarse_title": "From the coarse bright-star table (the star is not one of the plan's): ±{bound}″",
    "arc.coarse_legend": "≈* from the coarse bright-star table (a star not in the plan): ±{bound}″",
    "arc.summary_coarse_left_out": "; {k} pair(s) from the bright-star table (≈*) left out",
    "arc.summary_coarse": " — from the coarse bright-star table only: ±{bound}″",
    "ea.group": "Group",
    "ea.new_group": "New group",
    "ea.current_star": "Star: {target}",
    "ea.counts_star": "This star: {n} sightings (rule {min}–{max})",
    "ea.counts_group": "Group: {n} sightings, {stars} stars (rule ≥ {min_n} sightings, {min_s}–{max_s} stars)",
    "ea.countdown": "Group hour: {left} left",
    "ea.countdown_idle": "The group's hour starts with its first sighting",
    "ea.next_star": "Next star",
    "ea.m0": "Live m0 = {m0}″ (φ {lat}, λ {lon})",
    "ea.m0_pending": "Live m0 after 3 stars",
    "ea.per_star": "Per-star residuals",
    "ea.warn_few": "{target} has only {n} sightings: the rule asks at least {min}",
    "ea.warn_many": "{target} already has {n} sightings: the rule asks at most {max}",
    "ea.warn_time": "Less than {min} min left in the group's hour",
    "ea.warn_over": "The group's hour is over: further sightings break the rule",
    "ea.warn_m0": "m0 {m0}″ is above the limit {limit}″",
    "ea.warn_stars": "Already {n} stars: the rule allows at most {max}",
    "ea.warn_quadrant": "No star yet in quadrant(s) {q}",
    "results.title": "Results",
    "results.reduce": "Reduce the session on the server",
    "results.stored": "Stored reduction version {v}",
    "results.checks": "Rule checks",
    "results.rule": "Rule",
    "results.value": "Value",
    "results.limit": "Limit",
    "results.passed": "Passed",
    "results.pointing": "Pointing error Δ",
    "results.sigma": "σ",
    "results.latitude": "Latitude",
    "results.longitude": "Longitude",
    "results.m0": "m0",
    "results.need_sync": "Sync all sightings before reducing ({n} unsynced).",
    "errors.field": "{field}: {message}",
    "errors.angle": "Not an angle: use DMS (12 34 56.7) or decimal degrees",
    "errors.range": "Must be between {min} and {max}",
    "errors.required": "Required",
    "errors.network": "The server cannot be reached; the data stays on this tablet.",
    "errors.auth": "Sign in again: the token has expired.",
    "errors.sighting": "sighting {n}",
    "errors.group": "group",
    "errors.utc": "time (UTC)",
  },
  "zh-CN": {
    "app.title": "StarCal 野外",
    "app.subtitle": "以恒星标定仪器",
    "nav.setup": "测段",
    "nav.plan": "计划",
    "nav.observe": "观测",
    "nav.results": "结果",
    "common.save": "保存",
    "common.cancel": "取消",
    "common.close": "关闭",
    "common.yes": "是",
    "common.no": "否",
    "common.none": "—",
    "common.loading": "处理中…",
    "common.error": "错误",
    "common.offline_needed": "此操作需要服务器，当前离线。已输入的数据都保存在本机。",
    "status.online": "在线",
    "status.offline": "离线",
    "status.unsynced": "未同步：{n}",
    "status.synced_all": "已全部同步",
    "status.sync_now": "立即同步",
    "status.clock": "时钟偏差 {ms} 毫秒（±{rtt} 毫秒）",
    "status.clock_unknown": "尚未测定时钟偏差",
    "status.night": "夜间模式",
    "status.review": "审核",
    "status.language": "语言",
    "status.menu": "语言、夜间模式、审核、退出",
    "status.logout": "退出",
    "status.persisted": "存储已持久化",
    "status.not_persisted": "存储可能被清除",
    "login.title": "登录",
    "login.username": "用户名",
    "login.password": "密码",
    "login.submit": "登录",
    "login.failed": "登录失败：请检查用户名和密码。",
    "login.offline_kept": "已登录：{user}（令牌已保存，可离线使用）",
    "setup.title": "测段设置",
    "setup.method": "方法",
    "setup.method.arc_length": "恒星角距法（北极星 → 恒星 → 北极星）",
    "setup.method.equal_altitude": "多星近似等高法",
    "setup.method.time_angle": "时角法（指向模型）",
    "setup.instrument": "仪器",
    "setup.instrument_none": "（未登记）",
    "setup.instrument_text": "仪器（型号／编号）",
    "setup.observer": "观测员",
    "setup.site": "测站",
    "setup.latitude": "纬度（北为正）",
    "setup.longitude": "经度（东为正）",
    "setup.height": "高程（米）",
    "setup.approximate": "测站坐标为近似值（平板定位／地图）",
    "setup.locate": "使用平板定位",
    "setup.locating": "正在获取平板位置…",
    "setup.located": "平板定位：±{acc} 米",
    "setup.locate_failed": "无法获取平板位置（{why}），请手动输入。",
    "setup.angle_hint": "度分秒（40 01 23.4 或 40°01′23.4″）或十进制度",
    "setup.meteo": "气象（夜间可随时修改）",
    "setup.temperature": "气温（°C）",
    "setup.pressure": "气压（hPa）",
    "setup.humidity": "相对湿度（%）",
    "setup.start": "开始测段",
    "setup.started": "测段 {id} 已开始",
    "setup.current": "当前测段：{id} · {method}",
    "setup.arc_mode": "角距法归算模式",
    "setup.arc_mode.compensated": "补偿模式：使用每次读数的 UTC，计算恒星运动",
    "setup.arc_mode.classic": "经典模式：各星容许时间内的不计时配对",
    "setup.pending": "测段已保存在本机：连上服务器后即自动创建。",
    "setup.pending_id": "（尚未上传服务器）",
    "setup.update_meteo": "更新气象",
    "setup.meteo_updated": "气象已更新：用于之后的观测",
    "setup.new": "新测段",
    "plan.title": "观测计划",
    "plan.start": "开始时间（UTC）",
    "plan.now": "现在",
    "plan.window": "时段（分钟）",
    "plan.min_el": "最低高度角（°）",
    "plan.max_el": "最高高度角（°）",
    "plan.n_stars": "星数",
    "plan.max_mag": "最暗星等",
    "plan.far": "只选与北极星角距大于 90° 的星（论文推荐）",
    "plan.altitude": "高度角（°，读数）",
    "plan.compute": "计算计划",
    "plan.cached": "计划计算于 {when}（已保存，可离线使用）",
    "plan.none": "尚无计划。",
    "plan.star": "星名",
    "plan.mag": "星等",
    "plan.az": "方位（°）",
    "plan.el": "高度（°）",
    "plan.arc": "与北极星角距（°）",
    "plan.tol1": "不计时容许 1″（秒）",
    "plan.tol05": "0.5″（秒）",
    "plan.long": "长",
    "plan.crossing": "过高度圈时刻（UTC）",
    "plan.quadrant": "象限",
    "plan.rate": "变化率（°/分）",
    "plan.rising": "上升",
    "plan.setting": "下降",
    "plan.timeline": "一小时内的过圈时刻",
    "plan.quadrants": "各象限：{counts}",
    "plan.polaris": "北极星：方位 {az}°，高度 {el}°",
    "observe.no_session": "请先开始一个测段。",
    "observe.next": "下一颗：{target}",
    "observe.next_polaris": "照准北极星",
    "observe.next_star": "照准第 {i} 颗星：{target}",
    "observe.where": "方位 ≈ {az}°，高度 ≈ {el}°",
    "observe.done": "序列已完成。可继续加星或解算测段。",
    "observe.target": "目标",
    "observe.mark": "记时",
    "observe.marked": "已记时 {utc}",
    "observe.azimuth": "方位角",
    "observe.elevation": "高度角",
    "observe.face": "盘位",
    "observe.face_l": "左",
    "observe.face_r": "右",
    "observe.save": "保存观测",
    "observe.discard": "放弃此次记时",
    "observe.skip": "跳过此星",
    "observe.saved": "已保存 {target}（共 {n} 次观测）",
    "observe.must_mark": "请在照准的瞬间先按“记时”。",
    "observe.sightings": "观测记录",
    "observe.discard_rejected": "服务器拒收：删除",
    "arc.pair_timer": "距北极星：{s} 秒 · 容许 {tol} 秒",
    "arc.pair_timer_idle": "照准北极星并记时后开始计时",
    "arc.out_of_window": "超出不计时容许：{dt} 秒 > {tol} 秒（补偿模式无碍；经典模式标记）",
    "arc.in_window": "在不计时容许之内（{dt} 秒 ≤ {tol} 秒）",
    "arc.pairs": "星对",
    "arc.residual": "残差（″）",
    "arc.dt": "Δt（秒）",
    "arc.pending": "待算（离线）",
    "arc.summary": "Δ = {delta}″，σ = {sigma}″，n = {n}",
    "arc.summary_provisional": "≈ Δ = {delta}″，σ = {sigma}″，n = {n}（暂定值，平板计算）",
    "arc.provisional_legend": "≈ 暂定值：由平板按计划星历计算（仅盘左）；联网后由服务器的值取代",
    "arc.provisional_title": "暂定值，由平板计算；联网后由服务器的值取代。d − K = {dk}″",
    "arc.coarse_title": "来自粗略亮星表（该星不在计划中）：±{bound}″",
    "arc.coarse_legend": "≈* 来自粗略亮星表（计划外的星）：±{bound}″",
    "arc.summary_coarse_left_out": "；{k} 对来自亮星表（≈*），未计入",
    "arc.summary_coarse": " — 仅来自粗略亮星表：±{bound}″",
    "ea.group": "组",
    "ea.new_group": "新组",
    "ea.current_star": "当前星：{target}",
    "ea.counts_star": "本星：{n} 次（规定 {min}–{max}）",
    "ea.counts_group": "本组：{n} 次，{stars} 颗星（规定 ≥ {min_n} 次，{min_s}–{max_s} 颗星）",
    "ea.countdown": "本组一小时：剩余 {left}",
    "ea.countdown_idle": "本组一小时从第一次观测开始计时",
    "ea.next_star": "下一颗星",
    "ea.m0": "实时 m0 = {m0}″（φ {lat}，λ {lon}）",
    "ea.m0_pending": "满 3 颗星后显示实时 m0",
    "ea.per_star": "各星残差",
    "ea.warn_few": "{target} 只有 {n} 次观测：规定至少 {min} 次",
    "ea.warn_many": "{target} 已有 {n} 次观测：规定至多 {max} 次",
    "ea.warn_time": "本组一小时剩余不足 {min} 分钟",
    "ea.warn_over": "本组一小时已过：继续观测将违反规定",
    "ea.warn_m0": "m0 {m0}″ 超过限差 {limit}″",
    "ea.warn_stars": "已有 {n} 颗星：规定至多 {max} 颗",
    "ea.warn_quadrant": "象限 {q} 尚无观测星",
    "results.title": "结果",
    "results.reduce": "在服务器上解算本测段",
    "results.stored": "已保存解算版本 {v}",
    "results.checks": "规范检查",
    "results.rule": "条款",
    "results.value": "数值",
    "results.limit": "限差",
    "results.passed": "通过",
    "results.pointing": "指向误差 Δ",
    "results.sigma": "σ",
    "results.latitude": "纬度",
    "results.longitude": "经度",
    "results.m0": "m0",
    "results.need_sync": "请先同步全部观测再解算（未同步 {n} 条）。",
    "errors.field": "{field}：{message}",
    "errors.angle": "不是角度：请用度分秒（12 34 56.7）或十进制度",
    "errors.range": "须在 {min} 与 {max} 之间",
    "errors.required": "必填",
    "errors.network": "无法连接服务器；数据保留在本机。",
    "errors.auth": "令牌已过期，请重新登录。",
    "errors.sighting": "第 {n} 条观测",
    "errors.group": "组",
    "errors.utc": "时刻（UTC）",
  },
};

const missing = new Set();
let current = null;

/** Add (or replace) keys of one or more languages: {en: {...}, "zh-CN": {...}}. */
export function registerMessages(messages) {
  for (const [lang, entries] of Object.entries(messages || {})) {
    TABLE[lang] = Object.assign(TABLE[lang] || {}, entries);
  }
}
export const register = registerMessages;

function browserLanguage() {
  const langs = (typeof navigator !== "undefined" && (navigator.languages || [navigator.language])) || [];
  for (const l of langs) {
    if (!l) continue;
    if (l.toLowerCase().startsWith("zh")) return "zh-CN";
    if (l.toLowerCase().startsWith("en")) return "en";
  }
  return "en";
}

export function getLanguage() {
  if (current) return current;
  let saved = null;
  try { saved = localStorage.getItem(STORAGE_KEY); } catch (_e) { saved = null; }
  current = saved && TABLE[saved] ? saved : browserLanguage();
  return current;
}

/** Switch language (kept for the next visit) and re-translate the document. */
export function setLanguage(lang, { persist = true } = {}) {
  current = TABLE[lang] ? lang : "en";
  if (persist) {
    try { localStorage.setItem(STORAGE_KEY, current); } catch (_e) { /* private mode */ }
  }
  if (typeof document !== "undefined") {
    document.documentElement.lang = current;
    applyI18n(document);
    document.dispatchEvent(new CustomEvent("starcal:language", { detail: current }));
  }
  return current;
}

/** The text of ``key`` in the current language, with {name} placeholders filled from params. */
export function t(key, params = {}) {
  const lang = getLanguage();
  let text = TABLE[lang]?.[key];
  if (text === undefined) {
    missing.add(`${lang}:${key}`);
    text = TABLE.en[key] ?? key;
  }
  return text.replace(/\{(\w+)\}/g, (m, name) => (params[name] !== undefined ? String(params[name]) : m));
}

/** Keys looked up but missing in the language in use (language:key), for tests. */
export function missingKeys() {
  return [...missing];
}

/** A copy of one language's table (for tests and for pages that list texts). */
export function messages(lang = getLanguage()) {
  return { ...(TABLE[lang] || {}) };
}

/** Keys present in English but not in ``lang`` (static check of the whole table). */
export function untranslatedKeys(lang = "zh-CN") {
  return Object.keys(TABLE.en).filter((k) => !(k in (TABLE[lang] || {})));
}

/** Translate every element under ``root`` that carries data-i18n* attributes.
 *  @param {ParentNode} [root] */
export function applyI18n(root = document) {
  /** @param {string} sel @returns {HTMLElement[]} */
  const all = (sel) => Array.from(root.querySelectorAll(sel));
  for (const el of all("[data-i18n]")) el.textContent = t(el.dataset.i18n);
  for (const el of all("[data-i18n-placeholder]")) /** @type {HTMLInputElement} */ (el).placeholder = t(el.dataset.i18nPlaceholder);
  for (const el of all("[data-i18n-title]")) el.title = t(el.dataset.i18nTitle);
  for (const el of all("[data-i18n-aria-label]")) {
    el.setAttribute("aria-label", t(el.dataset.i18nAriaLabel));
  }
}

if (typeof window !== "undefined") {
  window.starcalI18n = { t, messages, missingKeys, untranslatedKeys, getLanguage, setLanguage, registerMessages };
}
