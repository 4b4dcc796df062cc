#!/usr/bin/python3
"""`servopneu report` end to end on a temporary folder of two small scenarios and a claims
file: the page is self-contained and holds every experiment, the claims and the sweep;
the CSVs lie beside it; bad input writes nothing.

usage: report_test.py SERVOPNEU_BINARY SOURCE_DIR
"""
import csv
import json
import os
import re
import subprocess
import sys
import tempfile
import unittest
import urllib.parse
import xml.etree.ElementTree as ET

BINARY = sys.argv[1]
SOURCE = os.path.abspath(sys.argv[2])
QUICK = os.path.join(SOURCE, "scenarios", "robustness", "quick.toml")

SCENARIO = """[axis]
preset = "dsnu25"
[controller]
law = "{law}"
[demand]
from_mm = 80
to_mm = 100
at_s = 0.05
[run]
duration_s = 0.6
"""

CLAIMS = """experiments = ["smc", "linear/pid", "not_written_yet"]
[captions]
smc = "The sliding mode law & its caption."
[[claim]]
id = "accuracy"
text = "within one count"
subject = ["smc", "linear/pid"]
metric = "final_error_counts"
rule = "abs_at_most"
limit = 1
[[claim]]
id = "needs_a_missing_file"
text = "judged on a scenario that is not there"
subject = "not_written_yet"
metric = "settled"
rule = "is_true"
"""


def run(*args):
    return subprocess.run([BINARY, *args], capture_output=True, text=True, timeout=240)


class ReportCommand(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.scenarios = os.path.join(self.tmp.name, "scenarios")
        os.makedirs(os.path.join(self.scenarios, "linear"))
        self.write("smc.toml", SCENARIO.format(law="smc_fig17_18"))
        self.write("linear/pid.toml", SCENARIO.format(law="pid"))
        self.write("claims.toml", CLAIMS)
        self.out = os.path.join(self.tmp.name, "report")

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, name, text):
        with open(os.path.join(self.scenarios, name), "w") as f:
            f.write(text)

    def test_page_is_self_contained_and_holds_everything(self):
        r = run("report", self.scenarios, "--out", self.out, "--jobs", "2", "--sweep", QUICK)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertRegex(r.stdout, r"2 experiments in [0-9.]+ s on 2 threads: [0-9.]+ experiments/s")
        self.assertRegex(r.stdout, r"8 sweep runs in [0-9.]+ s: [0-9.]+ runs/s")
        with open(os.path.join(self.out, "index.html")) as f:
            page = f.read()
        # Opens from disk: nothing fetched, one inline script (PNG downloads).
        self.assertIsNone(re.search(r"https?://", page))
        self.assertEqual(page.count("<script"), 1)
        self.assertIn("<script>", page)
        self.assertNotIn("<link", page)
        self.assertIsNone(re.search(r"\bsrc=", page))
        for name in ("smc", "linear/pid"):
            self.assertIn(">%s</h3>" % name, page)
            self.assertIn('href="runs/%s/trace.csv"' % name, page)
            with open(os.path.join(self.out, "runs", name, "trace.csv")) as f:
                header = next(csv.reader(f))
            for column in ("t_s", "x_m", "y_d_m", "u", "e_m", "e_dot_m_s", "pa_pa", "pb_pa"):
                self.assertIn(column, header)
            self.assertTrue(os.path.exists(os.path.join(self.out, "runs", name, "summary.json")))
        # The claims table: a verdict per claim, and the missing file said plainly.
        self.assertIn("<b>accuracy</b>", page)
        self.assertRegex(page, r'class="(reproduces|partly-reproduces|does-not-reproduce)">'
                               r'(reproduces|partly reproduces|does not reproduce)')
        self.assertIn("<b>needs_a_missing_file</b>", page)
        self.assertIn('class="not-judged">not judged<', page)
        self.assertIn("<code>not_written_yet.toml</code>", page)
        with open(os.path.join(self.out, "claims.json")) as f:
            claims = {c["id"]: c for c in json.load(f)}
        self.assertEqual(claims["needs_a_missing_file"]["verdict"], "not judged")
        self.assertIn(claims["accuracy"]["verdict"],
                      ("reproduces", "partly reproduces", "does not reproduce"))
        self.assertEqual(len(claims["accuracy"]["evidence"]), 2)
        # Judged per configuration: each subject with its own verdict.
        self.assertEqual([c["subject"] for c in claims["accuracy"]["subjects"]], ["smc", "linear/pid"])
        self.assertEqual(claims["accuracy"]["configurations"], 2)
        holding = sum(1 for c in claims["accuracy"]["subjects"] if c["holds"])
        self.assertEqual(claims["accuracy"]["configurations_holding"], holding)
        self.assertEqual(claims["accuracy"]["verdict"],
                         {0: "does not reproduce", 1: "partly reproduces", 2: "reproduces"}[holding])
        # The claims file's order (the thesis's), not the name order, with the caption.
        self.assertLess(page.index('<h3 id="exp-smc">'), page.index('<h3 id="exp-linear.pid">'))
        self.assertIn('<p class="caption">The sliding mode law &amp; its caption.</p>', page)
        # The final error in um beside the counts (10 um per count here).
        with open(os.path.join(self.out, "runs", "smc", "summary.json")) as f:
            smc_metrics = json.load(f)["metrics"]
        self.assertIn("<th>final error [um]</th><th>1 count [um]</th>", page)
        self.assertIn('<td class="num">%.1f</td><td class="num">10</td>'
                      % (smc_metrics["final_error_mm"] * 1e3), page)
        # Comparison table and CSV.
        with open(os.path.join(self.out, "comparison.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual([row["experiment"] for row in rows], ["linear/pid", "smc"])
        self.assertEqual(rows[0]["law"], "pid")
        for column in ("final_error_counts", "overshoot_mm", "settling_time_s",
                       "min_exhaust_pressure_bar", "pass"):
            self.assertIn(column, rows[0])
        self.check_values(rows, claims["accuracy"])
        # The robustness summary links its CSV, which lies beside the page.
        self.assertIn('href="sweeps/quick/runs.csv"', page)
        with open(os.path.join(self.out, "sweeps", "quick", "runs.csv")) as f:
            self.assertEqual(len(list(csv.DictReader(f))), 8)
        # Every figure is well-formed SVG: 7 for the sliding mode law (with s(t)), 6 for
        # PID, the 2 overlays of both laws on the move, 2 heat maps of the quick grid.
        svgs = re.findall(r"<svg.*?</svg>", page, re.S)
        self.assertEqual(len(svgs), 17)
        heat = [svg for svg in svgs if 'class="plot heat"' in svg]
        self.assertEqual(len(heat), 2)
        for svg in svgs:
            root = ET.fromstring(svg)
            if svg not in heat:
                self.assertTrue(root.findall("polyline"), "a plot without a line")
        self.assertIn("<title>Pass rate: step_mm x axis.payload_kg</title>", page)
        self.assertIn("settling_time_s over the settled runs (", page)
        # The sliding lines are drawn in the sliding mode law's phase plane, not in PID's.
        smc_block = page[page.index('<h3 id="exp-smc">'):page.index('<h3 id="exp-linear.pid">')]
        pid_block = page[page.index('<h3 id="exp-linear.pid">'):]
        self.assertIn("sliding lines s = 0 (lambda2 = ", smc_block)
        self.assertIn("<title>Sliding variable s(t)</title>", smc_block)
        self.assertNotIn("sliding line", pid_block)
        # Every figure downloads: its SVG link decodes to the same figure as a standalone file.
        links = re.findall(r'<a class="svg" download="([^"]+)\.svg" href="data:image/svg\+xml;'
                           r'charset=utf-8,([^"]*)">SVG</a> <a class="png" href="#" '
                           r'data-file="([^"]+)\.png">PNG</a>', page)
        self.assertEqual(len(links), len(svgs))
        for (svg_name, data, png_name), svg in zip(links, svgs):
            self.assertEqual(svg_name, png_name)
            standalone = urllib.parse.unquote(data)
            root = ET.fromstring(standalone)
            self.assertEqual(root.tag, "{http://www.w3.org/2000/svg}svg")
            self.assertEqual(standalone.replace(' xmlns="http://www.w3.org/2000/svg"', "", 1).rstrip(), svg)
        for title in ("Time response", "Valve command", "Phase plane", "Phase plane near the target",
                      "Error near the target", "Chamber pressures"):
            self.assertIn("<title>%s</title>" % title, page)

    def check_values(self, rows, accuracy):
        """The comparison table and the claim carry the figures each run measured, judged
        as documented, and the figures are plausible for a 20 mm step in 0.55 s."""
        metrics = {}
        for name in ("smc", "linear/pid"):
            with open(os.path.join(self.out, "runs", name, "summary.json")) as f:
                metrics[name] = json.load(f)["metrics"]
        for row in rows:
            m = metrics[row["experiment"]]
            for key, value in m.items():
                if value is None:
                    self.assertEqual(row[key], "", key)
                elif isinstance(value, bool):
                    self.assertEqual(row[key], "true" if value else "false", key)
                else:
                    self.assertAlmostEqual(float(row[key]), value, places=9, msg=key)
            counts, overshoot = m["final_error_counts"], m["overshoot_mm"]
            self.assertEqual(row["pass"] == "true",
                             abs(counts) <= 1 and overshoot < 0.5 and m["settled"], row)
            self.assertEqual(m["settled"], m["settling_time_s"] is not None)
            # Plausible: 80 -> 100 mm on the dsnu25 at 6 bar.
            self.assertLess(abs(m["final_error_mm"]), 5.0, row)
            self.assertTrue(abs(counts * 0.01 - m["final_error_mm"]) < 0.015 + 1e-9, row)
            self.assertGreaterEqual(overshoot, 0.0)
            self.assertLess(overshoot, 5.0, row)
            self.assertGreater(m["rise_time_s"], 0.02, row)
            self.assertLess(m["rise_time_s"], 0.5, row)
            self.assertGreater(m["min_exhaust_pressure_bar"], 1.5, row)
            self.assertLess(m["min_exhaust_pressure_bar"], 7.1, row)
            self.assertGreater(m["air_consumption_nl"], 0.0, row)
            self.assertLess(m["air_consumption_nl"], 2.0, row)
            self.assertGreater(m["max_abs_u"], 0.0, row)
            self.assertLessEqual(m["max_abs_u"], 1.0, row)
        # The claim "|final_error_counts| <= 1" judged on those very figures.
        held = 0
        for subject in accuracy["subjects"]:
            counts = metrics[subject["subject"]]["final_error_counts"]
            self.assertIn("final_error_counts = %g" % counts, subject["evidence"])
            self.assertEqual(subject["holds"], abs(counts) <= 1, subject)
            held += abs(counts) <= 1
        self.assertEqual(accuracy["configurations_holding"], held)

    def test_bad_scenario_in_the_folder_writes_nothing(self):
        self.write("broken.toml", "[axis]\npayload = 3\n")
        r = run("report", self.scenarios, "--out", self.out)
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn("broken.toml:2", r.stderr)
        self.assertFalse(os.path.exists(self.out))

    def test_bad_claims_or_grid_write_nothing(self):
        self.write("claims.toml", CLAIMS.replace('rule = "is_true"', 'rule = "mostly"'))
        r = run("report", self.scenarios, "--out", self.out)
        self.assertEqual(r.returncode, 2)
        self.assertIn("unknown rule 'mostly'", r.stderr)
        self.write("claims.toml", CLAIMS)
        r = run("report", self.scenarios, "--out", self.out, "--sweep", "/nonexistent.toml")
        self.assertEqual(r.returncode, 2)
        self.assertIn("cannot read the grid file", r.stderr)
        self.assertFalse(os.path.exists(self.out))


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
