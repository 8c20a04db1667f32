// quadwind viewer, the run page: a 3D replay (canvas 2D, perspective drawn by
// hand) linked to interactive time series. Data: #qw-series (timeseries.csv,
// every stride-th row), #qw-summary (summary.json), #qw-vehicle.
"use strict";
// One closure holds the page's state (data, view, time) and its parts below:
// the replay (camera, drawVehicle, drawWind), the controls and the plots.
(function () {
  var S = QW.json("qw-series"), sum = QW.json("qw-summary") || {}, veh = QW.json("qw-vehicle");
  var col = {};
  S.cols.forEach(function (name, i) { col[name] = S.data[i]; });
  function need(name) {
    if (!col[name]) throw new Error("timeseries.csv has no column " + name);
    return col[name];
  }
  var T = need("t_s"), N = T.length, t0 = T[0], t1 = T[N - 1];
  var D2R = Math.PI / 180;
  var onset = typeof sum.wind_onset_s === "number" ? sum.wind_onset_s : null;
  var win = Array.isArray(sum.window_s) ? sum.window_s : null;
  var track = sum.scenario === "track";

  // ------------------------------------------------------------ page
  var app = document.getElementById("qw-app");
  var title = "quadwind: " + (sum.scenario || "run") + (sum.case ? ", aero case " + sum.case : "") +
              (sum.seed !== undefined ? ", seed " + sum.seed : "");
  document.title = title;
  app.appendChild(QW.el("h1", {text: title}));
  var facts = [];
  if (sum.quadwind_version) facts.push("quadwind " + sum.quadwind_version);
  if (win) facts.push("statistics window " + win[0] + "–" + win[1] + " s (shaded)");
  if (onset !== null) facts.push("wind onset " + onset + " s (dashed)");
  if (sum.diverged) facts.push("diverged at " + QW.fmt(sum.divergence && sum.divergence.time_s) + " s");
  facts.push(N + " of " + S.rows + " samples drawn (every " + S.stride + ")");
  app.appendChild(QW.el("p", {class: "qw-meta", text: facts.join(" · ")}));

  var replay = QW.el("section", {class: "qw-replay", "aria-label": "3D replay"});
  app.appendChild(replay);
  var canvas = QW.el("canvas", {id: "qw-canvas", tabindex: "0",
                                "aria-label": "the vehicle, its path and the wind; drag to turn, wheel to zoom"});
  var stage = QW.el("div", {class: "qw-stage"}, [canvas]);
  replay.appendChild(stage);
  var play = QW.el("button", {type: "button", id: "qw-play", text: "▶ play"});
  var speed = QW.el("select", {id: "qw-speed", "aria-label": "replay speed"});
  [0.1, 0.25, 0.5, 1, 2, 5, 10].forEach(function (s) {
    var o = QW.el("option", {value: String(s), text: s + "×"});
    if (s === 1) o.selected = true;
    speed.appendChild(o);
  });
  var tilt = QW.el("select", {id: "qw-tilt", "aria-label": "tilt drawn at"});
  [1, 3, 10].forEach(function (s) {
    tilt.appendChild(QW.el("option", {value: String(s), text: s === 1 ? "tilt as flown" : "tilt ×" + s}));
  });
  var follow = QW.el("input", {type: "checkbox", id: "qw-follow"});
  follow.checked = true;
  var windOn = QW.el("input", {type: "checkbox", id: "qw-wind"});
  windOn.checked = true;
  var slider = QW.el("input", {type: "range", id: "qw-time", min: String(t0), max: String(t1),
                               step: "any", value: String(t0), "aria-label": "time"});
  var tlabel = QW.el("output", {id: "qw-tlabel", for: "qw-time"});
  replay.appendChild(QW.el("div", {class: "qw-controls"}, [
    play, speed, tilt, QW.el("label", {}, [follow, " follow"]), QW.el("label", {}, [windOn, " wind"]),
    QW.el("button", {type: "button", id: "qw-reset", text: "reset view"}),
    QW.el("span", {class: "qw-slider"}, [slider]), tlabel]));
  var readout = QW.el("div", {class: "qw-readout", id: "qw-readout"});
  replay.appendChild(readout);
  replay.appendChild(QW.el("p", {class: "qw-help", text:
      "Drag to turn the view, wheel to zoom. Path flown: grey; command: dashed; " +
      "body axes: forward vermillion, right green, down blue; rotor discs darker the faster " +
      "they turn. Wind at the vehicle (air velocity, tip to tail): shear blue, gust orange, " +
      "turbulence purple; their sum black."}));
  var plots = QW.el("section", {class: "qw-plots", "aria-label": "time series"});
  app.appendChild(plots);

  // ------------------------------------------------------------ replay state
  var arm = veh.arm_m, rotors = veh.rotors;  // [x, y, spin], body FRD, m
  var X = need("x_m"), Y = need("y_m"), Z = need("z_m");
  var XC = need("x_cmd_m"), YC = need("y_cmd_m"), ZC = need("z_cmd_m");
  var RO = need("roll_deg"), PI_ = need("pitch_deg"), YA = need("yaw_deg");
  var W = rotors.map(function (rp, r) { return need("omega" + (r + 1) + "_radps"); });
  var parts = ["shear", "gust", "turb"].map(function (p) {
    return ["x", "y", "z"].map(function (ax) { return need(p + "_" + ax + "_mps"); });
  });
  var wmin = Infinity, wmax = -Infinity, vmax = 1e-6;
  for (var i = 0; i < N; i++) {
    for (var r = 0; r < W.length; r++) {
      wmin = Math.min(wmin, W[r][i]);
      wmax = Math.max(wmax, W[r][i]);
    }
    for (var k = 0; k < 3; k++) {
      var s = 0;
      for (var ax = 0; ax < 3; ax++) s += Math.abs(parts[k][ax][i]);
      vmax = Math.max(vmax, s);
    }
  }
  var wscale = 2.5 * arm / vmax;  // metres drawn per m/s: the largest arrow 2.5 arms long
  var view = {az: -2.3, el: 0.45, dist: 8 * arm};
  var now = 0;  // sample index

  function index(t) {
    var lo = 0, hi = N - 1;
    if (t <= T[0]) return 0;
    if (t >= T[hi]) return hi;
    while (hi - lo > 1) {
      var m = (lo + hi) >> 1;
      if (T[m] <= t) lo = m; else hi = m;
    }
    return t - T[lo] < T[hi] - t ? lo : hi;
  }

  // body to earth, Euler ZYX (docs/model.md)
  function rot(g, th, ps) {
    var cg = Math.cos(g), sg = Math.sin(g), ct = Math.cos(th), st = Math.sin(th);
    var cp = Math.cos(ps), sp = Math.sin(ps);
    return [[cp * ct, cp * st * sg - sp * cg, cp * st * cg + sp * sg],
            [sp * ct, sp * st * sg + cp * cg, sp * st * cg - cp * sg],
            [-st, ct * sg, ct * cg]];
  }
  function mul(R, v) {
    return [R[0][0] * v[0] + R[0][1] * v[1] + R[0][2] * v[2],
            R[1][0] * v[0] + R[1][1] * v[1] + R[1][2] * v[2],
            R[2][0] * v[0] + R[2][1] * v[1] + R[2][2] * v[2]];
  }

  // camera: orbit around the target, earth NED, up is -z
  function camera(target, w, h) {
    var ce = Math.cos(view.el);
    var f = [-ce * Math.cos(view.az), -ce * Math.sin(view.az), Math.sin(view.el)];
    var c = [target[0] - f[0] * view.dist, target[1] - f[1] * view.dist, target[2] - f[2] * view.dist];
    var r = [f[1] * -1 - f[2] * 0, f[2] * 0 - f[0] * -1, 0];  // f x (0, 0, -1)
    var rn = Math.hypot(r[0], r[1]) || 1;
    r = [r[0] / rn, r[1] / rn, 0];
    var u = [r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]];
    var foc = 0.9 * Math.max(w, h);
    return function (p) {
      var v = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
      var zc = v[0] * f[0] + v[1] * f[1] + v[2] * f[2];
      if (zc < 0.05 * view.dist) return null;
      return [w / 2 + foc * (v[0] * r[0] + v[1] * r[1] + v[2] * r[2]) / zc,
              h / 2 - foc * (v[0] * u[0] + v[1] * u[1] + v[2] * u[2]) / zc, zc];
    };
  }

  function line(ctx, P, pts, color, width, dash) {
    ctx.strokeStyle = color;
    ctx.lineWidth = width;
    ctx.setLineDash(dash || []);
    ctx.beginPath();
    var pen = false;
    pts.forEach(function (p) {
      var q = P(p);
      if (!q) { pen = false; return; }
      if (pen) ctx.lineTo(q[0], q[1]); else ctx.moveTo(q[0], q[1]);
      pen = true;
    });
    ctx.stroke();
    ctx.setLineDash([]);
  }

  function arrow(ctx, P, from, vec, color, width) {
    var to = [from[0] + vec[0], from[1] + vec[1], from[2] + vec[2]];
    var a0 = P(from), a1 = P(to);
    if (!a0 || !a1) return to;
    var dx = a1[0] - a0[0], dy = a1[1] - a0[1], L = Math.hypot(dx, dy);
    ctx.strokeStyle = ctx.fillStyle = color;
    ctx.lineWidth = width;
    ctx.beginPath();
    ctx.moveTo(a0[0], a0[1]);
    ctx.lineTo(a1[0], a1[1]);
    ctx.stroke();
    if (L > 4) {
      var hx = dx / L, hy = dy / L, hl = Math.min(10, 0.4 * L) + width;
      ctx.beginPath();
      ctx.moveTo(a1[0], a1[1]);
      ctx.lineTo(a1[0] - hl * hx - 0.5 * hl * hy, a1[1] - hl * hy + 0.5 * hl * hx);
      ctx.lineTo(a1[0] - hl * hx + 0.5 * hl * hy, a1[1] - hl * hy - 0.5 * hl * hx);
      ctx.fill();
    }
    return to;
  }

  var pathPts = [], cmdPts = [];
  for (i = 0; i < N; i++) {
    pathPts.push([X[i], Y[i], Z[i]]);
    cmdPts.push([XC[i], YC[i], ZC[i]]);
  }
  var box = null;  // the vehicle's drawn extent, CSS px in the canvas

  function draw() {
    var dpr = window.devicePixelRatio || 1;
    var w = canvas.clientWidth, h = canvas.clientHeight;
    if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
      canvas.width = Math.round(w * dpr);
      canvas.height = Math.round(h * dpr);
    }
    var ctx = canvas.getContext("2d");
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.fillStyle = "#fbfbfb";
    ctx.fillRect(0, 0, w, h);
    var i = now, pos = [X[i], Y[i], Z[i]];
    var target = follow.checked ? pos : centre;
    var P = camera(target, w, h);
    // a level grid just below the lowest point flown, under the target
    var sp = gridStep(), n = Math.ceil(1.5 * view.dist / sp);
    var gx = Math.round(target[0] / sp) * sp, gy = Math.round(target[1] / sp) * sp;
    for (var k = -n; k <= n; k++) {
      line(ctx, P, [[gx + k * sp, gy - n * sp, floor], [gx + k * sp, gy + n * sp, floor]], "#e2e2e2", 1);
      line(ctx, P, [[gx - n * sp, gy + k * sp, floor], [gx + n * sp, gy + k * sp, floor]], "#e2e2e2", 1);
    }
    line(ctx, P, [pos, [pos[0], pos[1], floor]], "#bbbbbb", 1, [3, 3]);  // drop line to the grid
    line(ctx, P, cmdPts, "#000000", 1.2, [6, 4]);
    line(ctx, P, pathPts, "#bbbbbb", 1.5);
    line(ctx, P, pathPts.slice(0, i + 1), "#555555", 1.5);
    box = drawVehicle(ctx, P, pos, i);
    if (windOn.checked) drawWind(ctx, P, pos, i);
    ctx.fillStyle = "#444444";
    ctx.font = "12px system-ui, sans-serif";
    ctx.fillText("t = " + T[i].toFixed(2) + " s", 8, 16);
    updateReadout(i);
  }

  // arms, rotor discs (far ones first) and body axes; returns the drawn extent
  function drawVehicle(ctx, P, pos, i) {
    var f = +tilt.value;
    var R = rot(RO[i] * D2R * f, PI_[i] * D2R * f, YA[i] * D2R);
    function at(b) {
      var e = mul(R, b);
      return [pos[0] + e[0], pos[1] + e[1], pos[2] + e[2]];
    }
    var prims = [];
    var xs = [], ys = [];
    function note(q) {
      if (q) { xs.push(q[0]); ys.push(q[1]); }
    }
    rotors.forEach(function (rp, r) {
      var c3 = at([rp[0], rp[1], 0]), disc = [];
      for (var a = 0; a <= 24; a++) {
        var th = a / 24 * 2 * Math.PI;
        disc.push(at([rp[0] + 0.45 * arm * Math.cos(th), rp[1] + 0.45 * arm * Math.sin(th), -0.03 * arm]));
      }
      var q = P(c3);
      prims.push({z: q ? q[2] : 0, draw: function () {
        line(ctx, P, [pos, c3], "#333333", 3);
        var s = (W[r][i] - wmin) / Math.max(1e-9, wmax - wmin);
        var pts = disc.map(P);
        if (pts.some(function (p) { return !p; })) return;
        ctx.beginPath();
        pts.forEach(function (p, n) { if (n) ctx.lineTo(p[0], p[1]); else ctx.moveTo(p[0], p[1]); note(p); });
        ctx.fillStyle = "rgba(40,40,40," + (0.15 + 0.5 * s).toFixed(3) + ")";
        ctx.fill();
        ctx.strokeStyle = r === 0 ? QW.C.y : "#222222";
        ctx.lineWidth = 1.2;
        ctx.stroke();
      }});
    });
    prims.sort(function (p, q) { return q.z - p.z; }).forEach(function (p) { p.draw(); });
    [[1, 0, 0, QW.C.y], [0, 1, 0, QW.C.z], [0, 0, 1, QW.C.x]].forEach(function (b) {
      var e = at([b[0] * 1.3 * arm, b[1] * 1.3 * arm, b[2] * 1.3 * arm]);
      arrow(ctx, P, pos, [e[0] - pos[0], e[1] - pos[1], e[2] - pos[2]], b[3], 2);
      note(P(e));
    });
    var pc = P(pos);
    note(pc);
    if (pc) {
      ctx.fillStyle = "#222222";
      ctx.beginPath();
      ctx.arc(pc[0], pc[1], 4, 0, 2 * Math.PI);
      ctx.fill();
    }
    return xs.length ? {left: Math.min.apply(null, xs), right: Math.max.apply(null, xs),
                        top: Math.min.apply(null, ys), bottom: Math.max.apply(null, ys)} : null;
  }

  // the wind at the vehicle, tip to tail
  function drawWind(ctx, P, pos, i) {
    var tip = pos, total = [0, 0, 0];
    [QW.C.x, QW.C.orange, QW.C.purple].forEach(function (c, k) {
      var v = [parts[k][0][i] * wscale, parts[k][1][i] * wscale, parts[k][2][i] * wscale];
      total = [total[0] + v[0], total[1] + v[1], total[2] + v[2]];
      tip = arrow(ctx, P, tip, v, c, 3);
    });
    arrow(ctx, P, pos, total, "#000000", 1.2);
  }

  function updateReadout(i) {
    function v3(name) {
      return ["x", "y", "z"].map(function (a) { return QW.fmt(col[name + "_" + a + "_mps"][i], 3); }).join(", ");
    }
    readout.innerHTML = "";
    [["shear", v3("shear"), QW.C.x], ["gust", v3("gust"), QW.C.orange],
     ["turbulence", v3("turb"), QW.C.purple], ["wind", v3("wind"), "#000"]].forEach(function (r) {
      readout.appendChild(QW.el("span", {}, [QW.el("i", {style: "background:" + r[2]}), r[0] + " (" + r[1] + ") m/s"]));
    });
    readout.appendChild(QW.el("span", {text: "grid " + QW.fmt(gridStep(), 2) + " m, " + QW.fmt(floorDepth, 3) +
                                            " m below the lowest point flown; wind: 1 m drawn = " +
                                            QW.fmt(1 / wscale, 2) + " m/s"}));
    readout.appendChild(QW.el("span", {text: "roll " + QW.fmt(RO[i], 3) + "°, pitch " + QW.fmt(PI_[i], 3) +
                                            "°, yaw " + QW.fmt(YA[i], 3) + "°"}));
  }

  var floorDepth = 3 * arm, floor = 0;
  function gridStep() { return view.dist < 3 ? 0.25 : view.dist < 15 ? 1 : 10; }
  var centre = [0, 0, 0];
  (function () {
    var lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    pathPts.concat(cmdPts).forEach(function (p) {
      for (var k = 0; k < 3; k++) { lo[k] = Math.min(lo[k], p[k]); hi[k] = Math.max(hi[k], p[k]); }
    });
    centre = [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2];
    floor = hi[2] + floorDepth;
    view.span = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 4 * arm);
  })();

  // ------------------------------------------------------------ time and controls
  var drawPending = false;
  function redraw() {
    if (drawPending) return;
    drawPending = true;
    requestAnimationFrame(function () { drawPending = false; draw(); });
  }
  function setTime(t, fromSlider) {
    now = index(t);
    if (!fromSlider) slider.value = String(T[now]);
    tlabel.textContent = T[now].toFixed(2) + " s";
    QW.charts.forEach(function (u) { if (u.qwMark) u.qwMark(); });
    redraw();
  }
  slider.addEventListener("input", function () { setTime(+slider.value, true); });
  var playing = false, last = 0;
  function tick(ts) {
    if (!playing) return;
    var dt = last ? (ts - last) / 1000 : 0;
    last = ts;
    var t = T[now] + dt * (+speed.value);
    if (t >= t1) { t = t1; stop(); }
    setTime(t);
    if (playing) requestAnimationFrame(tick);
  }
  function stop() { playing = false; play.textContent = "▶ play"; }
  play.addEventListener("click", function () {
    if (playing) return stop();
    if (now >= N - 1) setTime(t0);
    playing = true;
    last = 0;
    play.textContent = "❚❚ pause";
    requestAnimationFrame(tick);
  });
  follow.addEventListener("change", function () {
    view.dist = follow.checked ? 8 * arm : 1.8 * view.span;
    redraw();
  });
  tilt.addEventListener("change", redraw);
  windOn.addEventListener("change", redraw);
  document.getElementById("qw-reset").addEventListener("click", function () {
    view.az = -2.3; view.el = 0.45; view.dist = follow.checked ? 8 * arm : 1.8 * view.span;
    redraw();
  });
  var drag = null;
  canvas.addEventListener("pointerdown", function (e) {
    drag = {x: e.clientX, y: e.clientY, az: view.az, el: view.el};
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener("pointermove", function (e) {
    if (!drag) return;
    view.az = drag.az - (e.clientX - drag.x) * 0.01;
    view.el = Math.max(-1.5, Math.min(1.5, drag.el + (e.clientY - drag.y) * 0.01));
    redraw();
  });
  canvas.addEventListener("pointerup", function () { drag = null; });
  canvas.addEventListener("wheel", function (e) {
    e.preventDefault();
    view.dist *= e.deltaY < 0 ? 0.85 : 1 / 0.85;
    view.dist = Math.max(arm, Math.min(1e5, view.dist));
    redraw();
  }, {passive: false});
  canvas.addEventListener("keydown", function (e) {
    var step = {ArrowLeft: -1, ArrowRight: 1}[e.key];
    if (step) { e.preventDefault(); setTime(T[Math.max(0, Math.min(N - 1, now + step))]); }
    if (e.key === " ") { e.preventDefault(); play.click(); }
  });
  if (window.ResizeObserver) new ResizeObserver(function () { redraw(); QW.resizeAll(); }).observe(app);

  // ------------------------------------------------------------ time series
  function marksPlugin() {
    return {hooks: {
      drawClear: function (u) {
        var c = u.ctx, b = u.bbox;
        c.save();
        if (win) {
          var a0 = u.valToPos(win[0], "x", true), a1 = u.valToPos(win[1], "x", true);
          c.fillStyle = "rgba(0,0,0,0.06)";
          c.fillRect(Math.max(b.left, a0), b.top, Math.min(b.left + b.width, a1) - Math.max(b.left, a0), b.height);
        }
        c.restore();
      },
      draw: function (u) {
        if (onset === null) return;
        var c = u.ctx, b = u.bbox, x = u.valToPos(onset, "x", true);
        if (x < b.left || x > b.left + b.width) return;
        c.save();
        c.strokeStyle = "#888";
        c.setLineDash([5, 4]);
        c.lineWidth = devicePixelRatio;
        c.beginPath();
        c.moveTo(x, b.top);
        c.lineTo(x, b.top + b.height);
        c.stroke();
        c.restore();
      },
      ready: function (u) {
        var mark = QW.el("div", {class: "qw-now"});
        u.over.appendChild(mark);
        u.qwMark = function () {
          var x = u.valToPos(T[now], "x");
          mark.style.display = x >= 0 && x <= u.over.clientWidth ? "" : "none";
          mark.style.left = x + "px";
        };
        u.qwMark();
        var down = null;
        u.over.addEventListener("mousedown", function (e) { down = e.clientX; });
        u.over.addEventListener("mouseup", function (e) {
          if (down !== null && Math.abs(e.clientX - down) < 3 && u.cursor.left >= 0)
            setTime(u.posToVal(u.cursor.left, "x"));
          down = null;
        });
      },
      setScale: function (u) { if (u.qwMark) u.qwMark(); },
      setSize: function (u) { if (u.qwMark) u.qwMark(); }
    }};
  }

  function series(label, color, unit, dash) {
    var s = {label: label, stroke: color, width: 1.3, points: {show: false},
             value: function (u, v) { return v === null ? "–" : QW.fmt(v, 4) + " " + unit; }};
    if (dash) s.dash = dash;
    return s;
  }
  function tsChart(title, unit, specs) {
    var data = [T], ser = [{label: "t [s]", value: function (u, v) { return v === null ? "–" : v.toFixed(2) + " s"; }}];
    specs.forEach(function (sp) {
      data.push(sp.data);
      ser.push(series(sp.label, sp.color, unit, sp.dash));
    });
    return QW.chart(plots, title, {
      series: ser, plugins: [marksPlugin()],
      cursor: {sync: {key: "qw-run"}, drag: {x: true, y: false}},
      scales: {x: {time: false}},
      axes: [{label: "t [s]"}, {label: unit, size: 60}]
    }, data);
  }
  function diff(a, b) { return a.map(function (v, i) { return v - b[i]; }); }
  var xyz = [["x", QW.C.x], ["y", QW.C.y], ["z", QW.C.z]];
  if (track)
    tsChart("Position and command (earth NED)", "m", xyz.map(function (p) {
      return {label: p[0], color: p[1], data: need(p[0] + "_m")};
    }).concat(xyz.map(function (p) {
      return {label: p[0] + " command", color: p[1], data: need(p[0] + "_cmd_m"), dash: [5, 4]};
    })));
  else
    tsChart("Deviation from the set point (earth NED)", "m", xyz.map(function (p) {
      return {label: p[0] + " − " + p[0] + "c", color: p[1], data: diff(need(p[0] + "_m"), need(p[0] + "_cmd_m"))};
    }));
  var att = [["roll", QW.C.x], ["pitch", QW.C.y], ["yaw", QW.C.z]];
  tsChart("Attitude and its command", "°", att.map(function (p) {
    return {label: p[0], color: p[1], data: need(p[0] + "_deg")};
  }).concat(att.map(function (p) {
    return {label: p[0] + " command", color: p[1], data: need(p[0] + "_cmd_deg"), dash: [4, 3]};
  })));
  [["x", "north"], ["y", "east"], ["z", "down"]].forEach(function (p) {
    tsChart("Wind " + p[0] + " (" + p[1] + ")", "m/s", [
      {label: "total", color: "#000000", data: need("wind_" + p[0] + "_mps")},
      {label: "shear", color: QW.C.x, data: need("shear_" + p[0] + "_mps")},
      {label: "gust", color: QW.C.orange, data: need("gust_" + p[0] + "_mps")},
      {label: "turbulence", color: QW.C.purple, data: need("turb_" + p[0] + "_mps")}]);
  });
  tsChart("Rotor speeds", "rad/s", W.map(function (w, k) {  // one line per rotor
    return {label: "ω" + (k + 1), color: QW.CYCLE[k % QW.CYCLE.length], data: w};
  }));
  plots.appendChild(QW.el("p", {class: "qw-help", text:
      "Plots: drag to zoom in on a span, wheel to zoom, shift + drag to pan, double-click to " +
      "zoom out; click a legend entry to hide or show it; click in a plot to move the replay " +
      "there. The cursor is shared by all plots; the solid red line is the replay's time."}));

  // the hook for tests and for pages that embed this one
  window.qwViewer = {
    setTime: function (t) { setTime(t); draw(); },
    time: function () { return T[now]; },
    vehicleBox: function () {
      if (!box) return null;
      var r = canvas.getBoundingClientRect();
      return {left: r.left + box.left, right: r.left + box.right, top: r.top + box.top, bottom: r.top + box.bottom};
    },
    charts: QW.charts
  };
  // a page embedding this one (an iframe) moves the replay with
  // frame.contentWindow.postMessage({qwTime: 12.5}, "*"); viewer.html#t=12.5 opens there
  window.addEventListener("message", function (e) {
    if (e.data && typeof e.data.qwTime === "number") setTime(e.data.qwTime);
  });
  var m = /(?:^#|&)t=([0-9.eE+-]+)/.exec(location.hash);
  setTime(m ? +m[1] : t0);
  draw();
})();
