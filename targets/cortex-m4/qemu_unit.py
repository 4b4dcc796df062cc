#!/usr/bin/python3
"""The unit image (main_unit.cpp) under qemu-system-arm (netduinoplus2), its USART1 a pty
on the host for a PLC speaking Modbus RTU, its USART2 a Unix socket for the twin's end
of the lockstep sensor link (rtu_twin_bridge). Two checks:

  parameters  mbpoll and pymodbus (RTU, 19200 8N2, slave 1: a pty refuses parity) on the pty: read the
              statusword, enable, set a parameter (refused while enabled: exception 03),
              persist it (holding 100 = 1), factory defaults (3), load it back (2).
  move        a PLC (pymodbus RTU) enables and moves the twin's axis 100 -> 150 mm through
              the image until target reached (statusword bit 10); the image's per-tick
              output is compared with the host build of the same unit fed the same readings.

  figures     the move again under -icount shift=0 (1 ns of virtual time per instruction,
              so the image's SysTick cycles * 1000 / 168 are its instructions): instructions
              per tick of the full unit and per served Modbus frame. icount runs the polling
              image slowly (a Modbus request takes about a second), so the PLC polls gently.

Each prints the image's figures (stack high-water, SysTick cycles). Exit 0 when every
check holds. The image for parameters/move is built with -DRTU_TIMING_BAUD=1200 (qemu
passes pty bytes with main-loop latency, main_unit.cpp), for figures with the 19200-baud
timing (under icount those gaps are microseconds of virtual time).

usage: qemu_unit.py parameters|move|figures IMAGE.elf BRIDGE OUT_DIR
"""
import json
import os
import re
import subprocess
import sys
import time
import tty

from pymodbus.client import ModbusSerialClient
from pymodbus.pdu import ExceptionResponse

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../tests/e2e"))
from serve_harness import SETPOINT_ACK, TARGET_REACHED, Unit, signed32, state_of, words  # noqa: E402

MAX_VELOCITY = 1008  # holding 1008-1009, i32 um/s (docs/plc.md)
PARAM_COMMAND = 100
CPU_HZ = 168e6
TICK_BUDGET_CYCLES = 336000  # 2 ms at 168 MHz


class Repeating:
    """The pymodbus client, repeating a request that got no (decodable) reply, as a PLC
    does, up to five times; exception replies are answers and are returned. Under qemu the
    first exchange after the pty was opened anew is now and then lost."""

    def __init__(self, client):
        self.client = client
        self.repeats = 0

    def __getattr__(self, name):
        fn = getattr(self.client, name)
        if name not in ("read_input_registers", "read_holding_registers", "write_registers"):
            return fn

        def call(*args, **kwargs):
            for _ in range(5):
                r = fn(*args, **kwargs)
                if isinstance(r, ExceptionResponse) or not r.isError():
                    return r
                self.repeats += 1
            return r
        return call


def start_qemu(image, out, icount):
    sock = os.path.join(out, "twin.sock")
    for f in (sock, os.path.join(out, "semihosting.txt")):
        if os.path.exists(f):
            os.remove(f)
    cmd = ["qemu-system-arm", "-M", "netduinoplus2", "-nographic", "-monitor", "none",
           *(["-icount", "shift=0"] if icount else []),
           "-chardev", "pty,id=plc", "-serial", "chardev:plc",
           "-chardev", f"socket,id=twin,path={sock},server=on,wait=off",
           "-serial", "chardev:twin",
           "-chardev", f"file,id=semihosting,path={out}/semihosting.txt",
           "-semihosting-config", "enable=on,target=native,chardev=semihosting",
           "-kernel", image]
    qemu = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    line = qemu.stdout.readline()
    m = re.search(r"(/dev/pts/\d+)", line)
    if not m:
        qemu.kill()
        raise SystemExit(f"qemu_unit: no pty in qemu's first line: {line!r}")
    # qemu drops what the UART sends while no one has the pty open, and notices an opened
    # pty only on a 1 s timer: hold it open from here on, so that no reply is lost between
    # mbpoll's runs, and give qemu that second.
    # Raw at once: a fresh pty echoes, and the echo of a reply would reach the slave as bytes.
    hold = os.open(m.group(1), os.O_RDWR | os.O_NOCTTY)
    tty.setraw(hold)
    time.sleep(1.5)
    return qemu, m.group(1), sock, hold


def mbpoll(pty, *args, values=(), client=None):
    """mbpoll on the pty: reads once, or writes `values` (they follow the device). The
    pymodbus client, if given, lets go of the pty meanwhile: one master on the line."""
    if client is not None:
        client.close()
    try:
        return run_mbpoll(pty, *args, values=values)
    finally:
        if client is not None:
            assert client.connect()


def run_mbpoll(pty, *args, values=()):
    cmd = ["mbpoll", "-m", "rtu", "-b", "19200", "-P", "none", "-d", "8", "-s", "2",
           "-a", "1", "-0", "-1", "-o", "2", *args, pty, *map(str, values)]
    # mbpoll does not repeat a request; a PLC does (pymodbus: retries=3). Under qemu a
    # reply is now and then lost while mbpoll reconfigures the freshly opened pty.
    for attempt in range(3):
        out = subprocess.run(cmd, capture_output=True, text=True, timeout=30)
        if out.returncode == 0:
            return out.stdout
        print(f"qemu_unit: mbpoll attempt {attempt + 1} failed: "
              f"{(out.stdout + out.stderr).strip().splitlines()[-1:]}")
    raise AssertionError(f"{' '.join(cmd)}: exit {out.returncode}\n{out.stdout}{out.stderr}")


def mbpoll_value(text, ref):
    m = re.search(r"^\[%d\]:\s*(-?\d+)" % ref, text, re.M)
    assert m, text
    return int(m.group(1))


def check_parameters(pty, client):
    u = Unit(client)
    wait_for(u, lambda s: state_of(s) == "switch_on_disabled", "the first ticks")
    # mbpoll reads the statusword (input 0) and the position (input 2-3, i32).
    sw = mbpoll_value(mbpoll(pty, "-t", "3", "-r", "0", "-c", "1", client=client), 0)
    assert state_of(sw) == "switch_on_disabled", f"statusword 0x{sw:04x}"
    pos = mbpoll_value(mbpoll(pty, "-t", "3:int", "-B", "-r", "2", "-c", "1", client=client), 2)
    assert abs(pos - 100_000_000) < 20_000, pos
    print(f"qemu_unit: mbpoll: statusword 0x{sw:04x}, position {pos} nm")
    # A parameter: pymodbus writes it, mbpoll reads it back.
    default = signed32(*u.holding(MAX_VELOCITY, 2))
    u.write(MAX_VELOCITY, words(200_000))
    assert mbpoll_value(mbpoll(pty, "-t", "4:int", "-B", "-r", str(MAX_VELOCITY), "-c", "1",
                               client=client), MAX_VELOCITY) == 200_000
    # Out of range (1 .. 5000000): exception 03, the value stays.
    r = client.write_registers(MAX_VELOCITY, words(0), slave=1)
    assert r.isError() and getattr(r, "exception_code", None) == 3, r
    # Persist, overwrite with the defaults, load back.
    u.write(PARAM_COMMAND, [1])
    wait_command(u)
    u.write(PARAM_COMMAND, [3])
    wait_command(u)
    assert signed32(*u.holding(MAX_VELOCITY, 2)) == default
    u.write(PARAM_COMMAND, [2])
    wait_command(u)
    assert signed32(*u.holding(MAX_VELOCITY, 2)) == 200_000
    print(f"qemu_unit: max_velocity {default} -> 200000 um/s, saved, defaults, loaded back")
    # mbpoll enables (controlword 6, 7, 15); parameters are then refused (03).
    for cw, state in ((6, "ready_to_switch_on"), (7, "switched_on"), (15, "operation_enabled")):
        mbpoll(pty, "-t", "4", "-r", "0", values=[cw], client=client)
        wait_for(u, lambda s, want=state: state_of(s) == want, state)
    r = client.write_registers(MAX_VELOCITY, words(250_000), slave=1)
    assert r.isError() and getattr(r, "exception_code", None) == 3, r
    print(f"qemu_unit: enabled by mbpoll, statusword 0x{u.statusword():04x}")


def answering(client, timeout_s=60):
    """Waits until the slave answers at all (qemu boots, the twin connects and ticks)."""
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if not client.read_input_registers(0, 1, slave=1).isError():
            return
    raise AssertionError(f"the image did not answer on the pty within {timeout_s} s")


def wait_command(u):
    end = time.monotonic() + 10
    while time.monotonic() < end:
        status = u.holding(PARAM_COMMAND)[0]
        if status == 0:
            return
        assert status & 0x0200 == 0, f"holding 100 reports failure 0x{status:04x}"
        time.sleep(0.02)
    raise AssertionError("holding 100 never returned to idle")


def wait_for(u, predicate, what, timeout_s=120):
    """Lockstep under qemu runs some 70 ticks (0.14 s of the twin) per second of wall clock;
    under icount a request takes about a second: poll gently, wait long."""
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        sw = u.statusword()
        if predicate(sw):
            return sw
        time.sleep(0.2)
    raise AssertionError(f"timed out waiting for {what}; statusword 0x{u.statusword():04x}")


def check_move(client):
    u = Unit(client)
    wait_for(u, lambda s: state_of(s) == "switch_on_disabled", "switch on disabled")
    for cw, state in ((6, "ready_to_switch_on"), (7, "switched_on"), (15, "operation_enabled")):
        u.write(0, [cw])
        wait_for(u, lambda s, want=state: state_of(s) == want, state)
    u.write(2, words(150_000_000))
    u.write(0, [0x1F])
    wait_for(u, lambda s: s & SETPOINT_ACK, "set-point acknowledge")
    u.write(0, [0x0F])
    # The statusword and the position from one read (input 0-3), as a PLC latches them: the
    # unit promises that they agree when bit 10 rises. A position read by a second request
    # comes some ticks later and may see the piston after a lurch (CI saw 149.64 mm once).
    end = time.monotonic() + 120
    while True:
        sw, _, hi, lo = u.input(0, 4)
        if not sw & SETPOINT_ACK and sw & TARGET_REACHED:
            break
        assert time.monotonic() < end, f"timed out waiting for target reached; statusword 0x{sw:04x}"
        time.sleep(0.2)
    pos = signed32(hi, lo)
    window_nm = signed32(*u.holding(10, 2))
    assert abs(pos - 150_000_000) <= window_nm, (pos, window_nm)
    print(f"qemu_unit: move 100 -> 150 mm: target reached, statusword 0x{sw:04x}, "
          f"position {pos} nm")
    return pos


def main():
    mode, image, bridge, out = sys.argv[1:5]
    os.makedirs(out, exist_ok=True)
    stop = os.path.join(out, "stop")
    if os.path.exists(stop):
        os.remove(stop)
    qemu, pty, sock, hold = start_qemu(image, out, icount=mode == "figures")
    bridge_proc = None
    ok = False
    try:
        bridge_proc = subprocess.Popen([bridge, sock, os.path.join(out, "trace.csv"), stop],
                                       stdout=subprocess.PIPE, text=True)
        client = ModbusSerialClient(port=pty, baudrate=19200, parity="N", stopbits=2, bytesize=8,
                                    timeout=5 if mode == "figures" else 2, retries=3,
                                    retry_on_empty=True)
        assert client.connect(), f"cannot open {pty}"
        client = Repeating(client)
        answering(client)
        started = time.monotonic()
        if mode == "parameters":
            check_parameters(pty, client)
        else:
            check_move(client)
        client.close()
        print(f"qemu_unit: requests repeated after no reply: {client.repeats}")
        plc_s = time.monotonic() - started
        open(stop, "w").close()
        summary_line, _ = bridge_proc.communicate(timeout=120)
        assert bridge_proc.returncode == 0, f"bridge exit {bridge_proc.returncode}"
        summary = json.loads(summary_line.strip().splitlines()[-1])
        summary["plc_s"] = plc_s
        with open(os.path.join(out, "summary.json"), "w") as f:
            json.dump(summary, f, indent=1)
        report(summary, mode == "figures")
        ok = judge(mode, summary)
        qemu.wait(timeout=30)
        if qemu.returncode != 0:
            print(f"qemu_unit: qemu exit {qemu.returncode} (the image's exit through semihosting)")
            ok = False
    finally:
        os.close(hold)
        for p in (bridge_proc, qemu):
            if p is not None and p.poll() is None:
                p.kill()
    print("qemu_unit: " + ("PASSED" if ok else "FAILED"))
    return 0 if ok else 1


def report(s, icount):
    img = s["image"]
    ins = lambda cycles: cycles * 1e9 / CPU_HZ  # noqa: E731  1 ns per instruction
    print(f"qemu_unit: {s['ticks']} ticks in lockstep ({s['wall_s']:.1f} s wall); host build "
          f"agrees on the DAC code in {s['dac_equal']}, statusword in {s['statusword_equal']}, "
          f"valve command bit for bit in {s['u_bit_identical']}; max |du| {s['max_abs_du']:.3g}")
    if not icount:
        print(f"qemu_unit: image: stack high-water {img['stack_high_water_bytes']} bytes; "
              f"frames served {img['frames_served']}, CRC errors {img['crc_errors']}, "
              f"gaps {img['gap_errors']} (instructions: the figures run, under icount)")
        return
    print(f"qemu_unit: image: stack high-water {img['stack_high_water_bytes']} bytes; "
          f"instructions per tick mean {ins(img['tick_cycles_mean']):.0f}, "
          f"worst {ins(img['tick_cycles_max']):.0f} "
          f"({ins(img['tick_cycles_max']) / TICK_BUDGET_CYCLES * 100:.2f} % of 2 ms at 168 MHz "
          f"at one cycle per instruction); worst served Modbus frame "
          f"{ins(img['serve_cycles_max']):.0f}; frames served {img['frames_served']}, "
          f"CRC errors {img['crc_errors']}")


def judge(mode, s):
    ok = True
    img = s["image"]
    if img["ticks"] != s["ticks"] or s["link_errors"] != 0:
        print(f"qemu_unit: link: image ticked {img['ticks']} of {s['ticks']}, "
              f"{s['link_errors']} bad frames")
        ok = False
    # A frame qemu split with a long pause under load fails its CRC and is not answered;
    # the master repeats it (Repeating). The CRC check itself: the host tests.
    if img["frames_served"] == 0:
        print("qemu_unit: RTU: no frame served")
        ok = False
    if mode in ("move", "figures"):
        # The same code on the same readings: the same statusword and DAC code every tick.
        if s["statusword_equal"] != s["ticks"] or s["dac_equal"] != s["ticks"]:
            print("qemu_unit: the image and the host build of the unit disagree (trace.csv)")
            ok = False
        if s["target_reached_ticks"] == 0:
            print("qemu_unit: the image never reported target reached after the set-point")
            ok = False
    return ok


if __name__ == "__main__":
    sys.exit(main())
