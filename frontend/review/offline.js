// The review pages work offline after one visit: the field app's service worker (/sw.js, scope
// "/") keeps them and plotly.js; register it from here too, for a reviewer who never opened
// the field app on this device.
if ("serviceWorker" in navigator) {
  navigator.serviceWorker.register("/sw.js", { scope: "/" }).catch(() => {});
}
