// The administration pages' texts in the app's one message table, registered on import.
import { messages, registerMessages } from "../i18n.js";
import { ADMIN_MESSAGES } from "./messages.js";

registerMessages(ADMIN_MESSAGES);

/** True when ``key`` is a known message (probing this way records no missing key). */
export function has(key) {
  return key in messages("en");
}
