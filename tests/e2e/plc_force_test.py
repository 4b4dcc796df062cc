#!/usr/bin/python3
"""Force mode (mode -3) over Modbus TCP (pymodbus) against `servopneu serve` on the twin:
pressing against a spring (axis.spring_n_per_m) the force settles at the set value within
its window (bit 10, bit 14, input force_n, force_status); with no workpiece the piston
travels beyond the permitted stroke and the unit faults with 0xFF20 within it; an axis
without pressure sensors refuses the press with 0xFF21 and does not move. Then
docs/plc.md's walk-through (docs/examples/plc_force.py) runs as written.

usage: plc_force_test.py SERVOPNEU_BINARY SOURCE_DIR
"""
import os
import subprocess
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from serve_harness import (CONTROLWORD, ERROR_CODE, FAULT_BIT, MODE, SETPOINT_ACK,  # noqa: E402
                           TARGET, TARGET_REACHED, ServeCase, words)

BINARY = sys.argv[1]
SOURCE = sys.argv[2]
SCRIPT = os.path.join(SOURCE, "docs", "examples", "plc_force.py")
PRESSING = 1 << 14
SENSORS = ["--set", "sensor.pressure_sensors=true"]
SPRING = ["--set", "axis.spring_n_per_m=20000", "--set", "axis.spring_rest_position_m=0.08"]


class ForceMode(ServeCase):
    BINARY = BINARY

    def start_serve(self, extra):
        tmp = tempfile.TemporaryDirectory()
        self.addCleanup(tmp.cleanup)
        super().start_serve(["--params", os.path.join(tmp.name, "unit.params"), *extra])
        self.addCleanup(self.client.close)

    def signal(self, name):
        """An input object in its own type."""
        return self.objects.input(name)

    def press(self, target_n, stroke_nm, approach_nm=80_000_000, acknowledged=True):
        """Force objects while disabled, mode -3, approach target, bit 4 handshake (a refused
        press faults in the tick of bit 4: no acknowledge to wait for)."""
        u = self.unit
        u.disable()
        self.objects.put("force.target", target_n)
        self.objects.put("force.ramp", 1000.0)
        self.objects.put("force.window", 4.0)
        self.objects.put("force.stroke", stroke_nm)
        u.write(MODE, [(-3) & 0xFFFF])
        u.write(TARGET, words(approach_nm))
        u.enable()
        u.write(CONTROLWORD, [0x1F])
        if acknowledged:
            u.wait(lambda sw: sw & SETPOINT_ACK, 2, "press acknowledge")
            u.write(CONTROLWORD, [0x0F])

    def test_pressing_against_a_spring_holds_the_set_force(self):
        self.start_serve(SENSORS + SPRING)
        self.press(200.0, 30_000_000)
        u = self.unit
        u.wait(lambda sw: sw & PRESSING, 10, "pressing (bit 14)")
        start = time.monotonic()
        u.wait(lambda sw: sw & TARGET_REACHED and sw & PRESSING, 5, "force reached (bit 10)")
        took_s = time.monotonic() - start
        forces = []
        end = time.monotonic() + 1.0
        while time.monotonic() < end:
            forces.append(self.signal("force_n"))
            self.assertTrue(u.statusword() & TARGET_REACHED, "left the force window")
            time.sleep(0.02)
        mean = sum(forces) / len(forces)
        worst = max(abs(f - 200.0) for f in forces)
        print(f"# serve, spring: force reached {took_s:.2f} s after bit 14, held mean "
              f"{mean:.2f} N, worst |F - 200| {worst:.2f} N over {len(forces)} reads, travel "
              f"{self.signal('force_stroke_nm') / 1e6:.2f} mm", file=sys.stderr)
        self.assertLess(abs(mean - 200.0), 2.0)
        self.assertLess(worst, 4.0)
        self.assertEqual(self.signal("force_status"), 3)
        self.assertLess(took_s, 2.0)
        # 200 N into 20 N/mm from its rest at 80 mm: 8-10 mm (the seal friction's share).
        self.assertGreater(u.position_nm(), 87_000_000)
        self.assertLess(u.position_nm(), 91_000_000)
        # A mode change releases: the position law holds, no fault.
        u.write(MODE, [1])
        time.sleep(0.3)
        self.assertEqual(u.statusword() & (PRESSING | FAULT_BIT), 0)
        self.assertEqual(self.signal("force_status"), 4)

    def test_a_missing_workpiece_faults_within_the_permitted_stroke(self):
        self.start_serve(SENSORS)
        self.press(150.0, 15_000_000)
        u = self.unit
        u.wait(lambda sw: sw & FAULT_BIT, 10, "the stroke fault")
        self.assertEqual(u.input(ERROR_CODE)[0], 0xFF20)
        self.assertEqual(self.signal("force_status"), 5)
        stroke_nm = self.signal("force_stroke_nm")
        print(f"# serve, no workpiece: fault 0xFF20 at a stroke of {stroke_nm / 1e6:.3f} mm "
              f"(permitted 15 mm)", file=sys.stderr)
        self.assertGreater(stroke_nm, 15_000_000)
        self.assertLess(stroke_nm, 17_000_000)  # within a tick or two past it at speed
        time.sleep(0.5)
        self.assertLess(u.position_nm(), 80_000_000 + 30_000_000, "the piston did not stop")

    def test_without_pressure_sensors_a_press_is_refused(self):
        self.start_serve(["--set", "sensor.pressure_sensors=false"])
        u = self.unit
        before = u.position_nm()
        self.press(100.0, 10_000_000, acknowledged=False)
        u.wait(lambda sw: sw & FAULT_BIT, 3, "the refusal's fault")
        self.assertEqual(u.input(ERROR_CODE)[0], 0xFF21)
        self.assertEqual(self.signal("force_status"), 6)
        time.sleep(0.3)
        self.assertLess(abs(u.position_nm() - before), 500_000)
        u.fault_reset()

    def test_the_walkthrough_script_runs_as_written(self):
        self.start_serve(SENSORS + SPRING)
        r = subprocess.run([sys.executable, SCRIPT, "127.0.0.1", str(self.serve.port)],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("force reached", r.stdout)
        self.assertIn("retracted", r.stdout)
        self.assertEqual(self.unit.statusword() & 0x6F, 0x27)
        self.assertLess(abs(self.unit.position_nm() - 75_000_000), 500_000)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]], verbosity=2)
