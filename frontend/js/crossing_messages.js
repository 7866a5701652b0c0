// Texts of the equal-altitude clock, crossing countdowns and reading checks, English and 简体中文.

import { registerMessages } from "../i18n.js";

registerMessages({
  en: {
    "cross.utc": "UTC {utc}",
    "cross.title": "Crossings of the group's altitude",
    "cross.in": "crosses in {left}",
    "cross.ago": "crossed {ago} ago",
    "cross.far": "Elevation read {el}° is {off}° from the group's altitude {alt}°: check the reading or the altitude set on the instrument, and discard the sighting if it was not at the group's altitude.",
    "cross.early": "{target} was marked {min} min before it crosses the group's altitude (at {utc} UTC): is it the right star? Check the target, or discard the sighting and wait for the crossing.",
  },
  "zh-CN": {
    "cross.utc": "UTC {utc}",
    "cross.title": "各星通过本组高度的时刻",
    "cross.in": "{left} 后通过",
    "cross.ago": "已通过 {ago}",
    "cross.far": "读数高度 {el}° 与本组高度 {alt}° 相差 {off}°：请检查读数或仪器所设高度；若并非在本组高度观测，请舍弃该次观测。",
    "cross.early": "{target} 的观测时刻比其通过本组高度（UTC {utc}）早 {min} 分钟：是否为正确的星？请检查目标星，或舍弃该次观测并等待其通过。",
  },
});
