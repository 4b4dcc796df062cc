#!/usr/bin/python3
"""Homing and position records over Modbus TCP (pymodbus) against `servopneu serve`:
with homing.required = 1 an absolute move faults with 0xFF10 before homing; homing to
the retracted fixed stop (method -17) sets the position there to the homing offset; an
absolute move then reaches its target; a chain of three records (absolute, relative with
a dwell, absolute) runs to its end with target reached; the homing offset and the
records are saved with holding 100 and come back after a restart with the same --params.
Then docs/plc.md's walk-through (docs/examples/plc_homing_records.py) runs as written.

usage: plc_homing_records_test.py SERVOPNEU_BINARY SOURCE_DIR
"""
import os
import subprocess
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from serve_harness import (CONTROLWORD, ERROR_CODE, FAULT_BIT, MODE, SETPOINT_ACK,  # noqa: E402
                           TARGET_REACHED, ServeCase, words)

BINARY = sys.argv[1]
SOURCE = sys.argv[2]
SCRIPT = os.path.join(SOURCE, "docs", "examples", "plc_homing_records.py")
RECORD_NUMBER = 17
HOMING_ERROR = 1 << 13


class HomingAndRecords(ServeCase):
    BINARY = BINARY

    def start_serve(self, params):
        super().start_serve(["--params", params])

    def put(self, name, value):
        self.objects.put(name, value)

    def get(self, name):
        return self.objects.get(name)

    def test_home_move_chain_and_persist(self):
        with tempfile.TemporaryDirectory() as tmp:
            params = os.path.join(tmp, "unit.params")
            self.start_serve(params)
            u = self.unit
            before_nm = u.position_nm()
            # Required: an absolute move before homing faults, the piston stays.
            self.unit.disable()
            self.put("homing.required", 1)
            self.put("homing.method", -17)
            self.put("homing.offset", 2_000_000)  # the stop is 2 mm
            self.put("homing.search_velocity", 30_000)
            self.put("homing.stop_command", 0.3)
            u.enable()
            u.write(2, words(120_000_000))
            u.write(CONTROLWORD, [0x1F])
            u.wait(lambda sw: sw & FAULT_BIT, 3, "the refusal's fault")
            self.assertEqual(u.input(ERROR_CODE)[0], 0xFF10)
            self.assertLess(abs(u.position_nm() - before_nm), 1_000_000)
            self.unit.fault_reset()

            # Homing to the retracted fixed stop: bit 4 held, bits 13/12/10 0/0/0 while it
            # runs, then 0/1/1.
            u.write(MODE, [6])
            u.enable()
            u.write(CONTROLWORD, [0x1F])
            time.sleep(0.3)
            self.assertEqual(u.statusword() & (HOMING_ERROR | SETPOINT_ACK | TARGET_REACHED), 0)
            start = time.monotonic()
            sw = u.wait(lambda sw: sw & (SETPOINT_ACK | HOMING_ERROR), 20, "homing attained")
            took_s = time.monotonic() - start
            u.write(CONTROLWORD, [0x0F])
            self.assertFalse(sw & HOMING_ERROR, f"homing error, statusword {sw:#06x}")
            u.wait(lambda sw: sw & TARGET_REACHED, 3, "homed and at rest (0/1/1)")
            # The stop is the cylinder's retracted end: about 100 mm from the start at
            # 30 mm/s, so the search took seconds, and the position there is the offset.
            self.assertGreater(took_s, 1.5)
            self.assertLess(abs(u.position_nm() - 2_000_000), 50_000, u.position_nm())

            # Absolute moves in the homed frame.
            u.write(MODE, [1])
            for target_nm in (150_000_000, 80_000_000):
                u.move(target_nm)
                self.assertLess(abs(u.reached_position_nm() - target_nm), 200_000)

            # A chain of three records.
            self.unit.disable()
            self.put("record.1.target", 60_000_000)
            self.put("record.1.next", 2)
            self.put("record.2.target", 40_000_000)
            self.put("record.2.relative", 1)
            self.put("record.2.dwell", 200)
            self.put("record.2.next", 3)
            self.put("record.3.target", 30_000_000)
            self.put("record.3.velocity", 50_000)
            u.write(MODE, [(-2) & 0xFFFF])
            u.write(RECORD_NUMBER, [1])
            u.enable()
            u.write(CONTROLWORD, [0x1F])
            u.wait(lambda sw: sw & SETPOINT_ACK, 2, "record start acknowledge")
            u.write(CONTROLWORD, [0x0F])
            seen = set()
            end = time.monotonic() + 20
            while time.monotonic() < end:
                sw, _, hi, lo = u.input(0, 4)
                seen.add(round(u.position_nm() / 10_000_000))  # which 10 mm band it passed
                if sw & TARGET_REACHED and not sw & SETPOINT_ACK:
                    break
                time.sleep(0.01)
            self.assertTrue(sw & TARGET_REACHED, f"chain never done, statusword {sw:#06x}")
            self.assertFalse(sw & HOMING_ERROR)
            self.assertLess(abs(u.reached_position_nm() - 30_000_000), 200_000)
            self.assertIn(10, seen, "record 2 (60 + 40 mm) was not on the way")  # 100 mm
            self.assertIn(6, seen)

            # Saved with holding 100, back after a restart.
            self.unit.disable()
            u.save_parameters()
            self.stop_serve()
            self.start_serve(params)
            self.assertEqual(self.get("homing.offset"), 2_000_000)
            self.assertEqual(self.get("homing.method"), -17)
            self.assertEqual(self.get("record.2.relative"), 1)
            self.assertEqual(self.get("record.2.next"), 3)
            self.stop_serve()

    def test_the_walkthrough_script_runs_as_written(self):
        with tempfile.TemporaryDirectory() as tmp:
            self.start_serve(os.path.join(tmp, "unit.params"))
            r = subprocess.run([sys.executable, SCRIPT, "127.0.0.1", str(self.serve.port)],
                               capture_output=True, text=True, timeout=120)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            self.assertIn("homed", r.stdout)
            self.assertIn("chain done", r.stdout)
            sw = self.unit.statusword()
            self.assertEqual(sw & 0x6F, 0x27)
            self.assertLess(abs(self.unit.position_nm() - 30_000_000), 500_000)
            self.stop_serve()


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]], verbosity=2)
