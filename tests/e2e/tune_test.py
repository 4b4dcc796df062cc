#!/usr/bin/python3
"""`servopneu tune` end to end on the two-case grid scenarios/tuning/tiny.toml: its files,
the tuned cost never worse than the initial one, the same output for the same seed
whatever the threads, tuned_grid.toml reproducing the tuned pass rate with `sweep`, a
single scenario still tunable, and bad input refused with nothing written.

usage: tune_test.py SERVOPNEU_BINARY SOURCE_DIR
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
TINY = os.path.join(SOURCE, "scenarios", "tuning", "tiny.toml")
STEP = os.path.join(SOURCE, "scenarios", "robustness", "base", "step.toml")
PARAMS = ["--param", "controller.pid.kp=2:30", "--param", "controller.pid.kd=0:0.6"]
SHORT = ["--generations", "2", "--population", "6", "--seed", "3"]


def run(*args):
    return subprocess.run([BINARY, *args], capture_output=True, text=True, timeout=240)


def read(path):
    with open(path) as f:
        return f.read()


class TuneCommand(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.out = os.path.join(self.tmp.name, "out")

    def tearDown(self):
        self.tmp.cleanup()

    def test_grid_tune_writes_its_files_and_is_not_worse(self):
        r = run("tune", TINY, *PARAMS, *SHORT, "--out", self.out, "--threads", "2")
        self.assertEqual(r.returncode, 0, r.stderr)
        # Not a terminal: one plain line per generation, no carriage returns.
        self.assertIn("tune: generation 2/2", r.stderr)
        self.assertNotIn("\r", r.stderr)
        for name in ("tuned.toml", "tuned_grid.toml", "history.csv", "summary.json"):
            self.assertTrue(os.path.exists(os.path.join(self.out, name)), name)
        summary = json.loads(read(os.path.join(self.out, "summary.json")))
        self.assertEqual(summary["cases"], 2)
        self.assertTrue(summary["from_grid"])
        self.assertLessEqual(summary["tuned"]["cost_s"], summary["initial"]["cost_s"])
        self.assertIn("pass_rate", summary["tuned"])
        self.assertIn("J = mean(c)", summary["cost_definition"])
        keys = [p["key"] for p in summary["parameters"]]
        self.assertEqual(keys, ["controller.pid.kp", "controller.pid.kd"])
        for p in summary["parameters"]:
            self.assertTrue(p["min"] <= p["tuned"] <= p["max"], p)
        with open(os.path.join(self.out, "history.csv")) as f:
            history = list(csv.DictReader(f))
        self.assertEqual(len(history), 3)  # generation 0 and two more
        best = [float(row["best_cost_s"]) for row in history]
        self.assertEqual(best, sorted(best, reverse=True))  # elitism: never worse
        self.assertEqual(best[-1], summary["tuned"]["cost_s"])

        # tuned.toml is a scenario run loads; the grid over it passes as the tuner said.
        tuned = read(os.path.join(self.out, "tuned.toml"))
        self.assertIn("[controller.pid]", tuned)
        r = run("run", os.path.join(self.out, "tuned.toml"), "--out",
                os.path.join(self.tmp.name, "run"))
        self.assertEqual(r.returncode, 0, r.stderr)
        sweep_out = os.path.join(self.tmp.name, "sweep")
        r = run("sweep", os.path.join(self.out, "tuned_grid.toml"), "--out", sweep_out)
        self.assertEqual(r.returncode, 0, r.stderr)
        swept = json.loads(read(os.path.join(sweep_out, "summary.json")))
        self.assertEqual(swept["passed"], summary["tuned"]["passed"])

        # The same seed on one thread: the same files, bit for bit (wall time aside).
        again = os.path.join(self.tmp.name, "again")
        r = run("tune", TINY, *PARAMS, *SHORT, "--out", again, "--threads", "1")
        self.assertEqual(r.returncode, 0, r.stderr)
        for name in ("tuned.toml", "history.csv"):
            self.assertEqual(read(os.path.join(again, name)), read(os.path.join(self.out, name)))
        other = json.loads(read(os.path.join(again, "summary.json")))
        for key in ("initial", "tuned", "parameters"):
            self.assertEqual(other[key], summary[key], key)

    def test_progress_flag_draws_the_bar(self):
        # Bytes, so that the carriage returns of the redraw are not read as newlines.
        r = subprocess.run([BINARY, "tune", TINY, "--param", "controller.pid.kp=2:30",
                            "--generations", "1", "--population", "3", "--out", self.out,
                            "--progress"], capture_output=True, timeout=240)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn(b"\rtune [", r.stderr)
        self.assertIn(b"] generation 1/1", r.stderr)
        self.assertNotIn(b"tune: generation", r.stderr)

    def test_a_single_scenario_still_tunes(self):
        r = run("tune", STEP, "--set", "controller.law=pid", "--set", "run.duration_s=0.6",
                "--param", "controller.pid.kp=2:30", "--generations", "1", "--population", "3",
                "--out", self.out)
        self.assertEqual(r.returncode, 0, r.stderr)
        summary = json.loads(read(os.path.join(self.out, "summary.json")))
        self.assertEqual(summary["cases"], 1)
        self.assertFalse(summary["from_grid"])
        self.assertFalse(os.path.exists(os.path.join(self.out, "tuned_grid.toml")))
        r = run("run", os.path.join(self.out, "tuned.toml"), "--out",
                os.path.join(self.tmp.name, "run"))
        self.assertEqual(r.returncode, 0, r.stderr)

    def refused(self, cases, *args):
        r = run("tune", cases, *args, "--out", self.out)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertFalse(os.path.exists(self.out), "nothing may be written")
        return r.stderr

    def test_bad_input_is_refused_with_nothing_written(self):
        err = self.refused(TINY, "--param", "controller.pid.kq=1:2")
        self.assertIn("unknown key 'controller.pid.kq'", err)
        self.assertIn("controller.pid.kp", err)  # the hint
        err = self.refused(TINY, "--param", "controller.pid.u_max=0:2")
        self.assertIn("controller.pid.u_max", err)
        self.assertIn("allowed range: a number in [-1, 1]", err)
        err = self.refused(TINY, "--param", "controller.pid.kp=5:5")
        self.assertIn("MIN 5 must be smaller than MAX 5", err)
        empty = os.path.join(self.tmp.name, "empty.toml")
        with open(empty, "w") as f:
            f.write('[sweep]\nbase = "%s"\n[grid]\n' % STEP)
        err = self.refused(empty, "--param", "controller.pid.kp=2:30")
        self.assertIn(empty, err)
        self.assertIn("no [grid] keys", err)
        err = self.refused(TINY, "--param", "run.duration_s=0.5:1")
        self.assertIn("sweeps run.duration_s", err)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
