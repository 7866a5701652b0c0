// Export downloads for a signed-in reviewer: a plain link to /api/v1/exports/... would be sent
// without the bearer token (401), so a click on any such link fetches it with the token and
// saves the answer as a file (Blob + a temporary <a download>). What went wrong is said next
// to the link, with what to do.

import { registerMessages, t } from "../i18n.js";
import { getToken, language } from "./common.js";
import { serverText } from "../servermessages.js";

registerMessages({
  en: {
    "review.download_busy": "Downloading…",
    "review.download_401": "The download needs your account: sign in again on this page (reload it), then click the link again.",
    "review.download_403": "Your account may not download this export: ask a supervisor.",
    "review.download_offline": "The server cannot be reached: connect to it and click the link again.",
    "review.download_failed": "The server refused the download ({status}: {detail}).",
  },
  "zh-CN": {
    "review.download_busy": "正在下载……",
    "review.download_401": "下载需要登录：请在本页重新登录（刷新页面）后再次点击链接。",
    "review.download_403": "您的账号无权下载此导出：请联系审核员。",
    "review.download_offline": "无法连接服务器：连接后再次点击链接。",
    "review.download_failed": "服务器拒绝下载（{status}：{detail}）。",
  },
});

const EXPORTS = "/api/v1/exports/";

function fileName(response, url) {
  const cd = response.headers.get("content-disposition") || "";
  const m = /filename\*?=(?:UTF-8'')?"?([^";]+)"?/i.exec(cd);
  if (m) return decodeURIComponent(m[1]);
  const path = new URL(url, location.href).pathname.split("/").pop() || "export";
  const part = new URL(url, location.href).searchParams.get("part");
  return part ? path.replace(/(\.\w+)$/, `-${part}$1`) : path;
}

function say(link, text) {
  let slot = link.nextElementSibling?.classList?.contains("download-status") ? link.nextElementSibling : null;
  if (!slot) {
    slot = document.createElement("span");
    slot.className = "download-status";
    slot.setAttribute("role", "status");
    link.insertAdjacentElement("afterend", slot);
  }
  slot.textContent = text;
  return slot;
}

async function download(link) {
  const url = link.href;
  link.setAttribute("aria-busy", "true");
  const slot = say(link, t("review.download_busy"));
  let res;
  try {
    const token = getToken();
    res = await fetch(url, { headers: token ? { Authorization: `Bearer ${token}` } : {}, cache: "no-store" });
  } catch (_e) {
    link.removeAttribute("aria-busy");
    slot.textContent = t("review.download_offline");
    slot.classList.add("error");
    return;
  }
  link.removeAttribute("aria-busy");
  if (!res.ok) {
    let detail = res.statusText;
    try { detail = (await res.json()).detail.map((d) => serverText(d, language())).join("; "); } catch (_e) { /* not JSON */ }
    slot.textContent = res.status === 401 ? t("review.download_401") : res.status === 403 ? t("review.download_403")
      : t("review.download_failed", { status: res.status, detail });
    slot.classList.add("error");
    return;
  }
  const blob = await res.blob();
  const href = URL.createObjectURL(blob);
  const a = document.createElement("a");
  a.href = href;
  a.download = fileName(res, url);
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(href), 60_000);
  slot.textContent = "";
  slot.classList.remove("error");
  link.dataset.downloaded = a.download;
}

document.addEventListener("click", (ev) => {
  const link = /** @type {HTMLAnchorElement|null} */ (/** @type {Element} */ (ev.target).closest?.("a[href]"));
  if (!link || ev.defaultPrevented || ev.button !== 0 || ev.metaKey || ev.ctrlKey) return;
  if (!new URL(link.href, location.href).pathname.startsWith(EXPORTS)) return;
  ev.preventDefault();
  download(link);
});
