#!/usr/bin/python3
"""Force mode (mode -3) over Modbus TCP as a PLC programmer writes it (pymodbus here; any
Modbus master sends the same requests): approach a position, press with a defined force
from the chamber pressures, read the force back, hold it, release and retract.
docs/plc.md "Force mode" explains each step. Against `servopneu serve` on an axis with
pressure sensors and a workpiece (here a spring of 20 N/mm whose force is 0 at 80 mm):

    servopneu serve --set sensor.pressure_sensors=true --set axis.spring_n_per_m=20000 \\
        --set axis.spring_rest_position_m=0.08 &
    docs/examples/plc_force.py [HOST] [PORT]

Exits 0 when the force was reached and held and the axis retracted; 1 on a fault (the
error code says which: 0xFF20 the workpiece is missing, 0xFF21 no pressure sensors) or a
timeout, with the statusword and error code.
"""
import struct
import sys
import time

from pymodbus.client import ModbusTcpClient

HOST = sys.argv[1] if len(sys.argv) > 1 else "127.0.0.1"
PORT = int(sys.argv[2]) if len(sys.argv) > 2 else 1502

# PLC objects (holding 0-17) and status (input 0-13).
CONTROLWORD, MODE, TARGET, PROFILE_VELOCITY = 0, 1, 2, 4
STATUSWORD, POSITION, ERROR_CODE = 0, 2, 8
REACHED, ACK, PRESSING = 1 << 10, 1 << 12, 1 << 14  # bits 10, 12, 14
MODE_PROFILE_POSITION, MODE_FORCE = 1, -3
# Force objects (holding 3600-, parameters) and the force signals (input 234-240).
FORCE = {"target": 3600, "ramp": 3602, "window": 3604, "window_time": 3606, "stroke": 3608}
FORCE_ACTUAL, FORCE_STATUS, FORCE_STROKE = 234, 238, 239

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


def read_input(address, count):
    return client.read_input_registers(address, count, slave=1).registers


def force_n():
    return struct.unpack(">f", struct.pack(">HH", *read_input(FORCE_ACTUAL, 2)))[0]


def status():
    sw, _, hi, lo = read_input(STATUSWORD, 4)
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
    err = read_input(ERROR_CODE, 1)[0]
    sys.exit(f"{what}: statusword {sw:#06x}, error code {err:#06x}, position {pos} nm, "
             f"force {force_n():.1f} N")


def enable():
    write(CONTROLWORD, [0x06])
    wait("ready to switch on", lambda sw: sw & 0x6F == 0x21)
    write(CONTROLWORD, [0x0F])
    wait("operation enabled", lambda sw: sw & 0x6F == 0x27)


# 1. The force objects are parameters: written while not enabled (shutdown, 0x06), saved
#    with holding 100 like every parameter. 200 N, ramped at 1000 N/s, reached within 4 N
#    for 50 ms; the piston may travel 30 mm while pressing, farther means no workpiece.
write(CONTROLWORD, [0x06])
wait("ready to switch on", lambda sw: sw & 0x6F == 0x21)
write(FORCE["target"], f32(200.0))
write(FORCE["ramp"], f32(1000.0))
write(FORCE["window"], f32(4.0))
write(FORCE["window_time"], i32(50))
write(FORCE["stroke"], i32(30_000_000))

# 2. Mode -3, the approach position in holding 2 (80 mm, at 100 mm/s), enable, bit 4 up:
#    bit 12 acknowledges, bit 4 down. The unit moves there with the position law; once
#    there (target reached) the press begins and bit 14 rises: the force loop drives.
write(MODE, [MODE_FORCE & 0xFFFF])
write(TARGET, i32(80_000_000))
write(PROFILE_VELOCITY, i32(100_000))
enable()
write(CONTROLWORD, [0x1F])
wait("press acknowledge", lambda sw: sw & ACK)
write(CONTROLWORD, [0x0F])
sw, pos = wait("pressing (bit 14)", lambda sw: sw & PRESSING)
print(f"pressing from {pos / 1e6:.3f} mm")

# 3. Bit 10: the force is within the window of the set value (after the ramp).
sw, pos = wait("force reached (bit 10)", lambda sw: sw & REACHED and sw & PRESSING)
print(f"force reached: {force_n():.1f} N at {pos / 1e6:.3f} mm")
time.sleep(1.0)
sw, pos = status()
stroke = read_input(FORCE_STROKE, 2)
stroke_nm = (stroke[0] << 16) | stroke[1]
stroke_nm = stroke_nm - (1 << 32) if stroke_nm & 0x80000000 else stroke_nm
print(f"held 1 s: {force_n():.1f} N, status {read_input(FORCE_STATUS, 1)[0]}, "
      f"travel while pressing {stroke_nm / 1e6:.3f} mm, bit 10 {int(bool(sw & REACHED))}")
if not sw & REACHED:
    sys.exit(f"force left its window: statusword {sw:#06x}, force {force_n():.1f} N")

# 4. Release and retract: a mode change ends the press (the position law holds where the
#    piston is), then a Profile Position move back to 75 mm.
write(MODE, [MODE_PROFILE_POSITION])
write(TARGET, i32(75_000_000))
write(CONTROLWORD, [0x1F])
wait("set-point acknowledge", lambda sw: sw & ACK)
write(CONTROLWORD, [0x0F])
sw, pos = wait("retracted", lambda sw: sw & REACHED and not sw & ACK)
print(f"retracted: position {pos / 1e6:.3f} mm, force {force_n():.1f} N")
client.close()
