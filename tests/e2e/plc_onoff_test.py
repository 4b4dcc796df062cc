#!/usr/bin/python3
"""The on/off valve actuator over Modbus TCP (pymodbus) against `servopneu serve` on the
on/off valve scenario (scenarios/robustness/base/onoff_move.toml: the twin's four 2/2
valves, the unit's actuator_kind = 1): the PLC reads the actuator objects, enables, makes
two Profile Position moves (+10 mm, then back) and sees target reached at the target while
the unit's valve states (input onoff_mask) pulse; the DAC stays at its closed centre. A
serve whose unit drives the other valve than the twin has is refused at start, naming the
keys.

The unit serves the scenario's axis with a 5 kg payload (`--set axis.payload_kg=5`). The
unloaded dsnu25 on these valves can hunt in a stick-slip limit cycle long after a move: a
2 ms pulse of a 2/2 valve changes the chamber force by more than the seal's static-Coulomb
band (docs/onoff.md). Offline, the return move started at 150 phases of the hold after the
first one (2 ms apart) raised bit 10 within 10 s in 145 of them (one at 12.7 s); with 5 kg
in all of 100 (the slowest 4.2 s), and the first move in all of 60 start phases with both
payloads. This test is the PLC's view of the actuator; its accuracy is the grid's
(scenarios/robustness/onoff.toml).

usage: plc_onoff_test.py SERVOPNEU_BINARY SOURCE_DIR
"""
import os
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from serve_harness import CONTROLWORD, TARGET_REACHED, ServeCase, state_of  # noqa: E402

BINARY = sys.argv[1]
SOURCE = sys.argv[2]
SCENARIO = os.path.join(SOURCE, "scenarios", "robustness", "base", "onoff_move.toml")
SCRIPT = os.path.join(SOURCE, "docs", "examples", "plc_onoff.py")
PAYLOAD = ["--set", "axis.payload_kg=5"]


class OnOffActuator(ServeCase):
    BINARY = BINARY

    def setUp(self):
        self.start_serve([SCENARIO] + PAYLOAD)

    def move_watching_valves(self, target_nm):
        """The set-point handshake, then polls until target reached: the masks seen."""
        u = self.unit
        u.send_set_point(target_nm)
        masks = set()
        first, last = self.objects.address("dac_code"), self.objects.address("onoff_mask")
        end = time.monotonic() + 10
        while time.monotonic() < end:  # as fast as the link answers: pulses last 2-10 ms
            sw = u.statusword()
            block = u.input(first, last - first + 1)
            masks.add(block[-1])
            self.assertEqual(block[0], 32768, "the DAC left its closed centre")
            if sw & TARGET_REACHED:
                return masks, u.reached_position_nm()
        self.fail(f"target reached never seen; position {u.position_nm()} nm, masks {masks}")

    def test_enable_move_and_reach_the_target(self):
        u = self.unit
        self.assertEqual(self.objects.get("actuator_kind"), 1)
        start_nm = u.position_nm()
        u.enable()
        for target_nm in (start_nm + 10_000_000, start_nm):
            masks, reached_nm = self.move_watching_valves(target_nm)
            # Within 0.1 mm (10 counts) when bit 10 rises: the unit's window is one count,
            # the read of position and statusword is one, so this bounds the read's lag.
            self.assertLess(abs(reached_nm - target_nm), 100_000, (reached_nm, target_nm))
            # The valves pulsed in the move's direction (P->A + B->R extends, bits 0 and 3).
            direction = 0b1001 if target_nm > start_nm else 0b0110
            self.assertTrue(any(m & direction for m in masks), masks)
            self.assertFalse(any((m & 0b0011) == 0b0011 or (m & 0b1100) == 0b1100
                                 for m in masks), masks)
        u.write(CONTROLWORD, [0x06])
        u.wait(lambda sw: state_of(sw) == "ready_to_switch_on", 2, "ready to switch on")
        mask = u.input(self.objects.address("onoff_mask"))[0]
        self.assertEqual(mask, 0, "the safe state closes the valves")
        self.client.close()
        returncode, err = self.serve.stop()
        self.assertEqual(returncode, 0, err)


    def test_the_walkthrough_script_runs_as_written(self):
        r = subprocess.run([sys.executable, SCRIPT, "127.0.0.1", str(self.serve.port)],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertEqual(r.stdout.count("target reached"), 2, r.stdout)
        self.assertIn("disabled: valve states 0b0000", r.stdout)


class Mismatch(unittest.TestCase):
    def test_a_unit_for_the_proportional_valve_is_refused(self):
        run = subprocess.run([BINARY, "serve", SCENARIO, "--http", "off", "--modbus-tcp", "off",
                              "--duration", "1", "--set", "controller.actuator_kind=0"],
                             capture_output=True, text=True, timeout=30)
        self.assertNotEqual(run.returncode, 0, run.stderr)
        self.assertIn('valve.kind = "onoff"', run.stderr)
        self.assertIn("controller.actuator_kind = 0", run.stderr)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
