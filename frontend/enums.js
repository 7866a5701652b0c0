// The server's enum values in words, for both apps (field app and review pages): methods,
// session statuses, arc-length modes, roles, audit actions and entities, pairings, verdict
// words. label(kind, value) gives the current language's word; an unknown value is shown as
// it came (so a new server value is never hidden), and the e2e zh-CN walk fails on it.

import { getLanguage, registerMessages, t } from "./i18n.js";

/** @type {Record<string, Record<string, [string, string]>>} kind → value → [en, zh-CN] */
const WORDS = {
  method: {
    arc_length: ["arc length", "角距法"],
    time_angle: ["time angle", "时角法"],
    equal_altitude: ["equal altitude", "等高法"],
  },
  status: {
    draft: ["draft", "草稿"],
    submitted: ["submitted", "已提交"],
    approved: ["approved", "已批准"],
    returned: ["returned", "已退回"],
  },
  mode: {
    compensated: ["compensated", "补偿模式"],
    classic: ["classic", "经典模式"],
  },
  role: {
    observer: ["observer", "观测员"],
    supervisor: ["supervisor", "审核员"],
    admin: ["admin", "管理员"],
  },
  action: {
    create: ["created", "创建"],
    update: ["changed", "修改"],
    "status:draft": ["status → draft", "状态 → 草稿"],
    "status:submitted": ["status → submitted", "状态 → 已提交"],
    "status:approved": ["status → approved", "状态 → 已批准"],
    "status:returned": ["status → returned", "状态 → 已退回"],
    exclude: ["excluded", "剔除"],
    include: ["restored", "恢复"],
    "four-eyes-override": ["four-eyes rule overridden", "越过双人复核"],
    revoke: ["revoked", "撤销"],
    activate: ["activated", "启用"],
    login: ["signed in", "登录"],
    login_failed: ["sign-in failed", "登录失败"],
    logout: ["signed out", "退出"],
  },
  entity: {
    sessions: ["session", "测段"],
    sightings: ["sighting", "观测"],
    reductions: ["reduction", "归算"],
    users: ["user", "用户"],
    instruments: ["instrument", "仪器"],
    sites: ["site", "测站"],
    base_points: ["base point", "基点"],
    campaigns: ["campaign", "检校活动"],
    api_keys: ["station key", "测站密钥"],
    pointing_models: ["pointing model", "指向模型"],
    eop: ["EOP table", "地球定向参数表"],
  },
  pairing: {
    bracketed: ["bracketed", "前后夹"],
    preceding: ["preceding", "前向"],
    following: ["following", "后向"],
  },
  face: { L: ["L", "盘左"], R: ["R", "盘右"] },
  unit: {
    arcsec: ["″", "″"], s: ["s", "秒"], min: ["min", "分钟"], months: ["months", "月"], nights: ["nights", "夜"],
    sightings: ["sightings", "次观测"], stars: ["stars", "颗星"], groups: ["groups", "组"], fraction: ["fraction", "比例"],
  },
  phase: { pre: ["before", "检校前"], post: ["after", "检校后"] },
  // request values the server may list as allowed (servermessages.js, choice.one_of)
  instrument_kind: {
    phototheodolite: ["phototheodolite", "光电经纬仪"], total_station: ["total station", "全站仪"],
    theodolite: ["theodolite", "经纬仪"], telescope: ["telescope", "望远镜"], other: ["other", "其他"],
  },
  scope: { ingest: ["ingest", "录入"], read: ["read", "只读"], account: ["account", "账户的全部权限"] },
  coordinates: { astronomical: ["astronomical", "天文坐标"], geodetic: ["geodetic", "大地坐标"] },
  decision: { approve: ["approve", "批准"], return: ["return", "退回"] },
  part: { sightings: ["sightings", "观测记录"], results: ["results", "归算结果"], checks: ["checks", "检查结果"] },
  convention: {
    south0_east90: ["south = 0°, east = 90°", "南为 0°、东为 90°"],
    south0_west90: ["south = 0°, west = 90°", "南为 0°、西为 90°"],
    north0_east90: ["north = 0°, east = 90°", "北为 0°、东为 90°"],
  },
  // rule ids of the rule sets (backend/starcal/standards/rulesets/*.json) and the pointing
  // spec's failed limits (services/history.py spec_failed)
  rule: {
    sightings_per_star_min: ["sightings per star (min)", "每颗星观测次数（下限）"],
    sightings_per_star_max: ["sightings per star (max)", "每颗星观测次数（上限）"],
    stars_per_group_min: ["stars per group (min)", "每组星数（下限）"],
    stars_per_group_max: ["stars per group (max)", "每组星数（上限）"],
    sightings_per_group_min: ["sightings per group (min)", "每组观测次数（下限）"],
    group_duration_max: ["group duration (max)", "每组观测时长（上限）"],
    unit_weight_rms_max: ["unit-weight RMS (max)", "单位权中误差（上限）"],
    group_sigma_longitude_max: ["group longitude σ (max)", "组经度中误差（上限）"],
    group_sigma_latitude_max: ["group latitude σ (max)", "组纬度中误差（上限）"],
    group_rejected_fraction_max: ["rejected sightings in a group (max)", "组内剔除比例（上限）"],
    groups_per_night_max: ["groups per night (max)", "每晚组数（上限）"],
    nights_min: ["nights at a point (min)", "一点夜数（下限）"],
    groups_min: ["groups at a point (min)", "一点总组数（下限）"],
    rejected_groups_fraction_max: ["rejected groups at a point (max)", "舍星组比例（上限）"],
    point_sigma_latitude_max: ["point latitude σ (max)", "点纬度中误差（上限）"],
    point_sigma_longitude_max: ["point longitude σ (max)", "点经度中误差（上限）"],
    group_deviation_longitude_max: ["group longitude deviation (max)", "组经度偏差（上限）"],
    group_deviation_latitude_max: ["group latitude deviation (max)", "组纬度偏差（上限）"],
    personal_equation_change_max: ["personal equation change (max)", "人仪差变动（上限）"],
    calibration_interval_max: ["months between calibrations (max)", "两次标定间隔（上限）"],
    same_observer: ["same observer before and after", "前后同一观测员"],
    same_instrument: ["same instrument before and after", "前后同一仪器"],
    pointing_error: ["pointing error |Δ|", "指向误差 |Δ|"],
    sigma: ["σ", "σ"],
    rms: ["RMS", "RMS"],
  },
};

registerMessages(Object.fromEntries(["en", "zh-CN"].map((lang, i) => [lang, Object.fromEntries(
  Object.entries(WORDS).flatMap(([kind, values]) => Object.entries(values).map(([v, words]) => [`enum.${kind}.${v}`, words[i]]))),
])));

/** Every raw value this table knows, for the tests: {kind: [value, ...]}. */
export const ENUMS = Object.fromEntries(Object.entries(WORDS).map(([k, v]) => [k, Object.keys(v)]));

/**
 * The word for a server enum value: label("status", "approved") → "已批准" in zh-CN.
 * @param {keyof typeof WORDS | string} kind @param {string|null|undefined} value
 * @returns {string}
 */
export function label(kind, value) {
  if (value === null || value === undefined || value === "") return "";
  const known = WORDS[kind]?.[String(value)];
  return known ? t(`enum.${kind}.${value}`) : String(value);
}

/** Kinds whose values a request sends, in the order :func:`choiceWord` looks a value up. */
const CHOICE_KINDS = ["method", "status", "role", "mode", "pairing", "face", "phase", "instrument_kind", "scope",
  "coordinates", "decision", "convention", "part"];

/**
 * The word in ``lang`` for a value the server lists as allowed (any request enum), undefined
 * for a value of none (a term name, a format id: shown as sent).
 * @param {unknown} value @param {string} lang @returns {string|undefined}
 */
export function choiceWord(value, lang) {
  if (typeof value !== "string") return undefined;
  const i = lang === "zh-CN" ? 1 : 0;
  for (const kind of CHOICE_KINDS) {
    const words = WORDS[kind]?.[value];
    if (words) return words[i];
  }
  return undefined;
}

/** A comma-separated list of rule ids ("groups_min, nights_min") in words. */
export function ruleList(text) {
  return String(text || "").split(/,\s*/).filter(Boolean).map((r) => label("rule", r)).join(", ");
}

/** Plotly's calendar words and date formats in the interface language (plotly.js locale). */
export const PLOTLY_LOCALES = {
  "zh-CN": {
    moduleType: "locale",
    name: "zh-CN",
    dictionary: {
      Autoscale: "自动缩放", "Box Select": "矩形选择", "Download plot as a png": "下载图表为 PNG 图片",
      "Lasso Select": "套索选择", "Pan": "平移", "Reset axes": "重置坐标轴", "Zoom": "缩放",
      "Zoom in": "放大", "Zoom out": "缩小", "Toggle Spike Lines": "切换尖峰线",
      "Show closest data on hover": "悬停显示最近的数据", "Compare data on hover": "悬停比较数据",
      "Double-click to zoom back out": "双击缩小", "Click to enter Colorscale title": "点击输入色阶标题",
      "Click to enter X axis title": "点击输入 X 轴标题", "Click to enter Y axis title": "点击输入 Y 轴标题",
      "Click to enter Plot title": "点击输入图表标题", "Produced with Plotly.js": "由 Plotly.js 生成",
    },
    format: {
      days: ["星期日", "星期一", "星期二", "星期三", "星期四", "星期五", "星期六"],
      shortDays: ["周日", "周一", "周二", "周三", "周四", "周五", "周六"],
      months: ["一月", "二月", "三月", "四月", "五月", "六月", "七月", "八月", "九月", "十月", "十一月", "十二月"],
      shortMonths: ["1月", "2月", "3月", "4月", "5月", "6月", "7月", "8月", "9月", "10月", "11月", "12月"],
      date: "%Y-%m-%d",
      year: "%Y年",
      month: "%Y年%-m月",
      dayMonth: "%-m月%-d日",
      dayMonthYear: "%Y年%-m月%-d日",
      periods: ["上午", "下午"],
      decimal: ".",
      thousands: ",",
    },
  },
};

/** The plotly config entries for the interface language (registers the locale once). */
export function plotlyLocale() {
  const lang = getLanguage();
  const loc = PLOTLY_LOCALES[lang];
  const Plotly = typeof window !== "undefined" ? window.Plotly : undefined;
  if (!loc || !Plotly) return {};
  if (!registered.has(lang)) {
    Plotly.register(loc);
    registered.add(lang);
  }
  return { locale: lang };
}
const registered = new Set();
