#!/usr/bin/env python3
"""The viewer page in a real browser (Debian's headless Chromium, driven over the DevTools protocol
through a pipe: Python's standard library only, no network, no driver to download).

For each scenario: `contacto solve --view` writes the page; Chromium opens it from file:// and
 - no JavaScript error is thrown or logged (DevTools events, and the page's own error counter);
 - the page drew the robot: the pixels that change when the "robot" checkbox hides it are in the
   3D view, in its middle third, and form a figure taller than wide filling most of its height;
 - the slider moves the robot: screenshots at t = 0 and at the time the CoM is farthest from its
   start differ in the robot's region, and the plot's cursor moves right by the fraction of the
   plot that the time moved;
 - play runs at real speed: the page's time advances like the wall clock (ratio 0.8 .. 1.05).
Screenshots are kept in --keep DIR when given (to look at them).

usage: browser_test.py --contacto BIN --examples DIR [--chromium /usr/bin/chromium] [--keep DIR]
Exit code 0 when every check passes; the failures are printed.
"""
import argparse
import base64
import fcntl
import io
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np
from PIL import Image

WIDTH, HEIGHT = 1200, 1000
failures = []


def check(condition, message):
    print(("ok    " if condition else "FAIL  ") + message)
    if not condition:
        failures.append(message)


class Browser:
    """Chromium with --remote-debugging-pipe: JSON messages separated by NUL on fds 3 (in) and 4 (out)."""

    def __init__(self, chromium, profile):
        to_chrome_r, self.to_chrome = os.pipe()
        self.from_chrome, from_chrome_w = os.pipe()

        def child_fds():
            # Chromium reads fd 3 and writes fd 4. Through fds >= 10 first, so that neither
            # dup2 overwrites the other pipe end (Popen then keeps 3 and 4 open: pass_fds).
            high_in = fcntl.fcntl(to_chrome_r, fcntl.F_DUPFD, 10)
            high_out = fcntl.fcntl(from_chrome_w, fcntl.F_DUPFD, 10)
            os.dup2(high_in, 3)
            os.dup2(high_out, 4)

        flags = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 "--disable-extensions", "--hide-scrollbars", "--force-device-scale-factor=1",
                 "--user-data-dir=" + profile, "--remote-debugging-pipe", "about:blank"]
        self.proc = subprocess.Popen([chromium] + flags, pass_fds=(3, 4), preexec_fn=child_fds,
                                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(to_chrome_r)
        os.close(from_chrome_w)
        self.buffer = b""
        self.next_id = 0
        self.events = []
        self.session = None

    def send(self, method, params=None, session=True, timeout=60):
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params or {}}
        if session and self.session:
            message["sessionId"] = self.session
        os.write(self.to_chrome, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + timeout
        while True:
            reply = self.read(deadline)
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    raise RuntimeError(method + ": " + json.dumps(reply["error"]))
                return reply.get("result", {})
            self.events.append(reply)

    def read(self, deadline):
        while b"\0" not in self.buffer:
            if time.monotonic() > deadline:
                raise TimeoutError("no answer from Chromium")
            chunk = os.read(self.from_chrome, 1 << 20)
            if not chunk:
                raise RuntimeError("Chromium closed the pipe")
            self.buffer += chunk
        message, self.buffer = self.buffer.split(b"\0", 1)
        return json.loads(message)

    def wait_event(self, method, timeout=60):
        deadline = time.monotonic() + timeout
        for i, e in enumerate(self.events):
            if e.get("method") == method:
                return self.events.pop(i)
        while True:
            e = self.read(deadline)
            if e.get("method") == method:
                return e
            self.events.append(e)

    def open(self, url):
        target = self.send("Target.createTarget", {"url": "about:blank"}, session=False)["targetId"]
        self.session = self.send("Target.attachToTarget", {"targetId": target, "flatten": True}, session=False)["sessionId"]
        for domain in ("Page.enable", "Runtime.enable", "Log.enable"):
            self.send(domain)
        self.send("Emulation.setDeviceMetricsOverride",
                  {"width": WIDTH, "height": HEIGHT, "deviceScaleFactor": 1, "mobile": False})
        self.send("Page.navigate", {"url": url})
        self.wait_event("Page.loadEventFired")

    def evaluate(self, expression):
        r = self.send("Runtime.evaluate", {"expression": expression, "returnByValue": True, "awaitPromise": True})
        if "exceptionDetails" in r:
            raise RuntimeError("page: " + json.dumps(r["exceptionDetails"]))
        return r["result"].get("value")

    def screenshot(self):
        png = base64.b64decode(self.send("Page.captureScreenshot", {"format": "png"})["data"])
        return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)

    def errors(self):
        """JavaScript errors reported by DevTools so far."""
        found = []
        for e in self.events:
            m, p = e.get("method"), e.get("params", {})
            if m == "Runtime.exceptionThrown":
                found.append(p["exceptionDetails"].get("exception", {}).get("description") or p["exceptionDetails"].get("text"))
            elif m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                found.append("console." + p["type"] + ": " + " ".join(str(a.get("value", a.get("description"))) for a in p["args"]))
            elif m == "Log.entryAdded" and p["entry"].get("level") == "error" and p["entry"].get("source") == "javascript":
                found.append(p["entry"].get("text"))
        return found

    def close(self):
        try:
            self.send("Browser.close", session=False, timeout=10)
        except Exception:
            pass
        try:
            self.proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()


def set_time(browser, t):
    browser.evaluate("(() => { const s = document.getElementById('slider'); s.value = '%r';"
                     " s.dispatchEvent(new Event('input')); return document.body.dataset.time; })()" % t)


def set_robot_shown(browser, shown):
    browser.evaluate("(() => { const c = document.getElementById('show-robot'); if (c.checked !== %s) c.click(); })()"
                     % ("true" if shown else "false"))


def rect(browser, element_id):
    r = browser.evaluate("(() => { const r = document.getElementById('%s').getBoundingClientRect();"
                         " return [r.left, r.top, r.right, r.bottom]; })()" % element_id)
    return [int(round(x)) for x in r]


def changed(a, b, threshold=30):
    return np.abs(a - b).sum(axis=2) > threshold


def bounding_box(mask, min_count=4):
    """Box of the rows and columns holding at least min_count set pixels (stray anti-aliasing
    differences of single pixels do not stretch it)."""
    xs = np.nonzero(mask.sum(axis=0) >= min_count)[0]
    ys = np.nonzero(mask.sum(axis=1) >= min_count)[0]
    if len(xs) == 0 or len(ys) == 0:
        return None
    return xs.min(), ys.min(), xs.max(), ys.max()


def test_scenario(args, work, scenario, browser_profile):
    name = os.path.splitext(os.path.basename(scenario))[0]
    out = os.path.join(work, name)
    r = subprocess.run([args.contacto, "solve", scenario, "--out", out, "--view", "--quiet", "--no-figures"],
                       capture_output=True, text=True)
    check(r.returncode == 0, "%s: contacto solve --view exits 0 (%s)" % (name, r.stderr.strip()[-300:]))
    page = os.path.join(out, "view.html")
    if not os.path.isfile(page):
        check(False, "%s: view.html written" % name)
        return
    print("      %s: view.html %.0f kB" % (name, os.path.getsize(page) / 1024))
    browser = Browser(args.chromium, os.path.join(browser_profile, name))
    try:
        browser.open("file://" + page + "#t=0")
        check(browser.evaluate("document.body.dataset.ready") == "1", "%s: the page's script ran to its end" % name)
        duration = browser.evaluate("parseFloat(document.getElementById('slider').max)")
        scene = rect(browser, "scene")
        plot = rect(browser, "plot")
        x0, y0, x1, y1 = scene

        # The robot: what disappears when it is hidden.
        at_start = browser.screenshot()
        set_robot_shown(browser, False)
        hidden = browser.screenshot()
        set_robot_shown(browser, True)
        robot = changed(at_start, hidden)
        # Outside the 3D view only the checkbox itself may change.
        outside = robot.copy()
        outside[y0:y1, x0:x1] = False
        cx0, cy0, cx1, cy1 = rect(browser, "show-robot")
        outside[cy0 - 2:cy1 + 2, cx0 - 2:cx1 + 2] = False
        check(outside.sum() < 10, "%s: hiding the robot changes nothing outside the 3D view (%d px)" % (name, outside.sum()))
        robot[~np.pad(np.ones((y1 - y0, x1 - x0), bool), ((y0, robot.shape[0] - y1), (x0, robot.shape[1] - x1)))] = False
        box = bounding_box(robot)
        check(box is not None, "%s: hiding the robot changes the picture" % name)
        if box is None:
            return
        bx0, by0, bx1, by1 = box
        middle = x0 + (x1 - x0) / 3 <= 0.5 * (bx0 + bx1) <= x0 + 2 * (x1 - x0) / 3
        check(middle, "%s: the robot stands in the middle third of the 3D view %s (its pixels span %s)" % (name, scene, box))
        check(by1 - by0 > 0.5 * (y1 - y0), "%s: the robot fills more than half the view's height (%d of %d px)"
              % (name, by1 - by0, y1 - y0))
        check(by1 - by0 > 1.3 * (bx1 - bx0), "%s: a standing figure, taller than wide (%d x %d px)"
              % (name, bx1 - bx0, by1 - by0))
        check(robot.sum() > 0.08 * (bx1 - bx0) * (by1 - by0),
              "%s: the robot is a body, not a few lines (%d px in its box)" % (name, robot.sum()))

        # Two times: the robot moves, the plot cursor moves. The second time is the frame where the
        # CoM is farthest from where it starts (the end, for a motion that goes somewhere; mid-way
        # for a sway that comes back).
        frames = browser.evaluate("JSON.parse(document.getElementById('contacto-data').textContent).frames")
        com = np.array(frames["com"])
        t_far = frames["t"][int(np.argmax(np.linalg.norm(com - com[0], axis=1)))]
        set_time(browser, t_far)
        at_end = browser.screenshot()
        check(abs(float(browser.evaluate("document.body.dataset.time")) - t_far) < 1e-6,
              "%s: the slider sets the time to %.3f s" % (name, t_far))
        moved = changed(at_start, at_end)[by0:by1 + 1, bx0:bx1 + 1] & (robot[by0:by1 + 1, bx0:bx1 + 1])
        check(moved.sum() > 0.01 * robot.sum(), "%s: the robot moved between t = 0 and t = T (%d px changed)"
              % (name, moved.sum()))
        px0, py0, px1, py1 = plot
        cursor_color = np.array([0x1a, 0x56, 0xdb])

        def cursor_x(image):
            region = image[py0:py1, px0:px1]
            columns = (np.abs(region - cursor_color).sum(axis=2) < 40).sum(axis=0)
            return px0 + int(np.argmax(columns)) if columns.max() > 0.5 * (py1 - py0) else None

        c0, c1 = cursor_x(at_start), cursor_x(at_end)
        check(c0 is not None and c1 is not None, "%s: the plot shows a cursor (x = %s, %s)" % (name, c0, c1))
        if c0 is not None and c1 is not None:
            # The plot's axes span the canvas minus its margins (52 px left, 150 px right: viewer.js).
            expected = (px1 - px0) - 52 - 150
            expected *= t_far / duration
            check(abs((c1 - c0) - expected) <= 3, "%s: the cursor moves by the fraction of the plot the time moved (%d px, expected %.0f)"
                  % (name, c1 - c0, expected))

        # Play at real speed.
        set_time(browser, 0.0)
        ratio = browser.evaluate("""new Promise(done => {
            document.getElementById('play').click();
            const w0 = performance.now(), t0 = parseFloat(document.body.dataset.time);
            setTimeout(() => {
              const w1 = performance.now(), t1 = parseFloat(document.body.dataset.time);
              document.getElementById('play').click();
              done((t1 - t0) / ((w1 - w0) / 1000));
            }, 1000);
          })""")
        check(ratio is not None and 0.8 <= ratio <= 1.05, "%s: play runs at real speed (%.3f s of motion per s)" % (name, ratio or 0))

        errors = browser.errors()
        check(not errors, "%s: no JavaScript error (%s)" % (name, "; ".join(errors)[:500]))
        check(browser.evaluate("document.body.dataset.errors") == "0", "%s: the page's error counter is 0" % name)
        if args.keep:
            os.makedirs(args.keep, exist_ok=True)
            for label, image in (("t0", at_start), ("tT", at_end), ("hidden", hidden)):
                Image.fromarray(image.astype(np.uint8)).save(os.path.join(args.keep, "%s_%s.png" % (name, label)))
    finally:
        browser.close()


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--contacto", required=True)
    parser.add_argument("--examples", required=True)
    parser.add_argument("--chromium", default=shutil.which("chromium") or "/usr/bin/chromium")
    parser.add_argument("--keep", help="folder to keep the screenshots in")
    parser.add_argument("scenarios", nargs="*", default=["hrp2_double_support", "hrp2_single_support"])
    args = parser.parse_args()
    if not os.path.isfile(args.chromium):
        print("FAIL  Chromium not found at %s (scripts/install-deps.sh installs it when CONTACTO_TEST_VIEWER is on)"
              % args.chromium)
        return 1
    work = tempfile.mkdtemp(prefix="contacto_viewer_browser_")
    try:
        for s in args.scenarios:
            test_scenario(args, work, os.path.join(args.examples, s + ".yaml"), work)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print("%d check(s) failed" % len(failures) if failures else "all checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
