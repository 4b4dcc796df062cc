#!/usr/bin/python3
"""The `servopneu run` command end to end, as a user meets it.

usage: cli_run_test.py SERVOPNEU_BINARY SOURCE_DIR
"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

BINARY = sys.argv[1]
SOURCE = sys.argv[2]
PULSE = os.path.join(SOURCE, "scenarios", "open_loop", "valve_pulse.toml")


def run(*args):
    return subprocess.run([BINARY, *args], capture_output=True, text=True, timeout=120)


class RunCommand(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.out = os.path.join(self.tmp.name, "out")

    def tearDown(self):
        self.tmp.cleanup()

    def scenario(self, text):
        path = os.path.join(self.tmp.name, "scenario.toml")
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_writes_trace_and_summary(self):
        r = run("run", PULSE, "--out", self.out)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(self.out, "trace.csv")) as f:
            rows = list(csv.DictReader(f))
        for column in ("t_s", "valve_cmd_v", "spool", "x_m", "v_m_s", "pa_pa", "pb_pa", "x_meas_m"):
            self.assertIn(column, rows[0])
        self.assertEqual(len(rows), 501)  # 1 s of 2 ms periods and the initial sample
        for row in rows:
            for value in row.values():
                self.assertTrue(math.isfinite(float(value)))
        # The pulse moves the piston; the encoder reports it within one count.
        x = [float(r["x_m"]) for r in rows]
        x_meas = [float(r["x_meas_m"]) for r in rows]
        self.assertGreater(max(x) - x[0], 1e-3)
        self.assertLessEqual(max(abs(a - b) for a, b in zip(x, x_meas)), 10e-6 + 1e-12)
        with open(os.path.join(self.out, "summary.json")) as f:
            summary = json.load(f)
        self.assertEqual(summary["kind"], "open_loop")
        self.assertEqual(summary["parameters"]["axis"]["preset"], "dsnu25")
        self.assertAlmostEqual(summary["plant"]["final_position_mm"], x[-1] * 1e3, places=6)

    def test_set_overrides_any_key(self):
        r = run("run", PULSE, "--out", self.out, "--set", "axis.payload_kg=5",
                "--set", "sensor.kind=absolute_ssi")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(self.out, "summary.json")) as f:
            params = json.load(f)["parameters"]
        self.assertEqual(params["axis"]["payload_kg"], 5)
        self.assertEqual(params["sensor"]["kind"], "absolute_ssi")

    def test_same_scenario_gives_the_same_trace_bit_for_bit(self):
        self.assertEqual(run("run", PULSE, "--out", self.out).returncode, 0)
        other = os.path.join(self.tmp.name, "again")
        self.assertEqual(run("run", PULSE, "--out", other).returncode, 0)
        with open(os.path.join(self.out, "trace.csv")) as a, open(os.path.join(other, "trace.csv")) as b:
            self.assertEqual(a.read(), b.read())

    def test_closed_loop_is_deterministic_and_measured(self):
        scenario = os.path.join(SOURCE, "scenarios", "thesis", "fig9_10.toml")
        other = os.path.join(self.tmp.name, "again")
        for out in (self.out, other):
            r = run("run", scenario, "--out", out, "--set", "sensor.position_noise_m=2e-6")
            self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(self.out, "trace.csv")) as a, open(os.path.join(other, "trace.csv")) as b:
            self.assertEqual(a.read(), b.read())
        with open(os.path.join(self.out, "summary.json")) as f:
            summary = json.load(f)
        self.assertEqual(summary["kind"], "closed_loop")
        self.check_metrics_of_the_fig9_10_step(summary["metrics"], self.out)
        # A different seed draws different sensor noise.
        r = run("run", scenario, "--out", other, "--set", "sensor.position_noise_m=2e-6",
                "--set", "run.seed=7")
        with open(os.path.join(self.out, "trace.csv")) as a, open(os.path.join(other, "trace.csv")) as b:
            self.assertNotEqual(a.read(), b.read())

    def check_metrics_of_the_fig9_10_step(self, m, out):
        """The figures agree with the trace they were measured on (docs/metrics.md), and
        this known run (100 -> 150 mm at 0.1 s, 1.5 s, 10 um counts) lands where it should."""
        with open(os.path.join(out, "trace.csv")) as f:
            rows = [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
        target_m, start_s, count_m = 0.150, 0.1, 10e-6
        x = [r["x_m"] for r in rows]
        after = [r for r in rows if r["t_s"] >= start_s]
        self.assertAlmostEqual(m["final_error_mm"], (target_m - x[-1]) * 1e3, places=9)
        self.assertEqual(m["final_error_counts"], round((target_m - rows[-1]["x_meas_m"]) / count_m))
        self.assertAlmostEqual(m["overshoot_mm"],
                               max(0.0, max(r["x_m"] - target_m for r in after)) * 1e3, places=9)
        self.assertAlmostEqual(m["max_abs_u"], max(abs(r["u"]) for r in rows), places=12)
        # Rise time: first samples past 10 % and 90 % of the 50 mm.
        t10 = next(r["t_s"] for r in after if r["x_m"] - 0.100 >= 0.1 * 0.050)
        t90 = next(r["t_s"] for r in after if r["x_m"] - 0.100 >= 0.9 * 0.050)
        self.assertAlmostEqual(m["rise_time_s"], t90 - t10, places=9)
        # Settling: the sample after the last one outside the band, from the start.
        band_m = 10e-6
        last_out = max(i for i, r in enumerate(rows) if r["t_s"] >= start_s
                       and abs(target_m - r["x_m"]) > band_m)
        self.assertEqual(m["settled"], last_out + 1 < len(rows))
        if m["settled"]:
            self.assertAlmostEqual(m["settling_time_s"], rows[last_out + 1]["t_s"] - start_s,
                                   places=9)
        # Chamber B exhausts on this move to +x, from the start until settled.
        end = last_out + 1 if m["settled"] else len(rows) - 1
        self.assertAlmostEqual(m["min_exhaust_pressure_bar"],
                               min(r["pb_pa"] for r in rows[:end + 1] if r["t_s"] >= start_s) / 1e5,
                               places=9)
        # Plausible for this run (measured: 0 counts, -0.005 mm, 0.006 mm overshoot, rise
        # 0.15 s, settled after 0.34 s, B down to 3.6 bar, 0.3 NL, |u| up to 0.19): at the
        # target within a count, little overshoot, the exhausting chamber kept up.
        self.assertTrue(m["settled"])
        self.assertLessEqual(abs(m["final_error_counts"]), 1)
        self.assertLess(abs(m["final_error_mm"]), 0.02)
        self.assertLess(m["overshoot_mm"], 0.1)
        self.assertGreater(m["rise_time_s"], 0.05)
        self.assertLess(m["rise_time_s"], 0.4)
        self.assertGreater(m["settling_time_s"], 0.1)
        self.assertLess(m["settling_time_s"], 1.0)
        self.assertGreater(m["min_exhaust_pressure_bar"], 1.5)
        self.assertLess(m["min_exhaust_pressure_bar"], 7.1)
        self.assertGreater(m["air_consumption_nl"], 0.05)
        self.assertLess(m["air_consumption_nl"], 2.0)
        self.assertGreater(m["max_abs_u"], 0.1)
        self.assertLessEqual(m["max_abs_u"], 1.0)
        self.assertGreaterEqual(m["hold_peak_to_peak_mm"], 0.0)
        self.assertLess(m["hold_peak_to_peak_mm"], 0.05)
        self.assertGreaterEqual(m["valve_reversals_per_s"], 0.0)
        self.assertLess(m["valve_reversals_per_s"], 200.0)

    def assert_refused(self, result, *fragments):
        self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
        for fragment in fragments:
            self.assertIn(fragment, result.stderr)
        self.assertFalse(os.path.exists(self.out), "bad input must write nothing")

    def test_unknown_key_names_file_line_and_key(self):
        path = self.scenario("[axis]\npreset = \"dsnu25\"\npayload = 2\n")
        self.assert_refused(run("run", path, "--out", self.out), path + ":3", "axis.payload",
                            "did you mean")

    def test_wrong_type_and_out_of_range_values(self):
        path = self.scenario("[axis]\npayload_kg = \"two\"\n")
        self.assert_refused(run("run", path, "--out", self.out), "wrong type", "a number in [0, 50] kg")
        path = self.scenario("[cylinder]\nstroke_m = -0.1\n")
        self.assert_refused(run("run", path, "--out", self.out), "cylinder.stroke_m", "out of range")
        path = self.scenario("[supply]\npressure_bar_gauge = -1\n")
        self.assert_refused(run("run", path, "--out", self.out), "supply.pressure_bar_gauge")

    def test_bad_override_is_refused(self):
        self.assert_refused(run("run", PULSE, "--out", self.out, "--set", "axis.payload_kg=-3"),
                            "--set axis.payload_kg=-3", "out of range")

    def test_bad_input_keeps_earlier_results_intact(self):
        self.assertEqual(run("run", PULSE, "--out", self.out).returncode, 0)
        with open(os.path.join(self.out, "trace.csv")) as f:
            before = f.read()
        r = run("run", PULSE, "--out", self.out, "--set", "friction.model=dahl")
        self.assertEqual(r.returncode, 2)
        self.assertIn("one of lugre, karnopp, none", r.stderr)
        with open(os.path.join(self.out, "trace.csv")) as f:
            self.assertEqual(f.read(), before)
        self.assertEqual(sorted(os.listdir(self.out)), ["summary.json", "trace.csv"])

    def test_parameters_the_unit_refuses_are_bad_input(self):
        scenario = os.path.join(SOURCE, "scenarios", "thesis", "fig13.toml")
        self.assert_refused(run("run", scenario, "--out", self.out,
                                "--set", "controller.smc.reaching.s_k1=0.5"),
                            "refused the parameters of law smc_fig13",
                            "controller.smc.reaching.s_k1 = 0.5 (default 0.02)")
        # A rule across two keys (lag_start < lag_stop) names the key that breaks it.
        move = os.path.join(SOURCE, "scenarios", "robustness", "base", "product_move.toml")
        refused = run("run", move, "--out", self.out, "--set", "controller.law=product_smc",
                      "--set", "controller.product_smc.demand_warp.lag_start=0.001")
        self.assert_refused(refused, "refused the parameters of law product_smc",
                            "controller.product_smc.demand_warp.lag_start = 0.001")
        self.assertNotIn("demand_warp.lag_stop", refused.stderr)

    def test_a_deeply_nested_file_is_refused_not_a_crash(self):
        # 60 KB of dotted key, 30,000 levels: toml++ overflowed its stack (SIGSEGV).
        path = self.scenario("[axis]\n" + "a." * 30000 + "a = 1\n")
        self.assert_refused(run("run", path, "--out", self.out), path + ":2:", "nesting deeper")

    def test_a_long_run_streams_its_trace_in_bounded_memory(self):
        # 800 s at 2 ms, 400,001 rows (~100 MB of CSV): held in memory the run would peak at
        # several times that. Streamed, the peak is the start-up's 11 MB plus the in-memory
        # copy of the values kept for the figures (TraceFile::kMemoryValues, 32 MB: 699 s
        # of this trace's 12 columns) and the copy's last reallocation; beyond the copy's
        # cap the figures read the file back. Measured: 61 MB at 600, 900 and 1200 s alike,
        # so 800 s runs past the cap and the bound is 80 MB.
        with tempfile.TemporaryFile() as err:
            child = subprocess.Popen([BINARY, "run", PULSE, "--out", self.out,
                                      "--set", "run.duration_s=800"],
                                     stdout=subprocess.DEVNULL, stderr=err)
            _, status, usage = os.wait4(child.pid, 0)
            child.returncode = os.waitstatus_to_exitcode(status)
            err.seek(0)
            self.assertEqual(child.returncode, 0, err.read())
        peak_mb = usage.ru_maxrss / 1024
        self.assertLess(peak_mb, 80, f"peak RSS {peak_mb:.0f} MB")
        with open(os.path.join(self.out, "trace.csv")) as f:
            self.assertEqual(sum(1 for _ in f), 400_002)
        self.assertEqual(sorted(os.listdir(self.out)), ["summary.json", "trace.csv"])

    def test_missing_file(self):
        self.assert_refused(run("run", "/nonexistent.toml", "--out", self.out), "cannot read")

    def test_docs_list_every_key_the_program_knows(self):
        r = run("keys", "--markdown")
        with open(os.path.join(SOURCE, "docs", "scenarios.md")) as f:
            docs = f.read()
        missing = [line for line in r.stdout.splitlines() if line not in docs]
        self.assertEqual(missing, [], "docs/scenarios.md is out of date: regenerate its table "
                         "with `servopneu keys --markdown`")

    def test_keys_lists_every_key(self):
        r = run("keys")
        self.assertEqual(r.returncode, 0)
        for key in ("axis.preset", "axis.payload_kg", "supply.pressure_bar_gauge", "sensor.kind",
                    "friction.model", "friction.static_n", "input.valve_volts", "input.duration_s"):
            self.assertIn(key, r.stdout)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
