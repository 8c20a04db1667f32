// quadwind viewer, the campaign page: each statistic's mean and 95 % interval
// (aggregate.csv) against each swept parameter (campaign.json), one line per
// combination of the other parameters' values.
"use strict";
// one closure: the page's data, then one plot per statistic and parameter
(function () {
  var A = QW.json("qw-aggregate"), M = QW.json("qw-campaign") || {}, version = QW.json("qw-version");
  var col = {};
  A.cols.forEach(function (name, i) { col[name] = A.data[i]; });
  var rows = A.data[0].length;
  // each sweep's column: "KEY [UNIT]" (campaign.json's column), KEY in folders before the units
  var axes = (M.sweep || []).map(function (s) { return col[s.column] ? s.column : s.key; })
                            .filter(function (k) { return col[k]; });
  var stats = [["diverged_share", "diverged share", "diverged_share_ci95_lo", "diverged_share_ci95_hi"]];
  (M.statistics || []).forEach(function (s) {
    if (col[s + "_mean"]) stats.push([s + "_mean", s, s + "_ci95_lo", s + "_ci95_hi"]);
  });

  var app = document.getElementById("qw-app");
  // "1 point", "3 points", "? seeds"
  function count(n, word) { return (n === undefined || n === null ? "?" : n) + " " + word + (n === 1 ? "" : "s"); }
  var title = "quadwind campaign: " + (M.campaign || "");
  document.title = title;
  app.appendChild(QW.el("h1", {text: title}));
  app.appendChild(QW.el("p", {class: "qw-meta", text: [
    "quadwind " + (M.quadwind_version || version),
    count(M.points || rows, "point") + " × " + count(M.seeds, "seed") + " = " + count(M.runs, "run"),
    "combine " + (M.combine || "grid"),
    "swept: " + (axes.length ? axes.join(", ") : "nothing")].join(" · ")}));
  app.appendChild(QW.el("p", {class: "qw-help", text:
      "Each plot: the mean over the seeds that did not diverge, with its 95 % Student t " +
      "interval shaded and in brackets (the diverged share: Wilson interval). Where more than one parameter " +
      "is swept, each line holds the other parameters at the values in its legend. Drag to " +
      "zoom, wheel to zoom, shift + drag to pan, double-click to zoom out, click a legend " +
      "entry to hide it. Data: aggregate.csv, runs.csv, campaign.json in this folder."}));
  var nav = QW.el("nav", {class: "qw-nav"});
  app.appendChild(nav);
  var plots = QW.el("section", {class: "qw-plots"});
  app.appendChild(plots);
  if (!axes.length) {
    plots.appendChild(QW.el("p", {class: "qw-help", text: "Nothing is swept: see aggregate.csv for the one point."}));
    window.qwViewer = {charts: QW.charts};
    return;
  }

  function uniq(a) {
    var seen = {}, out = [];
    a.forEach(function (v) { var k = String(v); if (!seen[k]) { seen[k] = 1; out.push(v); } });
    return out;
  }
  function label(v) { return typeof v === "number" ? QW.fmt(v, 6) : String(v); }

  function campaignChart(st, key) {
    var vals = uniq(col[key]);
    var numeric = vals.every(function (v) { return typeof v === "number"; });
    if (numeric) vals.sort(function (p, q) { return p - q; });
    var pos = {};
    vals.forEach(function (v, i) { pos[String(v)] = i; });
    var others = axes.filter(function (k) { return k !== key; });
    var groups = {}, gkeys = [];
    for (var r = 0; r < rows; r++) {
      var g = others.map(function (k) { return k + " = " + label(col[k][r]); }).join(", ") || st[1];
      if (!groups[g]) { groups[g] = []; gkeys.push(g); }
      groups[g].push(r);
    }
    var data = [numeric ? vals.slice() : vals.map(function (v, i) { return i; })];
    var ser = [{label: key, value: function (u, v) { return v === null ? "–" : numeric ? QW.fmt(v, 6) : label(vals[v]); }}];
    var bands = [];
    gkeys.forEach(function (g, gi) {
      var c = QW.CYCLE[gi % QW.CYCLE.length];
      var m = vals.map(function () { return null; }), lo = m.slice(), hi = m.slice();
      groups[g].forEach(function (r) {
        var i = pos[String(col[key][r])];
        m[i] = col[st[0]][r];
        lo[i] = col[st[2]][r];
        hi[i] = col[st[3]][r];
      });
      var base = data.length;
      data.push(m, lo, hi);
      ser.push({label: g, stroke: c, width: 1.6, points: {show: true, size: 6},
                value: function (u, v, si, di) {
                  if (v === null || di === null || di === undefined) return "–";
                  return QW.fmt(v, 4) + " [" + QW.fmt(u.data[si + 1][di], 3) + ", " +
                         QW.fmt(u.data[si + 2][di], 3) + "]";
                }});
      // the interval's edges: no legend entry of their own, shown with their line
      ser.push({label: "95 % lo", stroke: c + "66", width: 0.8, points: {show: false}, qwEdge: true});
      ser.push({label: "95 % hi", stroke: c + "66", width: 0.8, points: {show: false}, qwEdge: true});
      bands.push({series: [base + 2, base + 1], fill: c + "22"});
    });
    var xaxis = {label: key};
    var xscale = {time: false};
    if (!numeric) {
      xaxis.splits = function () { return vals.map(function (v, i) { return i; }); };
      xaxis.values = function (u, splits) { return splits.map(function (s) { return label(vals[s]); }); };
      xscale.range = function () { return [-0.5, vals.length - 0.5]; };
    } else if (vals.length === 1) {
      xscale.range = function () { return [vals[0] - 1, vals[0] + 1]; };
    }
    var id = "st-" + st[1].replace(/[^a-z0-9]+/gi, "-") + "-" + key.replace(/[^a-z0-9]+/gi, "-");
    var edges = {
      hooks: {
        ready: function (u) {
          var rows = u.root.querySelectorAll(".u-legend .u-series");
          u.series.forEach(function (s, i) { if (s.qwEdge && rows[i]) rows[i].style.display = "none"; });
        },
        setSeries: function (u, i, o) {
          if (i === null || !o || u.series[i].qwEdge || u.series[i + 1] === undefined || !u.series[i + 1].qwEdge) return;
          if (u.series[i + 1].show !== o.show) {
            u.setSeries(i + 1, {show: o.show});
            u.setSeries(i + 2, {show: o.show});
          }
        }
      }
    };
    var u = QW.chart(plots, st[1] + " against " + key, {
      series: ser, bands: bands, scales: {x: xscale}, plugins: [edges],
      cursor: {drag: {x: true, y: false}},
      axes: [xaxis, {label: st[1], size: 70}]
    }, data);
    u.qwBox.id = id;
    return id;
  }

  stats.forEach(function (st) {
    var first = null;
    axes.forEach(function (key) {
      var id = campaignChart(st, key);
      if (!first) first = id;
    });
    nav.appendChild(QW.el("a", {href: "#" + first, text: st[1]}));
  });
  window.qwViewer = {charts: QW.charts};
})();
