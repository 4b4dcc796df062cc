#!/usr/bin/python3
"""`servopneu sweep` end to end: the quick robustness grid, its CSV and summary, the same
output whatever the number of threads, and bad grids refused with nothing written.

usage: sweep_test.py SERVOPNEU_BINARY SOURCE_DIR
"""
import csv
import json
import os
import subprocess
import sys
import tempfile
import unittest

BINARY = sys.argv[1]
SOURCE = os.path.abspath(sys.argv[2])
QUICK = os.path.join(SOURCE, "scenarios", "robustness", "quick.toml")
METRICS = ["final_error_mm", "final_error_counts", "overshoot_mm", "rise_time_s",
           "settling_time_s", "settled", "hold_peak_to_peak_mm", "valve_reversals_per_s",
           "min_exhaust_pressure_bar", "air_consumption_nl", "max_abs_u"]


def run(*args):
    return subprocess.run([BINARY, *args], capture_output=True, text=True, timeout=240)


class SweepCommand(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.out = os.path.join(self.tmp.name, "out")

    def tearDown(self):
        self.tmp.cleanup()

    def read_rows(self, out):
        with open(os.path.join(out, "runs.csv")) as f:
            return list(csv.DictReader(f))

    def test_quick_grid_writes_one_row_per_point_and_a_summary(self):
        r = run("sweep", QUICK, "--out", self.out, "--jobs", "2")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("runs/s", r.stdout)
        self.assertIn("runs done", r.stderr)  # not a terminal: plain progress lines
        self.assertNotIn("\r", r.stderr)
        rows = self.read_rows(self.out)
        self.assertEqual(len(rows), 8)
        expected = ["index", "step_mm", "axis.payload_kg", "axis.inclination_deg",
                    "run.duration_s", "demand.to_mm", *METRICS, "pass", "failure"]
        self.assertEqual(list(rows[0].keys()), expected)
        self.assertEqual([int(row["index"]) for row in rows], list(range(8)))
        # Row-major in file order: the first key varies slowest.
        self.assertEqual([row["step_mm"] for row in rows], ["1.0"] * 4 + ["20.0"] * 4)
        self.assertEqual([row["axis.inclination_deg"] for row in rows[:2]], ["0.0", "90.0"])
        # The base starts at 50 mm: step_mm is the move from there.
        self.assertEqual({float(row["demand.to_mm"]) for row in rows}, {51.0, 70.0})
        for row in rows:
            self.assertIn(row["pass"], ("true", "false"))
            self.assertEqual(row["pass"] == "true", row["failure"] == "", row)
            float(row["final_error_mm"])
            self.assertEqual(
                row["pass"] == "true",
                abs(float(row["final_error_counts"])) <= 1 and float(row["overshoot_mm"]) < 0.5
                and row["settled"] == "true", row)

        with open(os.path.join(self.out, "summary.json")) as f:
            summary = json.load(f)
        passed = sum(row["pass"] == "true" for row in rows)
        self.assertEqual(summary["runs"], 8)
        self.assertEqual(summary["passed"], passed)
        self.assertAlmostEqual(summary["pass_rate"], passed / 8)
        self.assertIn("|final_error_counts| <= 1", summary["pass_criterion"])
        self.assertEqual(summary["law"], "smc_fig17_18")
        self.assertEqual(len(summary["failing"]), 8 - passed)
        for figure in ("abs_final_error_mm", "abs_final_error_counts", "overshoot_mm",
                       "settling_time_s"):
            self.assertEqual(set(summary["percentiles"][figure]), {"p50", "p90", "p95", "max",
                                                                   "samples"})
        errors = sorted(abs(float(row["final_error_mm"])) for row in rows)
        self.assertAlmostEqual(summary["percentiles"]["abs_final_error_mm"]["max"], errors[-1])
        self.assertAlmostEqual(summary["percentiles"]["abs_final_error_mm"]["p50"],
                               (errors[3] + errors[4]) / 2)

    def test_same_output_with_one_thread_or_several(self):
        self.assertEqual(run("sweep", QUICK, "--out", self.out, "--jobs", "3").returncode, 0)
        other = os.path.join(self.tmp.name, "one")
        self.assertEqual(run("sweep", QUICK, "--out", other, "--jobs", "1").returncode, 0)
        with open(os.path.join(self.out, "runs.csv")) as a, open(os.path.join(other, "runs.csv")) as b:
            self.assertEqual(a.read(), b.read())

    def grid(self, text):
        path = os.path.join(self.tmp.name, "grid.toml")
        with open(path, "w") as f:
            f.write('[sweep]\nbase = "%s"\n' % os.path.join(SOURCE, "scenarios", "robustness",
                                                            "base", "step.toml") + text)
        return path

    def assert_refused(self, result, *fragments):
        self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
        for fragment in fragments:
            self.assertIn(fragment, result.stderr)
        self.assertFalse(os.path.exists(self.out), "a bad grid must write nothing")

    def test_unknown_key_is_refused_naming_file_line_and_key(self):
        path = self.grid('[grid]\n"axis.payload_kg" = [0, 1]\n"axis.payloads" = [1]\n')
        self.assert_refused(run("sweep", path, "--out", self.out), path + ":5",
                            "unknown key 'axis.payloads'", "did you mean")

    def test_bad_value_is_refused_before_anything_runs(self):
        path = self.grid('[grid]\n"axis.payload_kg" = [0, 1, 500]\n')
        self.assert_refused(run("sweep", path, "--out", self.out), path + ":4",
                            "axis.payload_kg = 500", "out of range")
        path = self.grid('[grid]\n"demand.from_mm" = [150]\nstep_mm = [100]\n')
        self.assert_refused(run("sweep", path, "--out", self.out), "point 1 of 1",
                            "within the stroke")
        self.assert_refused(run("sweep", "/nonexistent/grid.toml", "--out", self.out),
                            "cannot read")

    def test_bad_grid_keeps_earlier_results(self):
        self.assertEqual(run("sweep", QUICK, "--out", self.out).returncode, 0)
        before = sorted(os.listdir(self.out))
        with open(os.path.join(self.out, "runs.csv")) as f:
            csv_before = f.read()
        r = run("sweep", self.grid('[grid]\n"sensor.kind" = ["laser"]\n'), "--out", self.out)
        self.assertEqual(r.returncode, 2)
        self.assertEqual(sorted(os.listdir(self.out)), before)
        with open(os.path.join(self.out, "runs.csv")) as f:
            self.assertEqual(f.read(), csv_before)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
