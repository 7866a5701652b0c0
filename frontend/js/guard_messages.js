// Texts of the compensated-mode drift guard on the arc-length pair timer, English and 简体中文.

import { registerMessages } from "../i18n.js";

registerMessages({
  en: {
    "guard.timer": "Since Polaris: {s} s · drift guard {max} s (compensated mode)",
    "guard.over": "Polaris was read {dt} s before the star, more than the drift guard of {max} s: the instrument may have drifted (index, level, temperature). Read Polaris again just before the star, or after it to bracket the pair.",
    "guard.within": "Within the drift guard ({dt} s ≤ {max} s)",
    "guard.column": "Limit (s)",
  },
  "zh-CN": {
    "guard.timer": "距北极星：{s} 秒 · 漂移限 {max} 秒（补偿模式）",
    "guard.over": "北极星读数比该星早 {dt} 秒，超过漂移限 {max} 秒：仪器可能已漂移（指标、水准、温度）。请在该星之前重新照准北极星，或在其后再照准北极星构成夹测。",
    "guard.within": "在漂移限之内（{dt} 秒 ≤ {max} 秒）",
    "guard.column": "限值（秒）",
  },
});
