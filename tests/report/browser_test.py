#!/usr/bin/env python3
"""The study report and every plot in a real browser: headless Chromium (issue 21 item 4).

Each report and each SVG is loaded through Chromium's DevTools protocol (--remote-debugging-port,
python3-websocket): no console error or exception, a screenshot that is not blank. --dump-dom
shows the report's sections, plots and the selection count its script wrote. A brush dragged with
the mouse along an axis of the parallel-coordinates plot keeps exactly the lines through the
interval, and a double-click clears it. Fails, not skips, without Chromium or python3-websocket
(scripts/bootstrap.sh installs both).
"""

import base64
import json
import os
import pathlib
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import unittest
import urllib.request
import zlib

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import report_fixture  # noqa: E402

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
         "--disable-extensions", "--disable-background-networking", "--mute-audio"]
FILES = {}
TMP = None


def setUpModule():
    global TMP, FILES
    if CHROMIUM is None:
        raise AssertionError("Chromium is missing: install the Debian package chromium "
                             "(scripts/bootstrap.sh)")
    TMP = tempfile.TemporaryDirectory(prefix="browser_test")
    FILES = report_fixture.build(pathlib.Path(TMP.name))


def tearDownModule():
    if TMP is not None:
        TMP.cleanup()


def png_pixels(data):
    """(width, height, rows of bytes per pixel) of an 8-bit non-interlaced RGB(A) PNG."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and colour in (2, 6), (depth, colour)
            bpp = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * bpp
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return width, height, bpp, rows


class DevTools:
    """One headless Chromium and a websocket to its page."""

    def __init__(self, profile):
        import websocket  # python3-websocket; an ImportError fails the test
        self.process = subprocess.Popen(
            [CHROMIUM, *FLAGS, "--remote-debugging-port=0", f"--user-data-dir={profile}",
             "--window-size=1280,900", "about:blank"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        port_file = pathlib.Path(profile) / "DevToolsActivePort"
        deadline = time.monotonic() + 60
        while not port_file.exists() or not port_file.read_text().strip():
            if time.monotonic() > deadline or self.process.poll() is not None:
                raise AssertionError("Chromium did not start its DevTools endpoint")
            time.sleep(0.1)
        port = int(port_file.read_text().split()[0])
        targets = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list"))
        page = [t for t in targets if t["type"] == "page"][0]
        self.ws = websocket.create_connection(page["webSocketDebuggerUrl"], timeout=60,
                                              suppress_origin=True)
        self.next_id = 0
        self.events = []
        for domain in ("Page", "Runtime", "Log"):
            self.call(f"{domain}.enable")
        self.call("Emulation.setDeviceMetricsOverride",
                  width=1280, height=900, deviceScaleFactor=1, mobile=False)

    def call(self, method, **params):
        self.next_id += 1
        self.ws.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            message = json.loads(self.ws.recv())
            if message.get("id") == self.next_id:
                if "error" in message:
                    raise AssertionError(f"{method}: {message['error']}")
                return message.get("result", {})
            self.events.append(message)

    def wait_for(self, event, timeout=60):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            for i, e in enumerate(self.events):
                if e.get("method") == event:
                    del self.events[i]
                    return e
            self.events.append(json.loads(self.ws.recv()))
        raise AssertionError(f"no {event}")

    def evaluate(self, expression):
        result = self.call("Runtime.evaluate", expression=expression, returnByValue=True)
        if "exceptionDetails" in result:
            raise AssertionError(f"{expression}: {result['exceptionDetails']}")
        return result["result"].get("value")

    def load(self, path):
        self.events.clear()
        self.call("Page.navigate", url=pathlib.Path(path).resolve().as_uri())
        self.wait_for("Page.loadEventFired")
        self.evaluate("new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")
        self.call("Runtime.evaluate", expression="1")  # drain pending events

    def errors(self):
        out = []
        for e in self.events:
            m, p = e.get("method"), e.get("params", {})
            if m == "Runtime.exceptionThrown":
                out.append(p["exceptionDetails"].get("text", "exception"))
            elif m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                out.append(" ".join(str(a.get("value", a.get("description"))) for a in p["args"]))
            elif m == "Log.entryAdded" and p["entry"]["level"] == "error":
                out.append(p["entry"]["text"])
        return out

    def mouse(self, kind, x, y, clicks=1):
        self.call("Input.dispatchMouseEvent", type=kind, x=x, y=y, button="left",
                  buttons=1 if kind != "mouseReleased" else 0, clickCount=clicks)

    def close(self):
        try:
            self.ws.close()
        finally:
            self.process.terminate()
            self.process.wait(timeout=30)


class BrowserTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.profile = tempfile.TemporaryDirectory(prefix="chromium_profile")
        cls.browser = DevTools(cls.profile.name)

    @classmethod
    def tearDownClass(cls):
        cls.browser.close()
        cls.profile.cleanup()

    def assert_not_blank(self, what):
        # A quarter-scale capture of the viewport: decoding it in Python stays quick.
        shot = self.browser.call("Page.captureScreenshot", format="png",
                                 clip={"x": 0, "y": 0, "width": 1280, "height": 900,
                                       "scale": 0.25})
        width, height, bpp, rows = png_pixels(base64.b64decode(shot["data"]))
        colours, inked, total = set(), 0, 0
        for row in rows:
            for i in range(0, width * bpp, bpp):
                px = row[i:i + 3]
                colours.add(px)
                total += 1
                inked += 1 if min(px) < 200 else 0
        self.assertGreater(len(colours), 8, f"{what}: screenshot has colours")
        self.assertGreater(inked / total, 0.005, f"{what}: screenshot is not blank")

    def test_every_plot_renders_without_errors(self):
        for key, path in FILES.items():
            with self.subTest(key):
                self.browser.load(path)
                self.assertEqual(self.browser.errors(), [], f"{key}: console errors")
                self.assert_not_blank(key)
                if key.startswith("report:"):
                    continue
                n = self.browser.evaluate("document.querySelectorAll('svg *').length")
                self.assertGreater(n, 20, f"{key}: the SVG has its elements")

    def test_dump_dom_shows_the_report_and_what_its_script_wrote(self):
        for key in ("report:zdt1-ego", "report:fast-rotor"):
            dom = subprocess.run([CHROMIUM, *FLAGS, "--dump-dom", FILES[key].resolve().as_uri()],
                                 capture_output=True, text=True, timeout=120).stdout
            for section in ("summary", "progress", "best", "ego", "designs", "pareto", "fits",
                            "sensitivity", "rotor"):
                self.assertIn(f'<section id="{section}"', dom, f"{key}: {section}")
            self.assertIn('id="pc"', dom)
            self.assertRegex(dom, r'<p id="pc-count">(\d+) of \1 designs selected</p>',
                             f"{key}: the brushing script ran")
            if key == "report:zdt1-ego":
                self.assertIn('class="front"', dom)
            else:
                self.assertIn("Fan plot of evaluation", dom)

    def test_brushing_an_axis_changes_the_selection(self):
        b = self.browser
        b.load(FILES["report:zdt1-ego"])
        total = b.evaluate("document.querySelectorAll('.pc-line').length")
        self.assertGreater(total, 20)
        b.evaluate("document.getElementById('pc').scrollIntoView({block: 'center'})")
        box = b.evaluate("(() => { const r = document.querySelector('.pc-hit[data-axis=\"0\"]')"
                         ".getBoundingClientRect(); return [r.left, r.top, r.width, r.height]; })()")
        x = box[0] + box[2] / 2
        # Drag from the top of axis x1 to its middle: keep x1 in the upper half of its range.
        b.mouse("mousePressed", x, box[1] + 1)
        b.mouse("mouseMoved", x, box[1] + box[3] * 0.25)
        b.mouse("mouseMoved", x, box[1] + box[3] * 0.5)
        b.mouse("mouseReleased", x, box[1] + box[3] * 0.5)
        kept = b.evaluate("Array.from(document.querySelectorAll('.pc-line:not(.filtered)'))"
                          ".map(l => +l.dataset.t.split(',')[0])")
        every = b.evaluate("Array.from(document.querySelectorAll('.pc-line'))"
                           ".map(l => +l.dataset.t.split(',')[0])")
        self.assertGreater(len(kept), 0)
        self.assertLess(len(kept), total, "the brush filtered lines out")
        expected = [t for t in every if 0.5 - 0.02 <= t <= 1.0]
        self.assertTrue(all(t >= 0.5 - 0.02 for t in kept), kept)
        self.assertLessEqual(abs(len(kept) - len(expected)),
                             sum(1 for t in every if abs(t - 0.5) < 0.02))
        self.assertEqual(b.evaluate("document.getElementById('pc-count').textContent"),
                         f"{len(kept)} of {total} designs selected")
        self.assertEqual(b.evaluate("document.querySelectorAll('.pc-brush').length"), 1)
        dimmed = b.evaluate("document.querySelectorAll('tr.filtered').length")
        best_kept = b.evaluate(
            "Array.from(document.querySelectorAll('tr[data-evaluation]:not(.filtered)'))"
            ".every(r => !document.querySelector('.pc-line[data-id=\"' + r.dataset.evaluation +"
            " '\"]').classList.contains('filtered'))")
        self.assertTrue(best_kept, "best-design rows follow the selection")
        self.assertGreaterEqual(dimmed, 0)
        # A double-click on the axis clears its brush.
        b.mouse("mousePressed", x, box[1] + box[3] * 0.8, clicks=1)
        b.mouse("mouseReleased", x, box[1] + box[3] * 0.8, clicks=1)
        b.mouse("mousePressed", x, box[1] + box[3] * 0.8, clicks=2)
        b.mouse("mouseReleased", x, box[1] + box[3] * 0.8, clicks=2)
        self.assertEqual(b.evaluate("document.querySelectorAll('.pc-line.filtered').length"), 0)
        self.assertEqual(b.errors(), [])

    def test_brushing_keeps_failed_lines_on_their_variables_only(self):
        # The outcomes study: two failed lines (x1 near its upper bound, no f or g), two
        # infeasible and one feasible. A brush on x1's upper half keeps the failed lines; a brush
        # on the objective f then drops them, as they have no value there.
        b = self.browser
        b.load(FILES["report:outcomes"])
        b.evaluate("document.getElementById('pc').scrollIntoView({block: 'center'})")

        def drag(axis, start, end):
            box = b.evaluate("(() => { const r = document.querySelector('.pc-hit[data-axis=\"%d\"]')"
                             ".getBoundingClientRect(); return [r.left, r.top, r.width, r.height];"
                             " })()" % axis)
            x = box[0] + box[2] / 2
            b.mouse("mousePressed", x, box[1] + box[3] * start)
            b.mouse("mouseMoved", x, box[1] + box[3] * (start + end) / 2)
            b.mouse("mouseMoved", x, box[1] + box[3] * end)
            b.mouse("mouseReleased", x, box[1] + box[3] * end)

        def kept(kind):
            return b.evaluate(f"document.querySelectorAll('.pc-line.{kind}:not(.filtered)').length")

        self.assertEqual(b.evaluate("document.getElementById('pc-count').textContent"),
                         "5 of 5 designs selected")
        drag(0, 0.01, 0.5)  # x1 in the upper half of [-2, 2] m
        self.assertEqual(kept("failed"), 2, "failed designs pass through x1's upper half")
        self.assertEqual(kept("feasible"), 0, "the feasible design has x1 = -0.5 m")
        drag(2, 0.5, 1.2)  # f in the lower half of its range (the drag ends below the axis)
        self.assertEqual(kept("failed"), 0, "a failed design has no f")
        selected = b.evaluate("document.getElementById('pc-count').textContent")
        self.assertRegex(selected, r"^[0-2] of 5 designs selected$")
        self.assertEqual(b.errors(), [])


if __name__ == "__main__":
    unittest.main()
