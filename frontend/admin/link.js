// The review pages' header link to the administration pages, in the page's language: its
// texts come from this folder's table, so the review pages' own messages stay untouched.
import { t } from "../i18n.js";
import "./text.js";

function label() {
  for (const a of document.querySelectorAll("a[data-admin-link]")) a.textContent = t("admin.link");
}
label();
document.addEventListener("starcal:language", label);
