#!/usr/bin/python3
"""Profile Position moves on a unit that drives the four on/off valves (actuator_kind = 1),
over Modbus TCP as a PLC programmer writes it (pymodbus here; any Modbus master sends the
same requests). docs/plc.md "On/off valves" explains each step. Against
`servopneu serve scenarios/robustness/base/onoff_move.toml`:

    docs/examples/plc_onoff.py [HOST] [PORT]

Exits 0 when both moves reached their targets with the valves pulsing and the DAC at its
closed centre; 1 on a fault or a timeout (with the statusword and error code).
"""
import sys
import time

from pymodbus.client import ModbusTcpClient

HOST = sys.argv[1] if len(sys.argv) > 1 else "127.0.0.1"
PORT = int(sys.argv[2]) if len(sys.argv) > 2 else 1502

# PLC objects (holding 0-17), status (input 0-13), the actuator's objects (holding 1440-,
# input 226 dac_code and 233 onoff_mask: bit0 P->A, bit1 A->R, bit2 P->B, bit3 B->R).
CONTROLWORD, TARGET = 0, 2
STATUSWORD, ERROR_CODE = 0, 8
REACHED, ACK = 1 << 10, 1 << 12
ACTUATOR_KIND, DAC_CODE, ONOFF_MASK, DAC_CENTRE = 1440, 226, 233, 32768

client = ModbusTcpClient(HOST, port=PORT, timeout=2)
if not client.connect():
    sys.exit(f"no unit at {HOST}:{PORT}")


def write(address, values):
    r = client.write_registers(address, values, slave=1)
    if r.isError():
        sys.exit(f"write {address} {values}: {r}")


def status():
    sw, _, hi, lo = client.read_input_registers(STATUSWORD, 4, slave=1).registers
    pos = (hi << 16) | lo
    return sw, pos - (1 << 32) if pos & 0x80000000 else pos


def fail(what):
    sw, pos = status()
    err = client.read_input_registers(ERROR_CODE, 1, slave=1).registers[0]
    sys.exit(f"{what}: statusword {sw:#06x}, error code {err:#06x}, position {pos} nm")


def wait(what, predicate, timeout_s=10):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        sw, pos = status()
        if predicate(sw):
            return sw, pos
        if sw & 0x08:
            break
        time.sleep(0.01)
    fail(what)


def i32(value):
    value &= 0xFFFFFFFF
    return [value >> 16, value & 0xFFFF]


# 1. The unit drives the on/off valves: actuator_kind (holding 1440, i32) reads 1. It is a
#    parameter (written disabled, saved with holding 100) and must match the valves fitted.
hi, lo = client.read_holding_registers(ACTUATOR_KIND, 2, slave=1).registers
if (hi << 16 | lo) != 1:
    sys.exit(f"actuator_kind is {hi << 16 | lo}: this unit drives the proportional valve")

# 2. Enable, as for any axis.
write(CONTROLWORD, [0x06])
wait("ready to switch on", lambda sw: sw & 0x6F == 0x21)
write(CONTROLWORD, [0x0F])
_, start_nm = wait("operation enabled", lambda sw: sw & 0x6F == 0x27)

# 3. Two moves with the set-point handshake, exactly as with the proportional valve; while
#    they run, the valve states pulse (input 233) and the DAC stays at its centre.
for target_nm in (start_nm + 10_000_000, start_nm):
    write(TARGET, i32(target_nm))
    write(CONTROLWORD, [0x1F])
    wait("set-point acknowledge", lambda sw: sw & ACK)
    write(CONTROLWORD, [0x0F])
    masks = set()
    end = time.monotonic() + 10
    while True:
        dac, *_, mask = client.read_input_registers(DAC_CODE, ONOFF_MASK - DAC_CODE + 1,
                                                    slave=1).registers
        masks.add(mask)
        if dac != DAC_CENTRE:
            fail(f"the DAC left its closed centre ({dac})")
        sw, pos = status()
        if sw & REACHED and not sw & ACK:
            break
        if sw & 0x08 or time.monotonic() > end:
            fail(f"move to {target_nm} nm")
    opened = sorted(m for m in masks if m)
    print(f"target reached: {pos / 1e6:.3f} mm (target {target_nm / 1e6:.3f} mm); "
          f"valve states seen {opened}")
    if not opened:
        fail("the valves never opened")

# 4. Disable: the safe state closes all four valves.
write(CONTROLWORD, [0x06])
wait("ready to switch on", lambda sw: sw & 0x6F == 0x21)
mask = client.read_input_registers(ONOFF_MASK, 1, slave=1).registers[0]
print(f"disabled: valve states {mask:#06b}")
sys.exit(0 if mask == 0 else f"valves left open: {mask:#06b}")
