#!/usr/bin/python3
"""`servopneu serve` driven by real Modbus clients, as a PLC programmer meets it:
pymodbus over TCP, mbpoll, and RTU over a socat pty pair.

usage: modbus_test.py SERVOPNEU_BINARY
"""
import os
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time
import unittest

from pymodbus.client import ModbusSerialClient, ModbusTcpClient

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from serve_harness import (CONTROLWORD, ERROR_CODE, FE_TIMEOUT, FE_WINDOW, LIMIT_ACTIVE,  # noqa: E402
                           MODE, POS_WINDOW, POS_WINDOW_TIME, TARGET_REACHED, WATCHDOG, Serve,
                           Unit, signed32, state_of, words)

BINARY = sys.argv[1]


class ServeTcp(unittest.TestCase):
    def setUp(self):
        self.serve = Serve(BINARY).start()
        self.port = self.serve.port
        self.client = ModbusTcpClient("127.0.0.1", port=self.port, timeout=2)
        self.assertTrue(self.client.connect())
        self.unit = Unit(self.client)
        self.unit.wait(lambda sw: state_of(sw) == "switch_on_disabled", 3, "switch on disabled")

    def tearDown(self):
        self.client.close()
        returncode, err = self.serve.stop()
        self.assertEqual(returncode, 0, err)

    def test_enable_move_and_reach_the_target_within_the_window(self):
        u = self.unit
        # The PLC sets its tolerance: 0.2 mm for 50 ms ("exact stop"). How close the laws
        # really get is what the experiments measure (docs/metrics.md), not this link test.
        window_nm = 200_000
        u.write(POS_WINDOW, words(window_nm))
        u.write(POS_WINDOW_TIME, [50])
        u.enable()
        u.move(150_000_000)
        self.assertLessEqual(abs(u.reached_position_nm() - 150_000_000), window_nm)
        # Relative move: 20 mm back from the present target.
        u.move(-20_000_000, relative=True)
        self.assertLessEqual(abs(u.reached_position_nm() - 130_000_000), window_nm)

    def test_target_beyond_the_software_limit_is_clamped_with_bit_11(self):
        u = self.unit
        u.write(POS_WINDOW, words(100_000))
        u.enable()
        sw = u.move(400_000_000, wait_reached=False)
        time.sleep(0.05)
        self.assertTrue(u.statusword() & LIMIT_ACTIVE)
        u.wait(lambda s: s & TARGET_REACHED, 8, "target reached at the limit")
        self.assertLessEqual(abs(u.reached_position_nm() - 199_500_000), 100_000)  # the limit, 0.5 mm off the stop

    def test_halt_stops_the_move_short_of_the_target(self):
        u = self.unit
        u.enable()
        u.write(4, words(50_000))  # profile velocity 50 mm/s: a slow move, 2 s for 100 mm
        u.move(20_000_000, wait_reached=False)
        time.sleep(0.3)
        u.write(CONTROLWORD, [0x0F | 0x100])  # halt
        time.sleep(0.8)
        first = u.position_nm()
        time.sleep(0.3)
        self.assertLess(abs(u.position_nm() - first), 500_000, "the axis keeps moving while halted")
        self.assertGreater(first, 25_000_000, "halted position must be short of the target")

    def test_following_error_faults_and_resets(self):
        u = self.unit
        u.write(FE_WINDOW, words(100_000))  # 0.1 mm
        u.write(FE_TIMEOUT, [10])
        u.enable()
        u.write(6, words(0))
        u.move(20_000_000, wait_reached=False)
        u.wait(lambda sw: state_of(sw) == "fault", 3, "fault")
        self.assertEqual(u.input(ERROR_CODE)[0], 0x8611)
        valve_mv = signed32(0, u.input(11)[0])
        self.assertEqual(valve_mv, 0, "the valve must be at its safe command (closed centre)")
        u.write(FE_WINDOW, words(0))
        u.write(CONTROLWORD, [0x00])
        u.write(CONTROLWORD, [0x80])  # fault reset, rising edge of bit 7
        u.wait(lambda sw: state_of(sw) == "switch_on_disabled", 2, "switch on disabled after reset")
        self.assertEqual(u.input(ERROR_CODE)[0], 0)

    def test_watchdog_faults_when_the_plc_goes_quiet(self):
        u = self.unit
        u.write(WATCHDOG, [100])
        u.enable()
        time.sleep(0.5)  # no request for 500 ms
        self.assertEqual(state_of(u.statusword()), "fault")
        self.assertEqual(u.input(ERROR_CODE)[0], 0x8130)

    def test_illegal_address_and_value_get_exceptions_and_change_nothing(self):
        r = self.client.read_holding_registers(5900, 1, slave=1)
        self.assertTrue(r.isError())
        self.assertEqual(r.exception_code, 2)
        r = self.client.read_input_registers(60000, 2, slave=1)
        self.assertEqual(r.exception_code, 2)
        before = self.unit.holding(0, 17)
        r = self.client.write_register(MODE, 7, slave=1)  # only profile position (1)
        self.assertEqual(r.exception_code, 3)
        self.assertEqual(self.unit.holding(0, 17), before)

    def test_parameters_are_refused_while_enabled(self):
        u = self.unit
        u.enable()
        r = self.client.write_registers(1000, [0, 1], slave=1)  # sensor_kind
        self.assertTrue(r.isError())
        self.assertEqual(r.exception_code, 3)

    def test_safe_state_rows_and_cycle_time_are_bounded(self):
        # docs/plc.md "Who may write what": safe_valve_command (1016), cycle_time (1032),
        # valve_null (1400); the unit is in Switch on disabled, so writable.
        def f32(value):
            hi, lo = struct.unpack(">HH", struct.pack(">f", value))
            return [hi, lo]
        for address, value in ((1400, f32(0.0)), (1016, f32(1.0)), (1032, words(100000))):
            r = self.client.write_registers(address, value, slave=1)
            self.assertTrue(r.isError(), f"holding {address} = {value} was accepted")
            self.assertEqual(r.exception_code, 3)
        self.assertFalse(self.client.write_registers(1032, words(2000), slave=1).isError())
        self.assertFalse(self.client.write_registers(1400, f32(4.9), slave=1).isError())
        # Input 11: the DAC's real output around 5 V, the 0.1 V offset of that null.
        time.sleep(0.05)
        raw = self.unit.input(11)[0]
        self.assertAlmostEqual(raw - 65536 if raw & 0x8000 else raw, -100, delta=1)

    def test_mbpoll_reads_the_position(self):
        out = subprocess.run(["mbpoll", "-m", "tcp", "-p", str(self.port), "-a", "1", "-t", "3:int",
                              "-B", "-r", "3", "-c", "1", "-1", "127.0.0.1"],
                             capture_output=True, text=True, timeout=20)
        self.assertEqual(out.returncode, 0, out.stderr)
        values = [line for line in out.stdout.splitlines() if line.startswith("[3]")]
        self.assertTrue(values, out.stdout)
        position_nm = int(values[0].split()[1])
        self.assertLess(abs(position_nm - 100_000_000), 20_000)  # the built-in axis rests at 100 mm


@unittest.skipUnless(shutil.which("socat"), "socat is not installed")
class ServeRtu(unittest.TestCase):
    def test_rtu_over_a_pty_pair_serves_the_same_map(self):
        tmp = tempfile.mkdtemp()
        a, b = os.path.join(tmp, "ttyA"), os.path.join(tmp, "ttyB")
        socat = subprocess.Popen(["socat", f"pty,raw,echo=0,link={a}", f"pty,raw,echo=0,link={b}"])
        try:
            end = time.monotonic() + 5
            while not (os.path.exists(a) and os.path.exists(b)) and time.monotonic() < end:
                time.sleep(0.05)
            serve = subprocess.Popen([BINARY, "serve", "--http", "off", "--modbus-tcp", "off",
                                      "--serial", a],
                                     stderr=subprocess.PIPE, text=True)
            try:
                time.sleep(0.5)
                client = ModbusSerialClient(method="rtu", port=b, baudrate=115200, timeout=1)
                self.assertTrue(client.connect())
                u = Unit(client)
                u.wait(lambda sw: state_of(sw) == "switch_on_disabled", 3, "switch on disabled")
                self.assertLess(abs(u.position_nm() - 100_000_000), 20_000)
                r = client.read_holding_registers(5900, 1, slave=1)
                self.assertEqual(r.exception_code, 2)
                # A broadcast (unit id 0) changes no parameter: valve_null (holding
                # 1400) stays 5 V. Nobody answers a broadcast, so pymodbus reports no reply.
                before = client.read_holding_registers(1400, 2, slave=1).registers
                client.write_registers(1400, [0x409C, 0xCCCD], slave=0)  # 4.9 V, float32
                time.sleep(0.2)
                self.assertEqual(client.read_holding_registers(1400, 2, slave=1).registers, before)
                client.close()
            finally:
                serve.send_signal(signal.SIGTERM)
                serve.communicate(timeout=10)
        finally:
            socat.terminate()
            socat.wait(timeout=5)
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
