"""What the end-to-end tests of `servopneu serve` share: starting and stopping the
real-time twin on a free loopback port, the register words of docs/plc.md, the objects by
name from the dictionary's own listing, a PLC's handshakes over any pymodbus client, and a
unittest case that runs serve and connects (only ServeCase imports pymodbus).
"""
import re
import signal
import socket
import struct
import subprocess
import time
import unittest

# Holding registers 0-16 and input registers 0-13 (docs/plc.md "PLC objects").
CONTROLWORD, MODE, TARGET, POS_WINDOW, POS_WINDOW_TIME, FE_WINDOW, FE_TIMEOUT, WATCHDOG = (
    0, 1, 2, 10, 12, 13, 15, 16)
STATUSWORD, POSITION, FOLLOWING_ERROR, ERROR_CODE = 0, 2, 6, 8
TARGET_REACHED, SETPOINT_ACK, LIMIT_ACTIVE = 1 << 10, 1 << 12, 1 << 11
FAULT_BIT = 1 << 3
PARAMETER_COMMAND = 100  # holding 100: 1 = save the parameter set (docs/plc.md)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def words(value):
    value &= 0xFFFFFFFF
    return [value >> 16, value & 0xFFFF]


def signed32(hi, lo):
    v = (hi << 16) | lo
    return v - (1 << 32) if v & 0x80000000 else v


def f32_words(value):
    return list(struct.unpack(">HH", struct.pack(">f", value)))


def f32_of(regs):
    return struct.unpack(">f", struct.pack(">HH", *regs))[0]


def dictionary_objects(binary):
    """name -> (address, type) of every object, from `servopneu objects --markdown` (the
    dictionary's rows), so that no test types an address by hand."""
    out = subprocess.run([binary, "objects", "--markdown"], check=True, capture_output=True,
                         text=True).stdout
    return {m.group(2): (int(m.group(1)), m.group(3))
            for m in re.finditer(r"^\| (\d+)(?:-\d+)? \| `([^`]+)` \| (\w+) \|", out, re.M)}


def state_of(sw):
    if sw & 0x4F == 0x08:
        return "fault"
    if sw & 0x4F == 0x40:
        return "switch_on_disabled"
    return {0x21: "ready_to_switch_on", 0x23: "switched_on", 0x27: "operation_enabled",
            0x07: "quick_stop_active"}.get(sw & 0x6F, "other")


class Serve:
    """`servopneu serve` without the operating window, Modbus TCP on a free loopback port;
    start() returns once the port accepts connections."""

    def __init__(self, binary, extra_args=()):
        self.binary = binary
        self.extra_args = list(extra_args)
        self.port = free_port()
        self.proc = None

    def start(self, timeout_s=10):
        self.proc = subprocess.Popen([self.binary, "serve", "--http", "off",
                                      "--modbus-tcp", f"127.0.0.1:{self.port}", *self.extra_args],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        end = time.monotonic() + timeout_s
        while True:
            try:
                socket.create_connection(("127.0.0.1", self.port), timeout=1).close()
                return self
            except OSError:
                if time.monotonic() > end or self.proc.poll() is not None:
                    self.proc.kill()
                    raise AssertionError("serve did not come up: " + self.proc.communicate()[1])
                time.sleep(0.05)

    def stop(self, timeout_s=10):
        """SIGTERM, then (exit code, stderr)."""
        self.proc.send_signal(signal.SIGTERM)
        _, err = self.proc.communicate(timeout=timeout_s)
        return self.proc.returncode, err


class Unit:
    """A pymodbus client with the PLC's handshakes."""

    def __init__(self, client):
        self.c = client

    def input(self, address, count=1):
        r = self.c.read_input_registers(address, count, slave=1)
        assert not r.isError(), r
        return r.registers

    def holding(self, address, count=1):
        r = self.c.read_holding_registers(address, count, slave=1)
        assert not r.isError(), r
        return r.registers

    def write(self, address, values):
        r = self.c.write_registers(address, values, slave=1)
        assert not r.isError(), (address, values, r)

    def statusword(self):
        return self.input(STATUSWORD)[0]

    def position_nm(self):
        return signed32(*self.input(POSITION, 2))

    def reached_position_nm(self, timeout_s=8):
        """The actual position from the same read that shows target reached (bit 10): the
        unit's promise is that the two agree, not that the piston stays put afterwards."""
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            sw, _, hi, lo = self.input(STATUSWORD, 4)
            if sw & TARGET_REACHED:
                return signed32(hi, lo)
            time.sleep(0.01)
        raise AssertionError(f"target reached never seen; position {self.position_nm()} nm")

    def wait(self, predicate, timeout_s, what):
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            sw = self.statusword()
            if predicate(sw):
                return sw
            time.sleep(0.01)
        raise AssertionError(f"timed out waiting for {what}; statusword 0x{self.statusword():04x}, "
                             f"position {self.position_nm()} nm")

    def disable(self):
        self.write(CONTROLWORD, [0x06])
        self.wait(lambda sw: state_of(sw) == "ready_to_switch_on", 2, "ready to switch on")

    def fault_reset(self):
        """Controlword 0x00 then 0x80 (bit 7's edge), the fault bit cleared, 0x00 again."""
        self.write(CONTROLWORD, [0x00])
        self.write(CONTROLWORD, [0x80])
        self.wait(lambda sw: not sw & FAULT_BIT, 3, "fault cleared")
        self.write(CONTROLWORD, [0x00])

    def save_parameters(self, timeout_s=5):
        """Holding 100 = 1 (disabled), then until the store's verdict: 0 = saved."""
        self.write(PARAMETER_COMMAND, [1])
        end = time.monotonic() + timeout_s
        while self.holding(PARAMETER_COMMAND)[0] != 0 and time.monotonic() < end:
            time.sleep(0.05)
        assert self.holding(PARAMETER_COMMAND)[0] == 0, "save did not finish"

    def enable(self):
        self.write(CONTROLWORD, [0x06])
        self.wait(lambda sw: state_of(sw) == "ready_to_switch_on", 2, "ready to switch on")
        self.write(CONTROLWORD, [0x07])
        self.wait(lambda sw: state_of(sw) == "switched_on", 2, "switched on")
        self.write(CONTROLWORD, [0x0F])
        self.wait(lambda sw: state_of(sw) == "operation_enabled", 2, "operation enabled")

    def send_set_point(self, target_nm, relative=False):
        """The set-point handshake: target, bit 4 (and bit 6 for relative) up, wait for
        bit 12, bit 4 down, wait for bit 12 to clear."""
        self.write(TARGET, words(target_nm))
        self.write(CONTROLWORD, [0x5F if relative else 0x1F])
        self.wait(lambda sw: sw & SETPOINT_ACK, 2, "set-point acknowledge")
        self.write(CONTROLWORD, [0x0F])
        self.wait(lambda sw: not sw & SETPOINT_ACK, 2, "acknowledge cleared")

    def move(self, target_nm, relative=False, wait_reached=True):
        self.send_set_point(target_nm, relative)
        if wait_reached:
            return self.wait(lambda sw: sw & TARGET_REACHED, 8, "target reached")


class ObjectAccess:
    """A unit's objects by their dictionary names (dictionary_objects), each read and
    written in its own type: u16/i16 one register, u32/i32/f32 two, big-endian."""

    WIDE = ("f32", "u32", "i32")

    def __init__(self, unit, objects):
        self.unit = unit
        self.objects = objects

    def address(self, name):
        return self.objects[name][0]

    def _read(self, name, space):
        address, kind = self.objects[name]
        regs = space(address, 2 if kind in self.WIDE else 1)
        if kind == "f32":
            return f32_of(regs)
        if kind == "i32":
            return signed32(*regs)
        if kind == "u32":
            return (regs[0] << 16) | regs[1]
        return regs[0] - (1 << 16) if kind == "i16" and regs[0] & 0x8000 else regs[0]

    def get(self, name):
        """A holding object."""
        return self._read(name, self.unit.holding)

    def input(self, name):
        return self._read(name, self.unit.input)

    def put(self, name, value):
        address, kind = self.objects[name]
        if kind == "f32":
            self.unit.write(address, f32_words(value))
        elif kind in self.WIDE:
            self.unit.write(address, words(int(value)))
        else:
            self.unit.write(address, [int(value) & 0xFFFF])


class ServeCase(unittest.TestCase):
    """A test case that starts `servopneu serve ARGS` and connects a pymodbus client;
    a failed check leaves no serve behind. BINARY is set by the test script."""

    BINARY = None

    def start_serve(self, args):
        from pymodbus.client import ModbusTcpClient
        self.serve = Serve(self.BINARY, args).start()
        self.addCleanup(self.kill_serve, self.serve)
        self.client = ModbusTcpClient("127.0.0.1", port=self.serve.port, timeout=2)
        self.assertTrue(self.client.connect())
        self.unit = Unit(self.client)
        self.objects = ObjectAccess(self.unit, dictionary_objects(self.BINARY))
        self.unit.wait(lambda sw: state_of(sw) == "switch_on_disabled", 5, "switch on disabled")

    @staticmethod
    def kill_serve(serve):
        if serve.proc.poll() is None:
            serve.proc.kill()
            serve.proc.communicate()

    def stop_serve(self):
        self.client.close()
        returncode, err = self.serve.stop()
        self.assertEqual(returncode, 0, err)
