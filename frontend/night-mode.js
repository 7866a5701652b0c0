// Night mode before the first paint (a classic script in <head>, no inline code): the choice
// the field app keeps in localStorage "starcal.night" puts class "night" on <html>, so the
// field app and the review pages open dark (never a white page). The CSS then passes the
// whole page through the SVG filter #starcal-night (field) or #starcal-night-invert (the
// light review pages): every pixel becomes dim red, native controls and plotly charts too.
// The filters are written here, once for every page, as a child of <html> beside <head>: they
// exist before <body> is parsed, so the first paint is already filtered.
(function () {
  var on = false;
  try { on = localStorage.getItem("starcal.night") === "1"; } catch (_e) { on = false; }
  var root = document.documentElement;
  root.classList.toggle("night", on);

  var SVG = "http://www.w3.org/2000/svg";
  // luminance-weighted red (field: dark page) / inverted luminance in red (review: light page),
  // both capped at 72 % red so full-red text is not too bright
  var FILTERS = {
    "starcal-night": "1 0.6 0.3 0 0  0 0 0 0 0  0 0 0 0 0  0 0 0 1 0",
    "starcal-night-invert": "-0.3 -0.59 -0.11 0 1  0 0 0 0 0  0 0 0 0 0  0 0 0 1 0",
  };
  if (document.getElementById("starcal-night")) return;
  var svg = document.createElementNS(SVG, "svg");
  svg.setAttribute("class", "night-filters");
  svg.setAttribute("aria-hidden", "true");
  svg.setAttribute("focusable", "false");
  svg.setAttribute("width", "0");
  svg.setAttribute("height", "0");
  svg.setAttribute("style", "position:absolute;width:0;height:0;overflow:hidden");
  Object.keys(FILTERS).forEach(function (id) {
    var filter = document.createElementNS(SVG, "filter");
    filter.setAttribute("id", id);
    filter.setAttribute("color-interpolation-filters", "sRGB");
    var matrix = document.createElementNS(SVG, "feColorMatrix");
    matrix.setAttribute("type", "matrix");
    matrix.setAttribute("values", FILTERS[id]);
    var transfer = document.createElementNS(SVG, "feComponentTransfer");
    var red = document.createElementNS(SVG, "feFuncR");
    red.setAttribute("type", "table");
    red.setAttribute("tableValues", "0 0.72");
    transfer.appendChild(red);
    filter.appendChild(matrix);
    filter.appendChild(transfer);
    svg.appendChild(filter);
  });
  root.appendChild(svg);
}());
