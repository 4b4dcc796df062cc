#!/usr/bin/python3
"""scripts/product_targets.py end to end on the quick product grid: one sweep per sensor,
the table and targets.json, whose figures agree with what the sweeps themselves say
(summary.json's pass rate, runs.csv's rows), and bad arguments refused.

usage: product_targets_test.py SERVOPNEU_BINARY SOURCE_DIR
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
SCRIPT = os.path.join(SOURCE, "scripts", "product_targets.py")
SENSORS = ("incremental", "absolute_ssi", "fine_incremental")


def absolute_count_mm(sweep_summary_path):
    """The absolute transducer's count in the sweep's base scenario (one run's summary.json
    lists every parameter), so that the test follows the scenario instead of a copy."""
    with open(sweep_summary_path) as f:
        base = json.load(f)["base"]
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([BINARY, "run", base, "--out", tmp], check=True, capture_output=True,
                       timeout=120)
        with open(os.path.join(tmp, "summary.json")) as f:
            parameters = json.load(f)["parameters"]
    return parameters["sensor"]["absolute_resolution_m"] * 1e3


def targets(*args):
    return subprocess.run(["/usr/bin/python3", SCRIPT, *args], capture_output=True, text=True,
                          timeout=600)


class ProductTargets(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.out = os.path.join(cls.tmp.name, "targets")
        cls.result = targets(BINARY, cls.out, "--quick", "--jobs", "2")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def rows(self, sensor):
        path = os.path.join(self.out, f"product_quick_{sensor}", "sweep", "runs.csv")
        with open(path) as f:
            return list(csv.DictReader(f))

    def test_runs_one_sweep_per_sensor_and_prints_the_table(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        for sensor in SENSORS:
            rows = self.rows(sensor)
            self.assertEqual(len(rows), 48)
            # The sensor really is the one asked for. The fine encoder: errors below the
            # 0.01 mm count that read as counts. The absolute transducer (its moves may all
            # end within a count of 1 um): on every move that settled, the count is within a
            # count of the error (the reading of a piston still hunting at the run's end lags
            # its position by up to a tick's travel), and some moves end a count or more off.
            if sensor == "fine_incremental":
                self.assertTrue(any(abs(float(r["final_error_counts"])) > 1.5 for r in rows
                                    if abs(float(r["final_error_mm"])) < 0.01), sensor)
            if sensor == "absolute_ssi":
                count_mm = absolute_count_mm(
                    os.path.join(self.out, f"product_quick_{sensor}", "sweep", "summary.json"))
                settled = [r for r in rows if r["settled"] == "true"]
                self.assertGreater(len(settled), 40)
                for r in settled:
                    error_mm = float(r["final_error_mm"])
                    counts = float(r["final_error_counts"])
                    self.assertLessEqual(abs(error_mm - counts * count_mm), count_mm * (1 + 1e-6),
                                         r)
                self.assertTrue(any(abs(float(r["final_error_counts"])) >= 1 for r in rows))
        self.assertIn("| end within one count (0.01 mm encoder) | >= 99 % |", self.result.stdout)
        with open(os.path.join(self.out, "targets.md")) as f:
            self.assertEqual(f.read(), self.result.stdout)

    def test_figures_agree_with_the_sweeps(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        with open(os.path.join(self.out, "targets.json")) as f:
            figures = json.load(f)
        summary_path = os.path.join(self.out, "product_quick_incremental", "sweep",
                                    "summary.json")
        with open(summary_path) as f:
            summary = json.load(f)
        self.assertAlmostEqual(figures["pass_rate"], summary["pass_rate"], places=12)
        rows = self.rows("incremental")
        within = sum(abs(float(r["final_error_counts"])) <= 1 for r in rows) / len(rows)
        self.assertAlmostEqual(figures["within_one_count"], within, places=12)
        absolute = self.rows("absolute_ssi")
        within_2um = sum(abs(float(r["final_error_mm"])) <= 0.002 for r in absolute) / 48
        self.assertAlmostEqual(figures["absolute_within_2um"], within_2um, places=12)
        self.assertEqual(figures["points"], 48)
        self.assertEqual(figures["overshoot_max_mm"],
                         max(float(r["overshoot_mm"]) for r in rows))

    def test_bad_arguments_are_refused(self):
        missing = targets(os.path.join(self.tmp.name, "no-such-binary"), self.out, "--quick")
        self.assertEqual(missing.returncode, 2)
        self.assertIn("no-such-binary: not an executable", missing.stderr)
        jobs = targets(BINARY, self.out, "--quick", "--jobs", "0")
        self.assertEqual(jobs.returncode, 2)
        self.assertIn("--jobs 0: must be at least 1", jobs.stderr)
        line = targets(BINARY, self.out, "--quick", "--grid-line", "endgame.enabled 0")
        self.assertEqual(line.returncode, 2)
        self.assertIn("must be a [grid] line, KEY = [VALUE]", line.stderr)

    def test_a_grid_line_is_a_variant_of_every_sweep(self):
        # The end-game off (a variant measured without a rebuild): the column is in every
        # sweep, and the moves no longer end on the count.
        out = os.path.join(self.tmp.name, "variant")
        key = "controller.product_smc.endgame.enabled"
        variant = targets(BINARY, out, "--quick", "--jobs", "2", "--grid-line", f'"{key}" = [0]')
        self.assertEqual(variant.returncode, 0, variant.stderr)
        for sensor in SENSORS:
            path = os.path.join(out, f"product_quick_{sensor}", "sweep", "runs.csv")
            with open(path) as f:
                rows = list(csv.DictReader(f))
            self.assertEqual({r[key] for r in rows}, {"0"}, sensor)
        with open(os.path.join(out, "targets.json")) as f:
            off = json.load(f)
        with open(os.path.join(self.out, "targets.json")) as f:
            on = json.load(f)
        self.assertLess(off["pass_rate"], on["pass_rate"])


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
