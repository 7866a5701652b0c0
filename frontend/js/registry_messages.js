// Texts of the registered site / base point pickers on the session set-up, English and 简体中文.

import { registerMessages } from "../i18n.js";

registerMessages({
  en: {
    "registry.site": "Registered site",
    "registry.site_typed": "(not registered: coordinates typed below)",
    "registry.site_locked": "Coordinates of the registered site {name}. To type others, pick “not registered” above.",
    "registry.base_point": "Base point",
    "registry.base_point_none": "(none)",
  },
  "zh-CN": {
    "registry.site": "已登记测站",
    "registry.site_typed": "（未登记：在下方输入坐标）",
    "registry.site_locked": "已登记测站 {name} 的坐标。如需输入其他坐标，请在上方选择“未登记”。",
    "registry.base_point": "基准点",
    "registry.base_point_none": "（无）",
  },
});
