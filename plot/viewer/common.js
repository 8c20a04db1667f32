// quadwind viewer: helpers shared by the run page (run.js) and the campaign
// page (campaign.js). Plots are uPlot charts (plot/vendor/uPlot.iife.min.js).
"use strict";
var QW = (function () {
  // colour-blind safe (Okabe-Ito), as in the gnuplot figures
  var C = {x: "#0072B2", y: "#D55E00", z: "#009E73", k: "#000000", grey: "#999999",
           orange: "#E69F00", sky: "#56B4E9", yellow: "#F0E442", purple: "#CC79A7"};
  var CYCLE = [C.x, C.y, C.z, C.purple, C.orange, C.sky, C.k, C.grey];

  function json(id) {
    var e = document.getElementById(id);
    return e ? JSON.parse(e.textContent) : null;
  }

  // el("div", {class: "a"}, [children or text])
  function el(tag, attrs, kids) {
    var e = document.createElement(tag);
    for (var k in attrs || {}) {
      if (k === "text") e.textContent = attrs[k];
      else e.setAttribute(k, attrs[k]);
    }
    (kids || []).forEach(function (c) {
      e.appendChild(typeof c === "string" ? document.createTextNode(c) : c);
    });
    return e;
  }

  function fmt(v, digits) {
    if (v === null || v === undefined || !isFinite(v)) return "–";
    return Number(v).toPrecision(digits || 4).replace(/\.?0+(e|$)/, "$1");
  }

  function tick(v) {
    if (v === 0) return "0";
    var a = Math.abs(v);
    return a >= 1e-3 && a < 1e5 ? String(+v.toPrecision(3)) : v.toExponential(1);
  }

  // wheel: zoom x around the pointer; shift + drag: pan x. (uPlot itself:
  // drag to zoom, double-click to reset, hover for values, legend click hides.)
  function zoomPanPlugin() {
    return {hooks: {ready: function (u) {
      var over = u.over;
      over.addEventListener("wheel", function (e) {
        e.preventDefault();
        var xs = u.scales.x, rect = over.getBoundingClientRect();
        var at = u.posToVal(e.clientX - rect.left, "x");
        var f = e.deltaY < 0 ? 0.8 : 1.25;
        u.setScale("x", {min: at - (at - xs.min) * f, max: at + (xs.max - at) * f});
      }, {passive: false});
      over.addEventListener("mousedown", function (e) {
        if (!e.shiftKey) return;
        e.preventDefault();
        e.stopPropagation();
        var x0 = e.clientX, min0 = u.scales.x.min, max0 = u.scales.x.max;
        var per = (max0 - min0) / u.bbox.width * devicePixelRatio;
        function move(ev) {
          var d = (ev.clientX - x0) * per;
          u.setScale("x", {min: min0 - d, max: max0 - d});
        }
        function up() {
          document.removeEventListener("mousemove", move);
          document.removeEventListener("mouseup", up);
        }
        document.addEventListener("mousemove", move);
        document.addEventListener("mouseup", up);
      }, true);
    }}};
  }

  // a chart that follows its container's width
  var charts = [];
  function chart(container, title, opts, data) {
    var box = el("figure", {class: "qw-chart"});
    box.appendChild(el("figcaption", {text: title}));
    container.appendChild(box);
    var w = Math.max(200, box.clientWidth || container.clientWidth || 300);
    opts.width = w;
    opts.height = opts.height || Math.round(Math.min(320, Math.max(230, w * 0.5)));
    opts.plugins = (opts.plugins || []).concat([zoomPanPlugin()]);
    // y tick labels to 3 significant digits, so 2e-05 does not print as 0
    if (opts.axes && opts.axes[1] && !opts.axes[1].values)
      opts.axes[1].values = function (u, splits) { return splits.map(tick); };
    var u = new uPlot(opts, data, box);
    u.qwBox = box;
    charts.push(u);
    return u;
  }

  var resizePending = false;
  function resizeAll() {
    if (resizePending) return;
    resizePending = true;
    requestAnimationFrame(function () {
      resizePending = false;
      charts.forEach(function (u) {
        var w = Math.max(200, u.qwBox.clientWidth);
        if (Math.abs(w - u.width) > 1)
          u.setSize({width: w, height: Math.round(Math.min(320, Math.max(230, w * 0.5)))});
      });
    });
  }
  window.addEventListener("resize", resizeAll);

  return {C: C, CYCLE: CYCLE, json: json, el: el, fmt: fmt, chart: chart, charts: charts,
          resizeAll: resizeAll};
})();
