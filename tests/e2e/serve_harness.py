"""What the end-to-end tests of `servopneu serve` share: starting and stopping the
real-time twin on a free loopback port, the register words of docs/plc.md, and a PLC's
handshakes over any pymodbus client (the module itself needs no pymodbus).
"""
import signal
import socket
import subprocess
import time

# Holding registers 0-16 and input registers 0-13 (docs/plc.md "PLC objects").
CONTROLWORD, MODE, TARGET, POS_WINDOW, POS_WINDOW_TIME, FE_WINDOW, FE_TIMEOUT, WATCHDOG = (
    0, 1, 2, 10, 12, 13, 15, 16)
STATUSWORD, POSITION, FOLLOWING_ERROR, ERROR_CODE = 0, 2, 6, 8
TARGET_REACHED, SETPOINT_ACK, LIMIT_ACTIVE = 1 << 10, 1 << 12, 1 << 11
FAULT_BIT = 1 << 3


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
