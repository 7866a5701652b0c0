// Texts of the quick-sighting aids (re-mark question, wake lock, connection truth, sign-in
// busy state), English and 简体中文.

import { registerMessages } from "../i18n.js";

registerMessages({
  en: {
    "quick.remark": "A mark was taken {s} s ago and not saved. Replace it with the one just taken?",
    "quick.remark_replace": "Replace",
    "quick.remark_keep": "Keep the first mark",
    "status.server_down": "server unreachable",
    "status.server_down_title": "The network is up but the StarCal server does not answer: everything entered is kept on the tablet and sent when it answers.",
    "status.checking": "checking…",
    "login.busy": "Signing in…",
    "point.encoder": "Aim now: Az reading {az}°, El {el}° (circle oriented by the Polaris sighting at {utc})",
    "point.true": "Now: Az {az}° (true north), El {el}°; sight Polaris for the reading to aim at",
    "wrong.fits": "Wrong star? The reading is {off}° from where {target} was; it fits {other} ({fit}′ off).",
    "wrong.none": "Wrong star? The reading is {off}° from where {target} was, and fits no star of the plan: check the target, or discard and sight again.",
    "wrong.fix": "It was {other}",
    "wrong.keep": "Keep it",
    "wrong.reason": "wrong star: typed {target}, the reading fits {other} (corrected on the tablet)",
    "wake.held": "Screen kept on while observing",
    "wake.unavailable": "This browser cannot keep the screen on: set the tablet's screen timeout to the longest.",
    "wake.refused": "The screen may turn off ({why}): set the tablet's screen timeout to the longest.",
  },
  "zh-CN": {
    "quick.remark": "{s} 秒前的记时尚未保存。用刚才的记时替换它吗？",
    "quick.remark_replace": "替换",
    "quick.remark_keep": "保留第一次记时",
    "status.server_down": "服务器无响应",
    "status.server_down_title": "网络已连接，但 StarCal 服务器没有响应：录入的数据保存在平板上，服务器响应后自动上传。",
    "status.checking": "正在检查……",
    "login.busy": "正在登录……",
    "point.encoder": "现在照准：方位读数 {az}°，高度 {el}°（按 {utc} 的北极星观测定向）",
    "point.true": "现在：方位 {az}°（真北），高度 {el}°；先照准北极星即可给出方位读数",
    "wrong.fits": "照准错星？读数距 {target} 的位置 {off}°，与 {other} 相符（差 {fit}′）。",
    "wrong.none": "照准错星？读数距 {target} 的位置 {off}°，与计划中的任何星都不符：请检查目标，或删除后重新照准。",
    "wrong.fix": "实为 {other}",
    "wrong.keep": "保留",
    "wrong.reason": "错星：输入为 {target}，读数与 {other} 相符（已在平板上更正）",
    "wake.held": "观测期间保持屏幕常亮",
    "wake.unavailable": "此浏览器无法保持屏幕常亮：请把平板的自动熄屏时间设为最长。",
    "wake.refused": "屏幕可能熄灭（{why}）：请把平板的自动熄屏时间设为最长。",
  },
});
