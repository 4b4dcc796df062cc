#!/usr/bin/python3
"""What a new user types in the first minutes: a bare `servopneu`, a misspelt command,
`servopneu keys SECTION`, and a key that the chosen model would ignore.

usage: cli_usage_test.py SERVOPNEU_BINARY SOURCE_DIR
"""
import os
import subprocess
import sys
import tempfile
import unittest

BINARY = sys.argv[1]
SOURCE = sys.argv[2]
COMMANDS = ["run", "keys", "identify", "serve", "tune", "sweep", "report"]


def run(*args):
    return subprocess.run([BINARY, *args], capture_output=True, text=True, timeout=60)


class Usage(unittest.TestCase):
    def test_bare_command_prints_the_help(self):
        r = run()
        self.assertEqual(r.returncode, 0, r.stderr)
        for name in COMMANDS:
            self.assertIn(name, r.stdout)
        self.assertNotIn("A subcommand is required", r.stdout + r.stderr)

    def test_unknown_command_is_named_with_the_valid_ones(self):
        r = run("rnu", "scenarios/thesis/fig9_10.toml")
        self.assertEqual(r.returncode, 2)
        self.assertIn("unknown command 'rnu'", r.stderr)
        for name in COMMANDS:
            self.assertIn(name, r.stderr)
        self.assertNotIn("A subcommand is required", r.stderr)

    def test_keys_filters_by_prefix(self):
        r = run("keys", "axis")
        self.assertEqual(r.returncode, 0, r.stderr)
        paths = [line for line in r.stdout.splitlines() if line and not line.startswith(" ")]
        self.assertIn("axis.payload_kg", paths)
        self.assertTrue(all(p.startswith("axis") for p in paths), paths)
        everything = run("keys")
        self.assertGreater(len(everything.stdout), len(r.stdout))
        none = run("keys", "nosuchsection")
        self.assertEqual(none.returncode, 2)
        self.assertIn("no scenario key starts with 'nosuchsection'", none.stderr)
        self.assertIn("friction", none.stderr)

    def test_keys_say_when_a_key_acts(self):
        r = run("keys", "friction.viscous")
        self.assertIn("only with friction.model = lugre or karnopp", r.stdout)


class KeysWithoutEffect(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def scenario(self, text):
        path = os.path.join(self.tmp.name, "scenario.toml")
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_a_key_the_model_ignores_is_refused_with_file_line_and_why(self):
        path = self.scenario('[run]\nduration_s = 0.1\n\n[friction]\nmodel = "none"\n'
                             "viscous_n_s_per_m = 50\n")
        out = os.path.join(self.tmp.name, "out")
        r = run("run", path, "--out", out)
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn(f"{path}:6: friction.viscous_n_s_per_m has no effect with "
                      'friction.model = "none"', r.stderr)
        self.assertIn("lugre or karnopp", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(out, "trace.csv")))

    def test_the_same_key_with_a_model_that_reads_it_runs(self):
        path = self.scenario('[run]\nduration_s = 0.1\n\n[friction]\nmodel = "karnopp"\n'
                             "viscous_n_s_per_m = 50\n")
        r = run("run", path, "--out", os.path.join(self.tmp.name, "out"))
        self.assertEqual(r.returncode, 0, r.stderr)

    def test_an_override_is_judged_against_the_effective_model(self):
        # The preset's model (LuGre) reads the key; --set friction.model=karnopp makes it
        # a key without effect. A --set key is named as the --set that set it.
        path = self.scenario("[run]\nduration_s = 0.1\n\n[friction]\nbristle_stiffness_n_per_m = 1e5\n")
        r = run("run", path, "--out", os.path.join(self.tmp.name, "out"),
                "--set", "friction.model=karnopp")
        self.assertEqual(r.returncode, 2)
        self.assertIn("friction.bristle_stiffness_n_per_m has no effect with friction.model = "
                      '"karnopp"', r.stderr)
        r = run("run", path, "--out", os.path.join(self.tmp.name, "out2"),
                "--set", "sensor.pressure_noise_pa=100")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--set sensor.pressure_noise_pa=100: sensor.pressure_noise_pa has no effect "
                      "with sensor.pressure_sensors = false", r.stderr)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]], verbosity=2)
