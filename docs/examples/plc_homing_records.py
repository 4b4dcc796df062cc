#!/usr/bin/python3
"""Homing to the fixed stop, an absolute move and a chain of three position records, over
Modbus TCP as a PLC programmer writes it (pymodbus here; any Modbus master sends the same
requests). docs/plc.md "Homing" and "Position records" explain each step. Against
`servopneu serve`:

    docs/examples/plc_homing_records.py [HOST] [PORT]

Exits 0 when the unit is homed, the absolute move and the chain have reached their
targets; 1 on a fault, a homing error or a timeout (with the statusword and error code).
"""
import struct
import sys
import time

from pymodbus.client import ModbusTcpClient

HOST = sys.argv[1] if len(sys.argv) > 1 else "127.0.0.1"
PORT = int(sys.argv[2]) if len(sys.argv) > 2 else 1502

# PLC objects (holding 0-17) and status (input 0-13).
CONTROLWORD, MODE, TARGET, RECORD_NUMBER, PARAMETER_COMMAND = 0, 1, 2, 17, 100
STATUSWORD, POSITION, ERROR_CODE = 0, 2, 8
REACHED, ATTAINED, ERROR = 1 << 10, 1 << 12, 1 << 13  # bits 10, 12, 13
MODE_PROFILE_POSITION, MODE_HOMING, MODE_RECORDS = 1, 6, -2
# Homing objects (holding 3500-) and the records (holding 4000 + 24 (n - 1) + 2 field).
HOMING = {"method": 3500, "offset": 3502, "search_velocity": 3504, "acceleration": 3506,
          "stop_command": 3508, "stop_time": 3512}
FIELDS = ["target", "relative", "velocity", "acceleration", "deceleration", "dwell", "next",
          "condition", "condition_value", "mode"]

client = ModbusTcpClient(HOST, port=PORT, timeout=2)
if not client.connect():
    sys.exit(f"no unit at {HOST}:{PORT}")


def write(address, values):
    r = client.write_registers(address, values, slave=1)
    if r.isError():
        sys.exit(f"write {address} {values}: {r}")


def i32(value):
    value &= 0xFFFFFFFF
    return [value >> 16, value & 0xFFFF]


def f32(value):
    return list(struct.unpack(">HH", struct.pack(">f", value)))


def status():
    sw, _, hi, lo = client.read_input_registers(STATUSWORD, 4, slave=1).registers
    pos = (hi << 16) | lo
    return sw, pos - (1 << 32) if pos & 0x80000000 else pos


def wait(what, predicate, timeout_s=20):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        sw, pos = status()
        if predicate(sw):
            return sw, pos
        if sw & 0x08:
            break
        time.sleep(0.01)
    sw, pos = status()
    err = client.read_input_registers(ERROR_CODE, 1, slave=1).registers[0]
    sys.exit(f"{what}: statusword {sw:#06x}, error code {err:#06x}, position {pos} nm")


def enable():
    write(CONTROLWORD, [0x06])
    wait("ready to switch on", lambda sw: sw & 0x6F == 0x21)
    write(CONTROLWORD, [0x0F])
    wait("operation enabled", lambda sw: sw & 0x6F == 0x27)


# 1. Homing objects and records are parameters: written while not enabled, saved with
#    holding 100. Home at the retracted fixed stop (method -17), which becomes 0 mm, at
#    30 mm/s with the valve command bounded at 0.3.
write(CONTROLWORD, [0x06])
wait("ready to switch on", lambda sw: sw & 0x6F == 0x21)
write(HOMING["method"], i32(-17))
write(HOMING["offset"], i32(0))
write(HOMING["search_velocity"], i32(30_000))
write(HOMING["stop_command"], f32(0.3))
# Three records: 1 to 60 mm (motion complete, then 2), 2 by +40 mm relative at 50 mm/s
# (then 3 after a dwell of 200 ms), 3 back to 30 mm (the chain ends).
records = {1: {"target": 60_000_000, "next": 2},
           2: {"target": 40_000_000, "relative": 1, "velocity": 50_000, "dwell": 200, "next": 3},
           3: {"target": 30_000_000}}
for number, fields in records.items():
    base = 4000 + 24 * (number - 1)
    values = []
    for name in FIELDS:
        values += i32(fields.get(name, 0))
    write(base, values)  # the record's ten objects in one write

# 2. Homing: mode 6, enable, controlword bit 4 up starts it (and must stay up: its falling
#    edge interrupts); wait for bit 12 (homing attained) or 13 (homing error).
write(MODE, [MODE_HOMING])
enable()
write(CONTROLWORD, [0x1F])
sw, pos = wait("homing", lambda sw: sw & (ATTAINED | ERROR))
write(CONTROLWORD, [0x0F])
if sw & ERROR:
    sys.exit(f"homing error: statusword {sw:#06x}")
print(f"homed: position {pos / 1e6:.3f} mm")

# 3. An absolute move in Profile Position (mode 1): target, bit 4 up, bit 12, bit 4 down.
write(MODE, [MODE_PROFILE_POSITION])
write(TARGET, i32(100_000_000))
write(CONTROLWORD, [0x1F])
wait("set-point acknowledge", lambda sw: sw & ATTAINED)
write(CONTROLWORD, [0x0F])
sw, pos = wait("target reached", lambda sw: sw & REACHED and not sw & ATTAINED)
print(f"absolute move: position {pos / 1e6:.3f} mm")

# 4. The chain: mode -2, record number 1 in holding 17, bit 4 up (bit 12 acknowledges),
#    bit 4 down; bit 10 rises when the last record's move has reached its target.
write(MODE, [MODE_RECORDS & 0xFFFF])
write(RECORD_NUMBER, [1])
write(CONTROLWORD, [0x1F])
wait("record start acknowledge", lambda sw: sw & ATTAINED)
write(CONTROLWORD, [0x0F])
sw, pos = wait("chain done", lambda sw: sw & REACHED and not sw & ATTAINED, 30)
if sw & ERROR:
    sys.exit(f"record error: statusword {sw:#06x}")
print(f"chain done: position {pos / 1e6:.3f} mm")
client.close()
