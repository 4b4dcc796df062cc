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
           "settling_time_s", "settled", "profile_end_s", "settled_after_profile_s",
           "hold_start_s", "hold_peak_to_peak_mm", "valve_reversals_per_s", "min_exhaust_pressure_bar",
           "air_consumption_nl", "max_abs_u"]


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
                    "run.duration_s", "demand.to_mm", *METRICS, "pass", "failure", "feasible"]
        self.assertEqual(list(rows[0].keys()), expected)
        # sim/move_feasibility.hpp: the quick grid's moves are all within the supply.
        self.assertEqual({row["feasible"] for row in rows}, {"true"})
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

        self.check_figures(rows)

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

    def check_figures(self, rows):
        """The figures of each run agree with each other and with the failure text, and
        lie in plausible bands for these small steps on the dsnu25 (0.01 mm counts)."""
        count_mm = 0.01
        for row in rows:
            counts = float(row["final_error_counts"])
            error_mm = float(row["final_error_mm"])
            self.assertTrue(counts.is_integer(), row)
            # Counts come from the floor-quantized reading, the mm from the true position:
            # target - x_meas lies in [e, e + 1 count), so the two differ by < 1.5 counts.
            self.assertLess(abs(counts * count_mm - error_mm), 1.5 * count_mm + 1e-9, row)
            settled = row["settled"] == "true"
            self.assertEqual(settled, row["settling_time_s"] != "", row)
            if settled:
                self.assertGreater(float(row["settling_time_s"]), 0.0, row)
                self.assertLess(float(row["settling_time_s"]), 0.7, row)  # 0.8 s run, step at 0.1
            # The failure text names exactly the criteria the figures miss, with their values.
            failure = row["failure"]
            self.assertEqual("final error %.3g counts" % counts in failure, abs(counts) > 1, row)
            overshoot = float(row["overshoot_mm"])
            self.assertEqual("overshoot %.3g mm" % overshoot in failure, overshoot >= 0.5, row)
            self.assertEqual("not settled" in failure, not settled, row)
            # Plausible for a 1 or 20 mm step within 0.7 s.
            self.assertLess(abs(error_mm), 0.5, row)
            self.assertGreaterEqual(overshoot, 0.0, row)
            self.assertLess(overshoot, 2.0, row)
            rise_s = float(row["rise_time_s"])
            self.assertGreater(rise_s, 0.0, row)
            self.assertLess(rise_s, 0.5, row)
            self.assertGreaterEqual(float(row["hold_peak_to_peak_mm"]), 0.0, row)
            self.assertLess(float(row["hold_peak_to_peak_mm"]), 1.0, row)
            self.assertGreaterEqual(float(row["valve_reversals_per_s"]), 0.0, row)
            self.assertLess(float(row["valve_reversals_per_s"]), 500.0, row)
            self.assertGreater(float(row["min_exhaust_pressure_bar"]), 1.5, row)
            self.assertLess(float(row["min_exhaust_pressure_bar"]), 7.1, row)
            self.assertGreater(float(row["air_consumption_nl"]), 0.0, row)
            self.assertLess(float(row["air_consumption_nl"]), 2.0, row)
            self.assertGreater(float(row["max_abs_u"]), 0.0, row)
            self.assertLessEqual(float(row["max_abs_u"]), 1.0, row)
        # The 20 mm step rises more slowly than the 1 mm step in the same conditions.
        for small, large in zip(rows[:4], rows[4:]):
            self.assertLess(float(small["rise_time_s"]), float(large["rise_time_s"]))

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
