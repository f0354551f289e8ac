#!/usr/bin/env python3
"""The study report and every plot type, checked in their structure (issue 21 items 1-3).

The studies are made by the real binary (report_fixture.py). Each SVG is parsed as XML and
checked: the frame and the axis labels with units are there, every marker and every label lies
inside the document (markers inside the frame), end labels do not cover markers, legend entries
show their line or marker, and the fixes of issue 21 hold (staircase Pareto front with its
reference point, root-locus arrows and a readable title, the disk plot's 270° label and colour
bar clear of the 90° label with white at zero, the fan plot's note on the axial mode). The HTML
report is checked for its sections and for being self-contained; the parallel coordinates for
telling feasible, infeasible and failed designs apart (and counting the cancelled and queued
ones); the HHC history and the carpet noise map for their plots' structure; `report --watch` for
rewriting until the queue is empty and then exiting.
"""

import math
import os
import pathlib
import re
import subprocess
import sys
import tempfile
import time
import unittest
import xml.etree.ElementTree as ET

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import report_fixture  # noqa: E402

SVG = "{http://www.w3.org/2000/svg}"
FILES = {}
TMP = None


def setUpModule():
    global TMP, FILES
    TMP = tempfile.TemporaryDirectory(prefix="report_test")
    FILES = report_fixture.build(pathlib.Path(TMP.name))


def tearDownModule():
    TMP.cleanup()


def text_width(text, size):
    return 0.58 * size * len(text)


def font_size(element, default=12.0):
    return float(element.get("font-size", default))


def text_box(t):
    """(x0, y0, x1, y1) of a <text> from its anchor and an estimated width."""
    x, y = float(t.get("x")), float(t.get("y"))
    size = font_size(t)
    w = text_width("".join(t.itertext()), size)
    anchor = t.get("text-anchor", "start")
    x0 = x - w if anchor == "end" else x - w / 2 if anchor == "middle" else x
    return x0, y - 0.8 * size, x0 + w, y + 0.2 * size


def classes(e):
    return (e.get("class") or "").split()


class PlotAssertions(unittest.TestCase):
    """The structure checks shared by the plot tests (no tests of its own)."""

    def load(self, key):
        path = FILES[key]
        self.assertTrue(path.exists(), path)
        return ET.parse(path).getroot()

    def check_line_plot(self, root, width=None, height=None):
        """A LinePlot (cli/svg_plot.cc) document or nested panel."""
        width = width or float(root.get("width"))
        height = height or float(root.get("height"))
        frame = [r for r in root.iter(SVG + "rect") if "frame" in classes(r)]
        self.assertEqual(len(frame), 1, "one frame")
        f = frame[0]
        fx, fy = float(f.get("x")), float(f.get("y"))
        fw, fh = float(f.get("width")), float(f.get("height"))
        labels = {c: [t for t in root.iter(SVG + "text") if c in classes(t)]
                  for c in ("x-label", "y-label")}
        for c, found in labels.items():
            self.assertEqual(len(found), 1, c)
            self.assertRegex("".join(found[0].itertext()), r"\[.+\]", f"{c} has units")
        legend = [g for g in root.iter(SVG + "g") if "legend" in classes(g)]
        self.assertEqual(len(legend), 1)
        legend_circles = set(legend[0].iter(SVG + "circle"))
        markers = []
        for c in root.iter(SVG + "circle"):
            if c in legend_circles:
                continue
            x, y = float(c.get("cx")), float(c.get("cy"))
            self.assertTrue(fx - 0.1 <= x <= fx + fw + 0.1 and fy - 0.1 <= y <= fy + fh + 0.1,
                            f"marker ({x}, {y}) inside the frame")
            markers.append((x, y))
        for t in root.iter(SVG + "text"):
            if t.get("transform"):
                continue
            x0, y0, x1, y1 = text_box(t)
            self.assertTrue(x0 >= -1 and x1 <= width + 1 and y0 >= -1 and y1 <= height + 1,
                            f"text {''.join(t.itertext())!r} inside the document")
            if "end-label" in classes(t):
                self.assertTrue(fx <= x0 and x1 <= fx + fw, "end label inside the frame")
                for mx, my in markers:
                    self.assertFalse(x0 < mx < x1 and y0 < my < y1,
                                     f"end label {''.join(t.itertext())!r} covers a marker")
        # Every legend entry shows its line or its marker at the height of its text.
        entries = list(legend[0])
        names = [e for e in entries if e.tag == SVG + "text"]
        for name in names:
            y = float(name.get("y")) - 4
            shown = [e for e in entries if e.tag in (SVG + "line", SVG + "circle") and
                     abs(float(e.get("y1", e.get("cy", "nan"))) - y) < 0.5]
            self.assertTrue(shown, f"legend entry {name.text!r} shows a marker or line")
        return (fx, fy, fw, fh)


class PlotChecks(PlotAssertions):
    def test_pareto_front(self):
        root = self.load("pareto")
        fx, fy, fw, fh = self.check_line_plot(root)
        fronts = [p for p in root.iter(SVG + "polyline") if "front" in classes(p)]
        self.assertEqual(len(fronts), 1)
        pts = [tuple(map(float, p.split(","))) for p in fronts[0].get("points").split()]
        self.assertGreater(len(pts), 4)
        for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
            self.assertTrue(abs(x0 - x1) < 0.01 or abs(y0 - y1) < 0.01, "staircase steps")
            self.assertGreaterEqual(x1, x0 - 0.01)
            self.assertGreaterEqual(y1, y0 - 0.01, "objective 2 falls as objective 1 grows")
        for x, y in pts:
            self.assertTrue(fx <= x <= fx + fw and fy <= y <= fy + fh, "front inside the frame")
        self.assertEqual(len([c for c in root.iter(SVG + "circle")
                              if "reference" in classes(c)]), 1)
        note = [t for t in root.iter(SVG + "text") if "note" in classes(t)]
        self.assertIn("hypervolume", note[0].text)

    def test_convergence(self):
        for key in ("convergence", "convergence-ehvi"):
            root = self.load(key)
            panels = [p for p in root if p.tag == SVG + "svg" and "panel" in classes(p)]
            self.assertEqual(len(panels), 3, "best, w, largest criterion")
            for panel in panels:
                self.check_line_plot(panel, float(panel.get("width")), float(panel.get("height")))
            best = [p for p in panels[0].iter(SVG + "polyline") if "best" in classes(p)]
            self.assertTrue(best and len(best[0].get("points").split()) >= 3)
            y_label = [t for t in panels[0].iter(SVG + "text") if "y-label" in classes(t)][0]
            if key == "convergence-ehvi":
                self.assertIn("hypervolume [-]", y_label.text)
            else:
                self.assertIn("f [-]", y_label.text)

    def test_fan_plot(self):
        root = self.load("fan")
        self.check_line_plot(root)
        note = [t for t in root.iter(SVG + "text") if "note" in classes(t)]
        self.assertIn("axial mode a1", note[0].text)
        self.assertGreaterEqual(len([t for t in root.iter(SVG + "text")
                                     if "end-label" in classes(t)]), 3, "n/rev labels")

    def test_root_locus(self):
        root = self.load("root-locus")
        self.check_line_plot(root)
        title = [t for t in root.iter(SVG + "text") if "title" in classes(t)][0].text
        self.assertNotIn(":0.10:", title)
        self.assertIn("0.01 to 0.1", title)
        self.assertGreaterEqual(len([p for p in root.iter(SVG + "polygon")
                                     if "arrow" in classes(p)]), 5, "an arrow per mode")
        note = [t for t in root.iter(SVG + "text") if "note" in classes(t)][0].text
        self.assertIn("C_T/sigma grows", note)

    def test_histories(self):
        for key in ("hub_forces", "hub_moments", "tip_deflection"):
            root = self.load(key)
            self.check_line_plot(root)
            self.assertEqual(len([p for p in root.iter(SVG + "polyline")
                                  if "history" in classes(p)]), 3, key)

    def test_disk_plots(self):
        for key in ("disk_alpha", "disk_inflow"):
            root = self.load(key)
            width = float(root.get("width"))
            texts = {"".join(t.itertext()): t for t in root.iter(SVG + "text")}
            self.assertIn("270° retreating", texts)
            self.assertIn("90° advancing", texts)
            [units] = [t for t in root.iter(SVG + "text") if "units" in classes(t)]
            self.assertRegex("".join(units.itertext()), r"\[.+\]", "the colour bar's units")
            for t in root.iter(SVG + "text"):
                x0, _, x1, _ = text_box(t)
                self.assertTrue(x0 >= 0 and x1 <= width, f"{t.text!r} inside")
            advancing = text_box(texts["90° advancing"])
            bar = [r for r in root.iter(SVG + "rect") if "colour-bar" in classes(r)]
            self.assertEqual(len(bar), 100)
            self.assertGreater(min(float(r.get("x")) for r in bar), advancing[2] + 5,
                               "colour bar clear of the 90° label")
            # White is zero: the sector colours are white where the value is zero, and the bar's
            # ticks and colours put zero at white.
            ticks = [t for t in root.iter(SVG + "text") if "bar-tick" in classes(t)]
            values = [float(t.text) for t in ticks]
            lo, hi = min(values), max(values)
            self.assertLessEqual(lo, 0.0)
            self.assertGreaterEqual(hi, 0.0)
            y_top = min(float(r.get("y")) for r in bar)
            y_bottom = max(float(r.get("y")) + float(r.get("height")) for r in bar) - 0.5
            zero_y = y_top + (y_bottom - y_top) * hi / (hi - lo)
            nearest = min(bar, key=lambda r: abs(float(r.get("y")) + 2 - zero_y))
            rgb = [int(nearest.get("fill")[i:i + 2], 16) for i in (1, 3, 5)]
            self.assertTrue(all(c >= 235 for c in rgb), f"zero is white, got {rgb}")


def embedded_svgs(html, section):
    """The <svg> documents inside <section id="section"> of a report."""
    start = html.index(f'<section id="{section}"')
    end = html.index("</section>", start)
    return [ET.fromstring(m) for m in re.findall(r"<svg xmlns=.*?</svg>\n(?=</div>)",
                                                  html[start:end], re.S)]


class EmbeddedPlotChecks(PlotAssertions):
    def test_sobol_bars(self):
        [root] = embedded_svgs(FILES["report:hartmann6"].read_text(), "sensitivity")
        frame = [r for r in root.iter(SVG + "rect") if "frame" in classes(r)][0]
        fx, fw = float(frame.get("x")), float(frame.get("width"))
        bars = [r for r in root.iter(SVG + "rect") if "bar" in classes(r)]
        self.assertEqual(len(bars), 12, "S_i and T_i of six inputs")
        for r in bars:
            x, w = float(r.get("x")), float(r.get("width"))
            self.assertTrue(fx - 0.1 <= x and x + w <= fx + fw + 0.1, "bar inside the frame")
        intervals = [l for l in root.iter(SVG + "line") if "interval" in classes(l)]
        self.assertEqual(len(intervals), 12)
        for l in intervals:
            self.assertLessEqual(float(l.get("x1")), float(l.get("x2")) + 1e-9)
            self.assertTrue(fx - 0.1 <= float(l.get("x1")) and float(l.get("x2")) <= fx + fw + 0.1)
        self.assertEqual(len([l for l in root.iter(SVG + "line") if "threshold" in classes(l)]), 1)
        self.assertIn("[-]", [t for t in root.iter(SVG + "text") if "x-label" in classes(t)][0].text)

    def test_parallel_coordinates(self):
        html = FILES["report:zdt1-ego"].read_text()
        [root] = embedded_svgs(html, "designs")
        width, height = float(root.get("width")), float(root.get("height"))
        top, bottom = float(root.get("data-top")), float(root.get("data-bottom"))
        lines = [p for p in root.iter(SVG + "polyline") if "pc-line" in classes(p)]
        self.assertEqual(len(lines), 36, "one line per done design")
        axes = [l for l in root.iter(SVG + "line") if "pc-axis" in classes(l)]
        self.assertEqual(len(axes), 6, "x1..x4, f1, f2")
        labels = [t.text for t in root.iter(SVG + "text") if "pc-label" in classes(t)]
        self.assertEqual(labels, ["x1 [-]", "x2 [-]", "x3 [-]", "x4 [-]", "f1 [-]", "f2 [-]"])
        self.assertEqual(len([r for r in root.iter(SVG + "rect") if "pc-hit" in classes(r)]), 6)
        for line in lines:
            self.assertEqual(len(line.get("data-t").split(",")), 6)
            for point in line.get("points").split():
                x, y = map(float, point.split(","))
                self.assertTrue(0 <= x <= width and top - 0.1 <= y <= bottom + 0.1)
        self.assertTrue(all("feasible" in classes(l) for l in lines), "ZDT1 has no constraint")
        self.check_texts_inside(root)

    def check_texts_inside(self, root):
        """Every text that is not rotated lies inside the document."""
        width, height = float(root.get("width")), float(root.get("height"))
        for t in root.iter(SVG + "text"):
            if t.get("transform"):
                continue
            x0, y0, x1, y1 = text_box(t)
            self.assertTrue(x0 >= -1 and x1 <= width + 1 and y0 >= -1 and y1 <= height + 1,
                            f"text {''.join(t.itertext())!r} inside the document")

    def test_parallel_coordinates_tell_failed_infeasible_and_feasible_apart(self):
        # The outcomes study: a feasible, two infeasible and two failed evaluations drawn, one
        # cancelled and one queued counted (report_fixture.OUTCOME_COUNTS).
        [root] = embedded_svgs(FILES["report:outcomes"].read_text(), "designs")
        self.check_texts_inside(root)
        lines = [p for p in root.iter(SVG + "polyline") if "pc-line" in classes(p)]
        kinds = {k: [l for l in lines if k in classes(l)]
                 for k in ("feasible", "infeasible", "failed")}
        counts = report_fixture.OUTCOME_COUNTS
        for kind, found in kinds.items():
            self.assertEqual(len(found), counts[kind], kind)
        self.assertEqual(len(lines), sum(len(f) for f in kinds.values()), "one class per line")
        # Failed lines are drawn first and feasible ones last (coloured lines on top).
        order = [next(k for k in kinds if k in classes(l)) for l in lines]
        self.assertEqual(order, sorted(order, key=["failed", "infeasible", "feasible"].index))
        axes = [l for l in root.iter(SVG + "line") if "pc-axis" in classes(l)]
        self.assertEqual(len(axes), 4, "x1, x2, f, g")
        for line in kinds["failed"]:
            # Its variables are drawn, its missing outputs are not (NaN for the brushing).
            t = line.get("data-t").split(",")
            self.assertEqual(t[2:], ["NaN", "NaN"])
            self.assertTrue(all(v != "NaN" for v in t[:2]))
            self.assertEqual(len(line.get("points").split()), 2)
            self.assertIn("failed: x1 above 1.5", "".join(line.find(SVG + "title").itertext()))
        # Three looks, each shown in the legend with its line: stroke and dashes.
        style = lambda e: (e.get("stroke"), e.get("stroke-dasharray"))  # noqa: E731
        failed_style = {style(l) for l in kinds["failed"]}
        infeasible_style = {style(l) for l in kinds["infeasible"]}
        self.assertEqual(len(failed_style), 1)
        self.assertEqual(len(infeasible_style), 1)
        self.assertNotEqual(failed_style, infeasible_style)
        self.assertTrue(all(l.get("stroke-dasharray") is None for l in kinds["feasible"]))
        self.assertFalse({l.get("stroke") for l in kinds["feasible"]} & {
            s for s, _ in failed_style | infeasible_style})
        legend = [g for g in root.iter(SVG + "g") if "pc-legend" in classes(g)][0]
        for kind, expected in (("failed", failed_style), ("infeasible", infeasible_style)):
            [sample] = [l for l in legend if f"legend-{kind}" in classes(l)]
            self.assertEqual({style(sample)}, expected, kind)
            [name] = [t for t in legend if t.tag == SVG + "text" and t.text == kind]
            self.assertAlmostEqual(float(name.get("y")) - 4, float(sample.get("y1")), places=1)
        [note] = [t for t in root.iter(SVG + "text") if "pc-counts" in classes(t)]
        self.assertEqual(note.text, "5 designs: 1 feasible, 2 infeasible, 2 failed; not drawn: "
                                    "1 cancelled, 1 queued or running")
        # The progress section names the failure's reason and counts the cancelled one.
        html = FILES["report:outcomes"].read_text()
        progress = html[html.index('<section id="progress"'):html.index('<section id="best"')]
        self.assertIn("<td>2</td><td>x1 above 1.5</td>", progress)
        self.assertIn("<td>7</td><td>1</td><td>0</td><td>3</td><td>2</td><td>1</td>", progress)

    def test_hhc_history(self):
        html = FILES["report:fast-hhc"].read_text()
        section = html[html.index('<section id="hhc"'):]
        section = section[:section.index("</section>")]
        rows = re.findall(r"<tr><td>(\d+)</td><td>([^<]+)</td>", section)
        self.assertGreaterEqual(len(rows), 3, "the uncontrolled response and two updates")
        self.assertEqual([int(u) for u, _ in rows], list(range(len(rows))))
        self.assertEqual(float(rows[0][1]), 1.0, "J is 1 before control (Eq. 7.65 normalized)")
        self.assertLess(float(rows[-1][1]), 0.5, "vibration HHC lowers J")
        headers = re.findall(r"<th>([^<]+)</th>", section)
        self.assertEqual(headers[0], "update")
        for header in headers[1:]:
            self.assertRegex(header, r"\[.+\]$", "HHC table columns have units")
        self.assertIn("peak [deg]", headers)
        self.assertIn("j_p [W]", headers)
        plots = embedded_svgs(html, "hhc")
        titles = ["".join(t.itertext()) for p in plots for t in p.iter(SVG + "text")
                  if "title" in classes(t)]
        self.assertEqual(len(plots), 4, titles)
        for root, what in zip(plots, ("HHC convergence", "controlled components",
                                      "flap deflection", "4/rev hub loads")):
            with self.subTest(plot=what):
                self.assertTrue(any(what in t for t in titles))
                self.check_line_plot(root)
        self.assertEqual(html.count('<section id="hhc"'), 1)

    def test_carpet_noise_map_and_microphone(self):
        html = FILES["report:fast-rotor"].read_text()
        section = html[html.index('<section id="noise"'):]
        section = section[:section.index("</section>")]
        carpet = [ET.fromstring(m) for m in re.findall(r"<svg xmlns=.*?</svg>", section, re.S)
                  if 'class="cells"' in m]
        self.assertEqual(len(carpet), 1)
        root = carpet[0]
        self.check_texts_inside(root)
        for c in ("x-label", "y-label", "bar-label"):
            [label] = [t for t in root.iter(SVG + "text") if c in classes(t)]
            self.assertRegex("".join(label.itertext()), r"\[.+\]", f"{c} has units")
        frame = [r for r in root.iter(SVG + "rect") if r.get("fill") == "none"]
        fx, fy = float(frame[0].get("x")), float(frame[0].get("y"))
        fw, fh = float(frame[0].get("width")), float(frame[0].get("height"))
        # The skid microphone's pressure over one revolution: a line plot like the others.
        microphone = [ET.fromstring(m) for m in re.findall(r"<svg xmlns=.*?</svg>", section, re.S)
                      if "pressure at the skid microphone" in m]
        self.assertEqual(len(microphone), 1)
        self.check_line_plot(microphone[0])
        cells = list(next(g for g in root.iter(SVG + "g") if "cells" in classes(g)))
        self.assertGreater(len(cells), 16)
        for r in cells:
            x, y = float(r.get("x")), float(r.get("y"))
            self.assertTrue(fx - 0.6 <= x and x + float(r.get("width")) <= fx + fw + 0.6 and
                            fy - 0.6 <= y and y + float(r.get("height")) <= fy + fh + 0.6,
                            "cell inside the frame")


class ReportChecks(unittest.TestCase):
    def html(self, study):
        return FILES[f"report:{study}"].read_text()

    def test_sections_and_self_contained(self):
        for study in report_fixture.REPORTED_STUDIES:
            h = self.html(study)
            for section in ["summary", "progress", "best", "ego", "designs", "pareto", "fits",
                            "sensitivity", "rotor", "noise", "hhc"]:
                self.assertIn(f'<section id="{section}"', h, f"{study}: {section}")
            # Nothing fetched: no external URL but the SVG namespace, no src/href to a file.
            urls = set(re.findall(r"https?://[^\s\"'<>]+", h))
            self.assertLessEqual(urls, {"http://www.w3.org/2000/svg"}, study)
            self.assertNotRegex(h, r"<(script|img|link|iframe)[^>]*\s(src|href)=")
            ids = re.findall(r'\sid="([^"]+)"', h)
            self.assertEqual(len(ids), len(set(ids)), f"{study}: ids are unique")
            self.assertIn('<svg xmlns="http://www.w3.org/2000/svg" id="pc"', h)

    def section(self, study, name):
        html = self.html(study)
        part = html[html.index(f'<section id="{name}"'):]
        return part[:part.index("</section>")]

    def test_summary_best_designs_and_failures_of_the_outcomes_study(self):
        summary = self.section("outcomes", "summary")
        self.assertIn("<tr><td>evaluator identity</td><td><code>command:v2;", summary)
        self.assertIn('<tr><td>x1</td><td><span class="num">-2</span></td><td><span '
                      'class="num">2</span></td><td>m</td>', summary)
        self.assertIn("<tr><td>f</td><td>objective</td><td>m^2</td>", summary)
        self.assertIn("<tr><td>g</td><td>constraint</td><td>m</td>", summary)
        self.assertIn("<details><summary>study spec</summary><pre>", summary)
        self.assertIn('name = &quot;outcomes&quot;', summary)
        # Only the feasible design is among the best; the failed and infeasible are not.
        best = self.section("outcomes", "best")
        self.assertEqual(len(re.findall(r'<tr data-evaluation="(\d+)">', best)), 1)
        self.assertIn('<td><span class="num">-0.5</span></td><td><span class="num">-0.5</span>'
                      '</td><td><span class="num">0.5</span></td><td><span class="num">-1.5</span>',
                      best, "x1, x2, f, g of the feasible design")
        self.assertIn("<th>x1 [m]</th><th>x2 [m]</th><th>f [m^2]</th><th>g [m]</th>", best)
        progress = self.section("outcomes", "progress")
        self.assertIn("<tr><td>2</td><td>x1 above 1.5</td></tr>", progress)

    def test_ego_convergence_of_each_run(self):
        # branin-ego has two EGO runs: each run is a row of the runs table and a series (its
        # legend entry) in each of the three panels: best value, w, largest criterion.
        html = self.html("branin-ego")
        section = html[html.index('<section id="ego"'):]
        section = section[:section.index("</section>")]
        table = section[section.index('<table class="ego-runs">'):section.index("</table>")]
        self.assertEqual(re.findall(r"<tr><td>(\d+)</td>", table), ["0", "1"])
        [root] = embedded_svgs(html, "ego")
        panels = [p for p in root if p.tag == SVG + "svg" and "panel" in classes(p)]
        self.assertEqual(len(panels), 3)
        for panel, what in zip(panels, ("best", "w", "largest")):
            legend = [g for g in panel.iter(SVG + "g") if "legend" in classes(g)][0]
            names = [t.text for t in legend.iter(SVG + "text")]
            for run in ("0", "1"):
                self.assertTrue(any(n.startswith(f"run {run} {what}") for n in names),
                                f"{what}: run {run} in {names}")

    def test_study_specific_parts(self):
        branin = self.html("branin-ego")
        self.assertIn('class="convergence"', branin)
        self.assertIn("no Pareto front: the study has one objective", branin)
        self.assertIn("benchmark:branin", branin)  # evaluator identity
        zdt1 = self.html("zdt1-ego")
        self.assertIn('class="front"', zdt1)
        self.assertIn("reference point", zdt1)
        hartmann = self.html("hartmann6")
        self.assertIn('class="sobol"', hartmann)
        self.assertEqual(hartmann.count('class="bar first"'), 6)
        self.assertIn('<table class="fits">', hartmann)
        rotor = self.html("fast-rotor")
        self.assertIn("Fan plot of evaluation", rotor)
        self.assertIn("vibratory hub forces", rotor)
        self.assertIn("270° retreating", rotor)
        # The BVI condition's acoustics: the carpet map and the microphone record, in their own
        # section and not repeated under the best design's plots.
        noise = rotor[rotor.index('<section id="noise">'):rotor.index('<section id="hhc">')]
        self.assertIn('<g class="cells">', noise)
        self.assertIn("advancing side", noise)
        self.assertIn("pressure at the skid microphone", noise)
        self.assertEqual(rotor.count('<g class="cells">'), 1)
        # Units on the parallel-coordinates axes of the rotor's variables.
        self.assertRegex(rotor, r'class="pc-label"[^>]*>t1_068 \[m\]<')

    def test_watch_rewrites_until_the_queue_is_empty(self):
        d = pathlib.Path(TMP.name) / "watch"
        d.mkdir()
        report_fixture.rs(d, "study", "create", "--spec", report_fixture.BENCH / "branin.toml")
        report_fixture.rs(d, "sample", "branin", "--olh", "12")
        out = d / "branin.html"
        watcher = subprocess.Popen([report_fixture.BINARY, "--db", str(d / "t.db"), "report",
                                    "branin", "--html", str(out), "--watch", "0.2"],
                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 60
        while not out.exists() and time.monotonic() < deadline:
            time.sleep(0.05)
        self.assertIn("<td>12</td><td>12</td><td>0</td><td>0</td>", out.read_text(),
                      "first report: 12 queued")
        self.assertIsNone(watcher.poll(), "still watching while evaluations are queued")
        report_fixture.rs(d, "worker", "--until-idle")
        _, err = watcher.communicate(timeout=60)
        self.assertEqual(watcher.returncode, 0, err)
        self.assertIn("<td>12</td><td>0</td><td>0</td><td>12</td>", out.read_text(),
                      "last report: 12 done")
        self.assertGreaterEqual(err.count("written to"), 2)


if __name__ == "__main__":
    unittest.main()
