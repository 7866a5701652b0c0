// Night mode before the first paint (a classic script in <head>, no inline code): the choice
// the field app keeps in localStorage "starcal.night" puts class "night" on <html>, so the
// field app and the review pages open dark (never a white page). The CSS then passes the
// whole page through the SVG filter #starcal-night (field) or #starcal-night-invert (the
// light review pages): every pixel becomes dim red, native controls and plotly charts too.
(function () {
  var on = false;
  try { on = localStorage.getItem("starcal.night") === "1"; } catch (_e) { on = false; }
  document.documentElement.classList.toggle("night", on);
}());
