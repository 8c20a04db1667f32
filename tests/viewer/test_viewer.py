#!/usr/bin/env python3
"""The viewer pages in a real browser (headless Chromium over the DevTools
protocol on a pipe): the paper study's report and run pages, and a small
campaign's page, at 320 px and 1920 px wide.

usage: test_viewer.py QUADWIND SOURCE_DIR WORK_DIR
Exit 0 pass, 1 fail, 77 skipped (no browser). Screenshots stay in WORK_DIR.
"""
import base64
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib

SKIP = 77
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        failures.append(what)
    return cond


# ---------------------------------------------------------------- PNG

def png_pixels(data):
    """(width, height, rows of RGB tuples) of an 8-bit RGB or RGBA PNG"""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, w = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and ctype in (2, 6) and interlace == 0, "unsupported PNG"
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw, stride, prev, rows = zlib.decompress(idat), w * bpp, bytearray(w * bpp), []
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x * bpp:x * bpp + 3]) for x in range(w)])
        prev = line
    return w, h, rows


def count_unlike(rows, colour, tol=12):
    return sum(1 for r in rows for p in r if max(abs(p[k] - colour[k]) for k in range(3)) > tol)


def vehicle_mask(rows):
    """pixels of the vehicle's lines: near black (arms, disc outlines) or strongly
    coloured (body axes, rotor 1); not the grey disc fills, path, grid"""
    return {(x, y) for y, r in enumerate(rows) for x, p in enumerate(r)
            if max(p) < 70 or max(p) - min(p) > 90}


def count_changed(a, b, tol=24):
    return sum(1 for ra, rb in zip(a, b) for p, q in zip(ra, rb)
               if max(abs(p[k] - q[k]) for k in range(3)) > tol)


# ---------------------------------------------------------------- browser

class Browser:
    def __init__(self, exe, profile):
        to_chrome_r, self.to_chrome = os.pipe()
        self.from_chrome, from_chrome_w = os.pipe()

        def fds():  # the child reads commands on fd 3 and answers on fd 4
            a, b = os.dup(to_chrome_r), os.dup(from_chrome_w)
            os.dup2(a, 3)
            os.dup2(b, 4)
        args = [exe, "--headless", "--remote-debugging-pipe", "--no-sandbox", "--disable-gpu",
                "--no-first-run", "--no-default-browser-check", "--hide-scrollbars",
                "--mute-audio", "--disable-extensions", "--user-data-dir=" + profile, "about:blank"]
        self.proc = subprocess.Popen(args, preexec_fn=fds,
                                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                     close_fds=False)
        os.close(to_chrome_r)
        os.close(from_chrome_w)
        self.buf, self.next_id, self.events, self.session = b"", 0, [], None

    def _read(self, timeout):
        import select
        r, _, _ = select.select([self.from_chrome], [], [], timeout)
        if not r:
            raise TimeoutError("no answer from the browser")
        chunk = os.read(self.from_chrome, 1 << 20)
        if not chunk:
            raise EOFError("the browser closed the pipe")
        self.buf += chunk

    def send(self, method, params=None, session=True, timeout=60):
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params or {}}
        if session and self.session:
            msg["sessionId"] = self.session
        os.write(self.to_chrome, json.dumps(msg).encode() + b"\0")
        end = time.time() + timeout
        while True:
            while b"\0" in self.buf:
                raw, self.buf = self.buf.split(b"\0", 1)
                m = json.loads(raw)
                if m.get("id") == self.next_id:
                    if "error" in m:
                        raise RuntimeError(method + ": " + json.dumps(m["error"]))
                    return m.get("result", {})
                if "method" in m:
                    self.events.append(m)
            self._read(max(0.1, end - time.time()))

    def wait_event(self, name, timeout=60):
        end = time.time() + timeout
        while True:
            for i, e in enumerate(self.events):
                if e["method"] == name:
                    return self.events.pop(i)
            while b"\0" in self.buf:
                raw, self.buf = self.buf.split(b"\0", 1)
                m = json.loads(raw)
                if "method" in m:
                    self.events.append(m)
            if any(e["method"] == name for e in self.events):
                continue
            self._read(max(0.1, end - time.time()))

    def errors(self):
        """console errors and uncaught exceptions seen so far"""
        out = []
        for e in self.events:
            p = e.get("params", {})
            if e["method"] == "Runtime.exceptionThrown":
                d = p["exceptionDetails"]
                out.append("exception: " + d.get("exception", {}).get("description", d.get("text", "")))
            elif e["method"] == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                out.append("console.error: " + " ".join(str(a.get("value", a.get("description", "")))
                                                        for a in p.get("args", [])))
            elif e["method"] == "Log.entryAdded" and p["entry"]["level"] == "error":
                out.append("log: " + p["entry"]["text"] + " " + p["entry"].get("url", ""))
        return out

    def open(self, url, width, height):
        if not self.session:
            target = self.send("Target.createTarget", {"url": "about:blank"}, session=False)
            self.session = self.send("Target.attachToTarget",
                                     {"targetId": target["targetId"], "flatten": True},
                                     session=False)["sessionId"]
            for d in ("Runtime.enable", "Log.enable", "Page.enable"):
                self.send(d)
        self.send("Emulation.setDeviceMetricsOverride",
                  {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": width < 600})
        self.events = []
        self.send("Page.navigate", {"url": url})
        self.wait_event("Page.loadEventFired")
        self.js("new Promise(function (r) { requestAnimationFrame(function () { requestAnimationFrame(r); }); })")

    def js(self, expr):
        r = self.send("Runtime.evaluate", {"expression": expr, "returnByValue": True, "awaitPromise": True})
        if "exceptionDetails" in r:
            raise RuntimeError("page script: " + expr + ": " + json.dumps(r["exceptionDetails"]))
        return r["result"].get("value")

    def shot(self, rect, path, scale=1):
        clip = {"x": rect["left"], "y": rect["top"], "width": rect["right"] - rect["left"],
                "height": rect["bottom"] - rect["top"], "scale": scale}
        data = base64.b64decode(self.send("Page.captureScreenshot",
                                          {"format": "png", "clip": clip, "captureBeyondViewport": True})["data"])
        with open(path, "wb") as f:
            f.write(data)
        return png_pixels(data)[2]

    def mouse(self, kind, x, y, buttons=1, clicks=1):
        self.send("Input.dispatchMouseEvent", {"type": kind, "x": x, "y": y, "button": "left",
                                               "buttons": buttons, "clickCount": clicks})

    def drag(self, x0, y0, x1, y1):
        self.mouse("mouseMoved", x0, y0, 0)
        self.mouse("mousePressed", x0, y0)
        for k in range(1, 6):
            self.mouse("mouseMoved", x0 + (x1 - x0) * k / 5, y0 + (y1 - y0) * k / 5)
        self.mouse("mouseReleased", x1, y1, 0)

    def close(self):
        try:
            self.send("Browser.close", session=False, timeout=5)
        except Exception:
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()


RECT = ("(function (e) { var r = e.getBoundingClientRect(); return {left: r.left + scrollX, "
        "top: r.top + scrollY, right: r.right + scrollX, bottom: r.bottom + scrollY}; })")


def no_overflow(b, width, what):
    sw = b.js("document.documentElement.scrollWidth")
    check(sw <= width + 1, "%s: no sideways scrolling at %d px (page %d px wide)" % (what, width, sw))


def check_zoom(b, width, what, shots, chart=0):
    """drag across a chart: its x range shrinks and its drawing changes"""
    b.js("document.querySelectorAll('.qw-chart')[%d].scrollIntoView()" % chart)
    over = b.js(RECT + "(document.querySelectorAll('.qw-chart .u-over')[%d])" % chart)
    box = b.js(RECT + "(document.querySelectorAll('.qw-chart')[%d])" % chart)
    before = b.js("(function (u) { return [u.scales.x.min, u.scales.x.max]; })(qwViewer.charts[%d])" % chart)
    pix0 = b.shot(box, os.path.join(shots, "%s_%d_chart.png" % (what, width)))
    sy = b.js("scrollY")
    y = (over["top"] + over["bottom"]) / 2 - sy
    w = over["right"] - over["left"]
    b.drag(over["left"] + 0.3 * w, y, over["left"] + 0.6 * w, y)
    b.js("new Promise(function (r) { requestAnimationFrame(function () { requestAnimationFrame(r); }); })")
    after = b.js("(function (u) { return [u.scales.x.min, u.scales.x.max]; })(qwViewer.charts[%d])" % chart)
    pix1 = b.shot(box, os.path.join(shots, "%s_%d_chart_zoomed.png" % (what, width)))
    check(after[1] - after[0] < 0.6 * (before[1] - before[0]) and after[0] > before[0],
          "%s at %d px: a drag zooms the plot (x %s -> %s)" % (what, width, before, after))
    check(count_changed(pix0, pix1) > 100, "%s at %d px: the zoomed plot is drawn anew" % (what, width))


def check_run_page(b, url, width, what, shots):
    b.open(url, width, 900 if width > 600 else 640)
    check(not b.errors(), "%s at %d px: no console errors %s" % (what, width, b.errors()))
    no_overflow(b, width, what)
    canvas = b.js(RECT + "(document.getElementById('qw-canvas'))")
    pix = b.shot(canvas, os.path.join(shots, "%s_%d_replay.png" % (what, width)), scale=0.5)
    check(count_unlike(pix, (0xfb, 0xfb, 0xfb)) > 150, "%s at %d px: the 3D canvas shows something" % (what, width))
    # the slider, clicked as a person would, at two times; wind arrows off so
    # only the vehicle itself is compared, in the box that holds both drawings
    b.js("document.getElementById('qw-wind').click()")
    slider = b.js(RECT + "(document.getElementById('qw-time'))")
    sy, sx = b.js("scrollY"), b.js("scrollX")

    def click_slider(frac):
        x = slider["left"] - sx + 8 + frac * (slider["right"] - slider["left"] - 16)
        y = (slider["top"] + slider["bottom"]) / 2 - sy
        b.mouse("mousePressed", x, y)
        b.mouse("mouseReleased", x, y, 0)
        b.js("new Promise(function (r) { requestAnimationFrame(function () { requestAnimationFrame(r); }); })")
        return b.js("qwViewer.time()"), b.js("qwViewer.vehicleBox()")
    (ta, box_a), (tb, box_b) = click_slider(0.08), click_slider(0.6)
    check(tb > ta + 5, "%s at %d px: the slider moves the replay (t = %s, %s)" % (what, width, ta, tb))
    if not (box_a and box_b):
        check(False, "%s at %d px: the vehicle is on the canvas" % (what, width))
        return
    union = {"left": min(box_a["left"], box_b["left"]) + sx - 3, "right": max(box_a["right"], box_b["right"]) + sx + 3,
             "top": min(box_a["top"], box_b["top"]) + sy - 3, "bottom": max(box_a["bottom"], box_b["bottom"]) + sy + 3}
    crops = []
    for k, frac in enumerate((0.08, 0.6)):
        click_slider(frac)
        crops.append(b.shot(union, os.path.join(shots, "%s_%d_vehicle_%d.png" % (what, width, k + 1))))
    # with the camera on the vehicle, only its attitude moves these lines
    # (measured: with the attitude ignored 19 to 281 pixels differ, as flown 650 to
    # 6828, at 320 and 1920 px; the bar is 1.5 % of the box)
    n = len(vehicle_mask(crops[0]) ^ vehicle_mask(crops[1]))
    need = max(40, int(0.015 * len(crops[0]) * len(crops[0][0])))
    check(n > need, "%s at %d px: the vehicle is drawn at another attitude (%d pixels differ, need %d)"
          % (what, width, n, need))
    check_zoom(b, width, what, shots)
    check(not b.errors(), "%s at %d px: no console errors after use %s" % (what, width, b.errors()))


def check_rotor_plot(b, url, width, rotors):
    """the rotor speed plot: one series per rotor of the vehicle, each drawn"""
    b.open(url, width, 900)
    got = b.js("(function () { var u = qwViewer.charts.filter(function (c) { return "
               "c.qwBox.querySelector('figcaption').textContent === 'Rotor speeds'; })[0]; "
               "return u ? u.series.slice(1).map(function (s) { return [s.label, "
               "u.data[u.series.indexOf(s)].filter(isFinite).length]; }) : null; })()")
    labels = [s[0] for s in got or []]
    check(labels == ["ω%d" % (r + 1) for r in range(rotors)] and all(s[1] > 10 for s in got),
          "%s at %d px: the rotor speed plot has one drawn series per rotor, %d (%s)"
          % (url.split("/")[-2], width, rotors, got))


def run(cmd, **kw):
    print("$ " + " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, **kw)


def main():
    quadwind, src, work = sys.argv[1:4]
    exe = os.environ.get("QW_CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser") \
        or shutil.which("google-chrome")
    if not exe:
        print("SKIP: no Chromium on the PATH (apt-get install chromium, or scripts/install-deps.sh)")
        return SKIP
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    study, camp, shots = (os.path.join(work, d) for d in ("study", "campaign", "shots"))
    os.makedirs(shots)
    run([quadwind, "paper", "--out", study, "--no-plots"])
    run([quadwind, "sweep", os.path.join(src, "scenarios/campaigns/quick.cfg"), "--out", camp])
    run([quadwind, "plot", camp])
    hexa = os.path.join(work, "hexa")
    run([quadwind, "run", os.path.join(src, "vehicles/hexacopter.cfg"), "--out", hexa,
         "--set", "scenario.duration=12", "--set", "scenario.stats_t0=2", "--set", "scenario.log_rate=50"])
    run([quadwind, "plot", hexa])
    for d in (study, camp):
        size = os.path.getsize(os.path.join(d, "report.html"))
        check(size < 5e6, "%s/report.html is %d bytes" % (os.path.basename(d), size))
    for run_dir in ("hover/both", "track/both"):
        size = os.path.getsize(os.path.join(study, run_dir, "viewer.html"))
        check(size < 5e6, "%s/viewer.html (a 60 s run) is %d bytes, under 5 MB" % (run_dir, size))
    profile = tempfile.mkdtemp(prefix="qw-chromium-")
    b = Browser(exe, profile)
    try:
        # the study table fits a 1400 px window (no sideways scrolling inside it either)
        b.open("file://" + os.path.join(study, "report.html"), 1400, 900)
        tw = b.js("(function (t) { return [t.scrollWidth, t.clientWidth]; })"
                  "(document.querySelector('table.study'))")
        check(tw[0] <= tw[1] + 1, "study table at 1400 px: %d px of table in %d px" % (tw[0], tw[1]))
        for width in (320, 1920):
            b.open("file://" + os.path.join(study, "report.html"), width, 900)
            check(not b.errors(), "study report at %d px: no console errors %s" % (width, b.errors()))
            frames = b.js("Array.prototype.map.call(document.querySelectorAll('iframe'), "
                          "function (f) { return f.getAttribute('src'); })")
            check(len(frames) == 8 and all(os.path.isfile(os.path.join(study, f)) for f in frames),
                  "study report at %d px: one replay per run, each page there (%s)" % (width, frames))
            no_overflow(b, width, "study report")
            check_run_page(b, "file://" + os.path.join(study, "hover/both/viewer.html"), width, "hover", shots)
            check_run_page(b, "file://" + os.path.join(study, "track/both/viewer.html"), width, "track", shots)
            b.open("file://" + os.path.join(study, "hover/both/viewer.html#t=30"), width, 900)
            check(abs(b.js("qwViewer.time()") - 30) < 0.05, "viewer.html#t=30 opens at t = 30 s")
            b.js("window.postMessage({qwTime: 12.5}, '*')")
            b.js("new Promise(function (r) { setTimeout(r, 50); })")
            check(abs(b.js("qwViewer.time()") - 12.5) < 0.05, "a posted message {qwTime: 12.5} moves the replay")
            check_rotor_plot(b, "file://" + os.path.join(study, "hover/both/viewer.html"), width, 4)
            check_rotor_plot(b, "file://" + os.path.join(hexa, "viewer.html"), width, 6)
            b.open("file://" + os.path.join(camp, "report.html"), width, 900)
            check(not b.errors(), "campaign at %d px: no console errors %s" % (width, b.errors()))
            no_overflow(b, width, "campaign")
            n = b.js("qwViewer.charts.length")
            man = json.load(open(os.path.join(camp, "campaign.json")))
            want = (1 + len(man["statistics"])) * len(man["sweep"])
            check(n == want, "campaign at %d px: %d plots, one per statistic and parameter (%d)" % (width, n, want))
            box = b.js(RECT + "(document.querySelectorAll('.qw-chart')[2])")
            pix = b.shot(box, os.path.join(shots, "campaign_%d_plot.png" % width))
            check(count_unlike(pix, (255, 255, 255)) > 500, "campaign at %d px: a plot is drawn" % width)
            check_zoom(b, width, "campaign", shots, chart=2)
    finally:
        b.close()
        shutil.rmtree(profile, ignore_errors=True)
    print("%d failed" % len(failures) if failures else "all passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
