#!/usr/bin/python3
"""docs/plc.md's walk-through, run as written: docs/examples/plc_move.sh (mbpoll) against
`servopneu serve` on a free loopback port. The script must loop until the unit
acknowledges the set-point and reports target reached, so when it exits 0 the axis is
at the target: this test reads the position itself afterwards and judges that.

usage: plc_walkthrough_test.py SERVOPNEU_BINARY SOURCE_DIR
"""
import os
import re
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from serve_harness import Serve  # noqa: E402

BINARY = sys.argv[1]
SOURCE = sys.argv[2]
SCRIPT = os.path.join(SOURCE, "docs", "examples", "plc_move.sh")


def read_input(port, address, kind="3"):
    """One mbpoll read of an input register (0-based), as the script does it."""
    out = subprocess.run(["mbpoll", "-m", "tcp", "-p", str(port), "-a", "1", "-0", "-1", "-B",
                          "-t", kind, "-r", str(address), "-c", "1", "127.0.0.1"],
                         capture_output=True, text=True, timeout=10, check=True).stdout
    return int(re.search(r"^\[\d+\]:\s*(-?\d+)", out, re.M).group(1))


class Walkthrough(unittest.TestCase):
    def setUp(self):
        self.serve = Serve(BINARY).start()
        self.port = self.serve.port

    def tearDown(self):
        returncode, err = self.serve.stop()
        self.assertEqual(returncode, 0, err)

    def move(self, target_mm, velocity_mm_s):
        env = dict(os.environ, HOST="127.0.0.1", PORT=str(self.port), TIMEOUT_S="20")
        r = subprocess.run(["bash", SCRIPT, str(target_mm), str(velocity_mm_s)], env=env,
                           capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("target reached", r.stdout)
        return r

    def assert_at(self, target_mm, velocity_mm_s):
        start = time.monotonic()
        self.move(target_mm, velocity_mm_s)
        took_s = time.monotonic() - start
        statusword = read_input(self.port, 0)
        position_nm = read_input(self.port, 2, "3:int")
        self.assertEqual(statusword & 0x6F, 0x27, f"Operation enabled, statusword {statusword:#06x}")
        # Target reached means within the script's position window (0.1 mm). The default
        # law keeps working on the last counts inside that window, and its stick-slip lurch
        # (issue 9's open item, docs/control.md) once carried the piston 0.28 mm after the
        # script's last read: bounded by the 0.5 mm overshoot limit of the pass criterion.
        self.assertLess(abs(position_nm - target_mm * 1e6), 500_000, f"position {position_nm} nm")
        return took_s

    def test_the_walkthrough_moves_to_the_target_at_the_profile_velocity(self):
        # From rest at 100 mm: 50 mm at 50 mm/s takes at least a second (the profile
        # velocity was written and used); the script waited for it.
        took_s = self.assert_at(150, 50)
        self.assertGreater(took_s, 1.0, "the move took the time of its profile velocity")
        # Again from there: the script shuts down and enables again on the way.
        self.assert_at(120, 100)



class Arguments(unittest.TestCase):
    def test_a_bad_argument_is_refused_before_any_request(self):
        # No unit listens on port 1: a request would fail with mbpoll's error, not usage.
        env = dict(os.environ, PORT="1")
        r = subprocess.run(["bash", SCRIPT, "abc"], env=env, capture_output=True, text=True,
                           timeout=10)
        self.assertEqual(r.returncode, 2)
        self.assertIn("usage", r.stderr)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]], verbosity=2)
