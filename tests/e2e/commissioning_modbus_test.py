#!/usr/bin/python3
"""The unit's commissioning (mode of operation -1) driven over Modbus TCP with pymodbus
against `servopneu serve` on a commissioning scenario, as docs/commissioning.md's PLC
walk-through does it: mode -1, enable, the bit-4 edge, progress polled until done, the
identified figures and the axis model read, the set saved with holding 100, then serve
restarted with the same --params file and the model read back. Addresses come from
`servopneu objects --markdown` (the dictionary's rows), never typed here.

usage: commissioning_modbus_test.py SERVOPNEU_BINARY SOURCE_DIR
"""
import os
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from serve_harness import CONTROLWORD, ERROR_CODE, MODE, FAULT_BIT, ServeCase  # noqa: E402

BINARY = sys.argv[1]
SOURCE = sys.argv[2]
SCENARIO = os.path.join(SOURCE, "scenarios", "commissioning", "dsnu25_pressure.toml")
ATTAINED, ERROR, REACHED = 1 << 12, 1 << 13, 1 << 10


class CommissioningOverModbus(ServeCase):
    BINARY = BINARY

    def start_serve(self, params):
        super().start_serve([SCENARIO, "--params", params])

    def test_commission_save_and_restore_the_axis_model(self):
        with tempfile.TemporaryDirectory() as tmp:
            params = os.path.join(tmp, "unit.params")
            self.start_serve(params)
            u = self.unit
            self.assertEqual(self.objects.get("axis_model.identified"), 0)
            nominal_mass = self.objects.get("axis_model.moving_mass")
            # Mode 0 is refused, -1 accepted (0xFFFF as an i16).
            r = self.client.write_register(MODE, 0, slave=1)
            self.assertEqual(r.exception_code, 3)
            u.write(MODE, [0xFFFF])
            u.enable()
            sw = u.statusword()
            self.assertEqual(sw & (ATTAINED | ERROR | REACHED), REACHED, "not started")
            u.write(CONTROLWORD, [0x1F])  # bit 4 rising: start
            u.write(CONTROLWORD, [0x0F])
            state_address = self.objects.address("commissioning.state")
            progress = []
            end = time.monotonic() + 120
            while time.monotonic() < end:
                # The statusword first: the two reads are separate requests, and the
                # routine may end between them. Both come from the same tick's snapshot,
                # so a state still running after the statusword vouches for its bits.
                sw = u.statusword()
                state, phase, percent, error = u.input(state_address, 4)
                progress.append(percent)
                if sw & FAULT_BIT:
                    self.fail(f"fault 0x{u.input(ERROR_CODE)[0]:04x} in phase {phase}")
                if state != 1:
                    break
                self.assertEqual(sw & (ATTAINED | ERROR | REACHED), 0, "running")
                time.sleep(0.2)
            self.assertEqual(state, 2, f"commissioning ended in state {state}, error {error}")
            self.assertEqual(percent, 100)
            self.assertEqual(progress, sorted(progress), "progress never goes back")
            self.assertGreater(len(set(progress)), 4, "progress seen moving")
            self.assertEqual(u.statusword() & (ATTAINED | ERROR), ATTAINED)
            # The identified figures, and the axis model written from them.
            mass = self.objects.input("commissioning.moving_mass_kg")
            overlap = self.objects.input("commissioning.overlap")
            self.assertGreater(mass, 0)
            self.assertGreater(overlap, 0)
            for k in range(3):
                self.assertGreater(
                    self.objects.input(f"commissioning.frequency_{k}.natural_frequency_rad_s"), 0)
            self.assertEqual(self.objects.get("axis_model.identified"), 1)
            self.assertAlmostEqual(self.objects.get("axis_model.moving_mass"), mass, places=5)
            self.assertAlmostEqual(self.objects.get("axis_model.valve_overlap"), overlap, places=6)
            # Written from the identification, not left at the data sheet's value: a
            # measured figure is never bit-identical to it, though it may be close (the
            # routine found 0.19986 kg for the preset's 0.2 kg once).
            self.assertNotEqual(mass, nominal_mass)
            self.assertLess(abs(mass - nominal_mass) / nominal_mass, 0.2)
            # Disable, then save with holding 100.
            u.disable()
            u.save_parameters()
            self.stop_serve()
            self.assertTrue(os.path.getsize(params) > 0)

            # A new serve with the same file: the identified model is back.
            self.start_serve(params)
            self.assertEqual(self.objects.get("axis_model.identified"), 1)
            self.assertAlmostEqual(self.objects.get("axis_model.moving_mass"), mass, places=5)
            self.assertAlmostEqual(self.objects.get("axis_model.valve_overlap"), overlap, places=6)
            self.stop_serve()


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]])
