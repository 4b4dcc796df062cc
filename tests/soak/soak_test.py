#!/usr/bin/python3
"""Soak and fault injection of `servopneu serve`, loopback only, bounded in time.

usage: soak_test.py SERVOPNEU_BINARY [--seconds 600] [--seed 1]

One run, in phases, each a lifetime of the server on the same --params file (the server
is stopped with SIGTERM at the end of a phase so that --stats-json holds that phase's tick
figures): idle; Modbus load (4 clients, one of them the PLC moving the axis, 2 SSE page
streams); hostile traffic (malformed Modbus frames, oversized HTTP posts, a wrong Host
header) on top of that load; fault injection at seeded random times (watchdog timeouts
of a PLC that stops, quick stop, fault reset cycles, kill -9 during a parameter save and
a restart that must find the old or the new set). Prints the figures; exits 1 when a
fault did not reach the safe state, a parameter set was found torn, the server died or
stopped ticking, or hostile HTTP was accepted. Deadlines are printed, not judged (the
machine may be shared).
"""
import argparse
import http.client
import json
import os
import random
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "e2e"))
from serve_harness import (CONTROLWORD, ERROR_CODE, STATUSWORD, WATCHDOG,  # noqa: E402
                           Unit, free_port, state_of, words)
from pymodbus.client import ModbusTcpClient  # noqa: E402
from pymodbus.exceptions import ConnectionException  # noqa: E402

STATUS_FAULT = 1 << 3
VALVE_MV = 11                  # input 11: the DAC's output around 5 V, mV (docs/plc.md)
STORE_COMMAND = 100            # holding 100: 1 = save
UNIT_HEALTH = 100              # input 100-117
# max_velocity, max_acceleration, quick_stop_deceleration: three i32 objects of the unit
# block (holding 1008-1013, docs/plc.md). Two sets that differ in every object: a torn
# file would mix them (or fail its CRC).
PARAM_ROWS_ADDRESS = 1008
PARAM_SETS = ([300_000, 3_000_000, 10_000_000], [250_000, 2_500_000, 9_000_000])
WATCHDOG_MS = 100


def param_words(values):
    return [w for v in values for w in words(v)]


def u32(hi, lo):
    return (hi << 16) | lo


def rss_kb(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return 0


class MonitorUnit(Unit):
    """The soak's own connection. It is idle during a phase, so the server may have closed
    it (--modbus-idle-timeout, 60 s by default, is part of what is soaked); it reconnects
    once, as a PLC would, and counts it."""

    def __init__(self, client):
        super().__init__(client)
        self.reconnects = 0

    def _again(self, call, *args):
        try:
            return call(self, *args)
        except ConnectionException:
            self.c.close()
            if not self.c.connect():
                raise
            self.reconnects += 1
            return call(self, *args)

    def input(self, *args):
        return self._again(Unit.input, *args)

    def holding(self, *args):
        return self._again(Unit.holding, *args)

    def write(self, *args):
        return self._again(Unit.write, *args)


class Server:
    """One lifetime of `servopneu serve` on fresh loopback ports."""

    def __init__(self, binary, params_file, stats_file):
        self.modbus_port = free_port()
        self.http_port = free_port()
        self.stats_file = stats_file
        self.proc = subprocess.Popen(
            [binary, "serve", "--modbus-tcp", f"127.0.0.1:{self.modbus_port}",
             "--http", f"127.0.0.1:{self.http_port}", "--params", params_file,
             "--modbus-clients", "16", "--stats-json", stats_file],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.client = self.connect()
        self.unit = MonitorUnit(self.client)
        self.rss_start_kb = rss_kb(self.proc.pid)

    def connect(self, timeout_s=10):
        client = ModbusTcpClient("127.0.0.1", port=self.modbus_port, timeout=2)
        end = time.monotonic() + timeout_s
        while not client.connect():
            if time.monotonic() > end or self.proc.poll() is not None:
                raise RuntimeError("serve did not come up: " + self.proc.stderr.read())
            time.sleep(0.05)
        return client

    def alive(self):
        return self.proc.poll() is None

    def stop(self):
        """SIGTERM; returns the tick figures of --stats-json."""
        self.client.close()
        rss_end = rss_kb(self.proc.pid)
        self.proc.send_signal(signal.SIGTERM)
        _, err = self.proc.communicate(timeout=20)
        if self.proc.returncode != 0:
            raise RuntimeError(f"serve exited {self.proc.returncode}: {err}")
        with open(self.stats_file) as f:
            stats = json.load(f)
        stats["rss_start_kb"], stats["rss_end_kb"] = self.rss_start_kb, rss_end
        stats["monitor_reconnects_after_idle"] = self.unit.reconnects
        return stats

    def kill(self):
        self.client.close()
        self.proc.kill()
        self.proc.wait(timeout=10)


class Load:
    """Modbus clients and SSE streams running until stop(); counts what they got."""

    def __init__(self, server, modbus_clients=4, streams=2, plc_moves=True):
        self.server = server
        self.stop_event = threading.Event()
        self.lock = threading.Lock()
        self.requests = 0
        self.errors = []
        self.sse_bytes = 0
        self.threads = [threading.Thread(target=self.reader, args=(i,), daemon=True)
                        for i in range(modbus_clients - (1 if plc_moves else 0))]
        if plc_moves:
            self.threads.append(threading.Thread(target=self.plc, daemon=True))
        self.threads += [threading.Thread(target=self.stream, daemon=True) for _ in range(streams)]
        for t in self.threads:
            t.start()

    def count(self, n=1):
        with self.lock:
            self.requests += n

    def fail(self, what):
        with self.lock:
            self.errors.append(what)

    def reader(self, index):
        client = self.server.connect()
        try:
            while not self.stop_event.is_set():
                r = client.read_input_registers(0, 12, slave=1)
                health = client.read_input_registers(UNIT_HEALTH, 18, slave=1)
                h = client.read_holding_registers(0, 17, slave=1)
                for reply in (r, health, h):
                    if reply.isError():
                        self.fail(f"reader {index}: {reply}")
                self.count(3)
                time.sleep(0.002)
        finally:
            client.close()

    def plc(self):
        """The PLC: enables the axis and moves it between two targets, feeding the watchdog."""
        client = self.server.connect()
        unit = Unit(client)
        try:
            unit.enable()
            target = 80_000_000
            while not self.stop_event.is_set():
                target = 120_000_000 if target == 80_000_000 else 80_000_000
                unit.move(target, wait_reached=False)
                end = time.monotonic() + 1.0
                while time.monotonic() < end and not self.stop_event.is_set():
                    unit.statusword()
                    self.count()
                    time.sleep(0.005)
                self.count(4)
            unit.write(CONTROLWORD, [0x06])
        except Exception as e:  # noqa: BLE001 - reported as a figure and a failure
            self.fail(f"plc: {e}")
        finally:
            client.close()

    def stream(self):
        try:
            # The web server may come up a little after the Modbus port answers.
            end = time.monotonic() + 5
            while True:
                conn = http.client.HTTPConnection("127.0.0.1", self.server.http_port, timeout=5)
                try:
                    conn.request("GET", "/api/stream")
                    break
                except ConnectionRefusedError:
                    conn.close()
                    if time.monotonic() > end:
                        raise
                    time.sleep(0.05)
            resp = conn.getresponse()
            if resp.status != 200:
                self.fail(f"stream: HTTP {resp.status}")
                return
            while not self.stop_event.is_set():
                chunk = resp.read1(65536)
                if not chunk:
                    self.fail("stream ended")
                    return
                with self.lock:
                    self.sse_bytes += len(chunk)
            conn.close()
        except OSError as e:
            self.fail(f"stream: {e}")

    def stop(self):
        self.stop_event.set()
        for t in self.threads:
            t.join(timeout=10)


def hostile_modbus(port, rng):
    """A malformed Modbus/TCP frame; returns what the server did (reply, closed, silent)."""
    frames = [
        b"\x00\x01\x00\x00\xff\xff\x01\x03",                      # length 65535, no body
        b"\x00\x01\x00\x07\x00\x06\x01\x03\x00\x00\x00\x01",      # protocol id 7
        b"\x00\x01\x00\x00\x00\x06\x01\x03\x00",                  # truncated
        b"\x00\x01\x00\x00\x00\x02\x01\x99",                      # unknown function
        b"\x00\x01\x00\x00\x00\x06\x01\x03\xff\xff\x00\x7d",      # 125 regs at 65535
        bytes(rng.getrandbits(8) for _ in range(rng.randint(1, 300))),
    ]
    frame = rng.choice(frames)
    with socket.create_connection(("127.0.0.1", port), timeout=0.5) as s:
        s.sendall(frame)
        try:
            return "reply" if s.recv(512) else "closed"
        except socket.timeout:
            return "silent"
        except ConnectionResetError:
            return "closed"


def hostile_http(port, rng):
    """An oversized POST or a wrong Host; returns (kind, status or 'closed')."""
    kind = rng.choice(["oversized", "wrong_host"])
    s = socket.create_connection(("127.0.0.1", port), timeout=2)
    try:
        if kind == "wrong_host":
            s.sendall(b"GET /api/state HTTP/1.1\r\nHost: evil.example\r\nConnection: close\r\n\r\n")
        else:
            length = 64 << 20
            s.sendall(f"POST /api/parameters HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n"
                      f"Content-Type: application/json\r\nContent-Length: {length}\r\n"
                      f"Connection: close\r\n\r\n".encode())
            chunk = b"{" + b" " * 65535
            try:
                for _ in range(64):  # at most 4 MB of the announced 64 MB
                    s.sendall(chunk)
            except OSError:
                pass
        try:
            head = s.recv(64).decode(errors="replace")
        except OSError:
            return kind, "closed"
        return kind, head.split(" ")[1] if head.startswith("HTTP/") else "closed"
    finally:
        s.close()


def read_safety(unit):
    """Statusword, error code and input 11 from one reply."""
    regs = unit.input(0, 12)
    mv = regs[VALVE_MV] - 65536 if regs[VALVE_MV] & 0x8000 else regs[VALVE_MV]
    return regs[STATUSWORD], regs[ERROR_CODE], mv


def unit_health(unit):
    r = unit.input(UNIT_HEALTH, 14)
    return {"worst_jitter_us": u32(r[6], r[7]), "missed_deadlines": u32(r[8], r[9]),
            "exec_max_us": u32(r[12], r[13])}


class Figures:
    def __init__(self):
        self.requests = 0
        self.faults = {}          # kind -> [injected, reached safe state]
        self.param_sets = [0, 0]  # [checked, intact]
        self.problems = []
        self.phases = {}

    def fault(self, kind, safe):
        entry = self.faults.setdefault(kind, [0, 0])
        entry[0] += 1
        entry[1] += 1 if safe else 0
        if not safe:
            self.problems.append(f"{kind}: safe state not reached")


def wait_for_fault_safe(unit, safe_mv, timeout_s):
    """Polls until the fault bit shows; the same reply must show the safe valve output."""
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        sw, code, mv = read_safety(unit)
        if sw & STATUS_FAULT:
            return code, abs(mv - safe_mv) <= 1
        time.sleep(0.002)
    return None, False


def reset_fault(unit):
    unit.write(CONTROLWORD, [0x00])
    unit.write(CONTROLWORD, [0x80])
    unit.wait(lambda sw: state_of(sw) == "switch_on_disabled", 2, "switch on disabled after reset")
    unit.write(CONTROLWORD, [0x00])


def recover(unit):
    """Back to Switch on disabled after an injection that went wrong."""
    unit.write(WATCHDOG, [0])
    unit.write(CONTROLWORD, [0x00])
    if state_of(unit.statusword()) == "fault":
        unit.write(CONTROLWORD, [0x80])
        time.sleep(0.05)
        unit.write(CONTROLWORD, [0x00])


def inject_watchdog(server, figures, safe_mv):
    """A PLC that enables with the watchdog armed and then stops talking."""
    plc = server.connect()
    u = Unit(plc)
    u.write(WATCHDOG, [WATCHDOG_MS])
    u.enable()
    plc.close()  # silence
    time.sleep(WATCHDOG_MS / 1000 + 0.6)  # the timeout, then the quick-stop ramp
    code, safe = wait_for_fault_safe(server.unit, safe_mv, 3)
    figures.fault("watchdog", safe and code == 0x8130)
    server.unit.write(WATCHDOG, [0])
    reset_fault(server.unit)


def inject_quick_stop(server, figures, safe_mv):
    u = server.unit
    u.enable()
    u.move(140_000_000, wait_reached=False)
    u.write(CONTROLWORD, [0x02])  # quick stop (bit 2 low)
    u.wait(lambda sw: state_of(sw) in ("switch_on_disabled", "quick_stop_active"), 3,
           "quick stop done")
    sw, code, mv = read_safety(u)
    end = time.monotonic() + 3
    while state_of(sw) != "switch_on_disabled" and time.monotonic() < end:
        time.sleep(0.005)
        sw, code, mv = read_safety(u)
    figures.fault("quick_stop", state_of(sw) == "switch_on_disabled" and abs(mv - safe_mv) <= 1)
    u.write(CONTROLWORD, [0x00])


def inject_following_error(server, figures, safe_mv):
    """A fault the unit raises itself (0x8611), then a reset cycle."""
    u = server.unit
    u.write(13, words(100_000))  # 0.1 mm window
    u.write(15, [10])
    u.enable()
    u.move(60_000_000, wait_reached=False)
    code, safe = wait_for_fault_safe(u, safe_mv, 3)
    figures.fault("following_error+reset", safe and code == 0x8611)
    u.write(13, words(20_000_000))
    u.write(15, [500])
    reset_fault(u)


def params_now(unit):
    r = unit.holding(PARAM_ROWS_ADDRESS, 6)
    return [u32(r[0], r[1]), u32(r[2], r[3]), u32(r[4], r[5])]


def kill_during_save(binary, params_file, stats_file, server, figures, rng, saved):
    """Writes the other set, starts a save, kill -9 within 0-20 ms, restarts, checks."""
    new = PARAM_SETS[1] if saved == PARAM_SETS[0] else PARAM_SETS[0]
    server.unit.write(PARAM_ROWS_ADDRESS, param_words(new))
    server.unit.write(STORE_COMMAND, [1])
    time.sleep(rng.uniform(0, 0.02))
    server.kill()
    restarted = Server(binary, params_file, stats_file)
    found = params_now(restarted.unit)
    _, code, _ = read_safety(restarted.unit)
    figures.param_sets[0] += 1
    if found in (saved, new) and code != 0x6320:
        figures.param_sets[1] += 1
    else:
        figures.problems.append(f"parameter set torn: found {found}, error 0x{code:04x}, "
                                f"saved {saved}, new {new}")
    return restarted, found if found in PARAM_SETS else saved


def run_phase(name, figures, server, seconds, load=None, hostile=None, rng=None):
    health_before = unit_health(server.unit)
    end = time.monotonic() + seconds
    hostile_counts = {}
    while time.monotonic() < end:
        if hostile:
            for what in (hostile_modbus(server.modbus_port, rng),
                         " ".join(hostile_http(server.http_port, rng))):
                hostile_counts[what] = hostile_counts.get(what, 0) + 1
            figures.requests += 2
            time.sleep(0.01)
        else:
            time.sleep(0.2)
        if not server.alive():
            figures.problems.append(f"{name}: the server died")
            return None
    health_after = unit_health(server.unit)
    if load:
        load.stop()
        figures.requests += load.requests
        figures.problems += [f"{name}: {e}" for e in load.errors[:5]]
    stats = server.stop()
    figures.phases[name] = {
        "seconds": seconds,
        "ticks": stats.get("ticks"),
        "host_missed_periods": stats.get("missed_deadlines"),
        "lateness_p99_9_us": stats.get("jitter_p999_us"),
        "lateness_max_us": stats.get("jitter_max_us"),
        "unit_missed_deadlines": health_after["missed_deadlines"] - health_before["missed_deadlines"],
        "unit_worst_jitter_us": health_after["worst_jitter_us"],
        "modbus_requests": stats.get("modbus_requests"),
        "rss_start_kb": stats["rss_start_kb"], "rss_end_kb": stats["rss_end_kb"],
        "hostile": hostile_counts or None,
        "sse_bytes": load.sse_bytes if load else 0,
    }
    if hostile:
        wrong_host_ok = [k for k in hostile_counts if k.startswith("wrong_host") and
                         not k.endswith(("403", "400", "421"))]
        oversized_ok = [k for k in hostile_counts if k.startswith("oversized") and
                        not k.endswith(("413", "closed", "400"))]
        if wrong_host_ok or oversized_ok:
            figures.problems.append(f"{name}: hostile HTTP accepted: {wrong_host_ok + oversized_ok}")
    return stats


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("--seconds", type=float, default=600)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    rng = random.Random(args.seed)
    figures = Figures()
    d = args.seconds
    with tempfile.TemporaryDirectory() as tmp:
        params_file = os.path.join(tmp, "unit-params.bin")
        stats_file = os.path.join(tmp, "stats.json")

        server = Server(args.binary, params_file, stats_file)
        sw, _, safe_mv = read_safety(server.unit)
        run_phase("idle", figures, server, 0.15 * d)

        server = Server(args.binary, params_file, stats_file)
        run_phase("modbus_load", figures, server, 0.3 * d, load=Load(server))

        server = Server(args.binary, params_file, stats_file)
        run_phase("hostile_http", figures, server, 0.2 * d, load=Load(server), hostile=True,
                  rng=rng)

        # Fault injection: the events in a seeded order at seeded gaps.
        server = Server(args.binary, params_file, stats_file)
        server.unit.write(PARAM_ROWS_ADDRESS, param_words(PARAM_SETS[0]))
        server.unit.write(STORE_COMMAND, [1])
        server.unit.wait(lambda _: server.unit.holding(STORE_COMMAND)[0] == 0, 3, "first save")
        saved = PARAM_SETS[0]
        rss_fault_start = server.rss_start_kb
        end = time.monotonic() + 0.35 * d
        injectors = ["watchdog", "quick_stop", "following_error", "kill_save"]
        while time.monotonic() < end:
            time.sleep(rng.uniform(0.05, 1.0))
            kind = rng.choice(injectors)
            try:
                if kind == "watchdog":
                    inject_watchdog(server, figures, safe_mv)
                elif kind == "quick_stop":
                    inject_quick_stop(server, figures, safe_mv)
                elif kind == "following_error":
                    inject_following_error(server, figures, safe_mv)
                else:
                    server, saved = kill_during_save(args.binary, params_file, stats_file,
                                                     server, figures, rng, saved)
                figures.requests += 10
            except (AssertionError, RuntimeError) as e:
                figures.fault(kind, False)
                figures.problems.append(f"{kind}: {e}")
                if not server.alive():
                    server = Server(args.binary, params_file, stats_file)
                recover(server.unit)
        stats = server.stop()
        figures.phases["faults"] = {"rss_start_kb": rss_fault_start,
                                    "rss_end_kb": stats["rss_end_kb"],
                                    "modbus_requests": stats.get("modbus_requests")}

    print(f"soak: {d:.0f} s, seed {args.seed}")
    served = sum(p.get("modbus_requests") or 0 for p in figures.phases.values())
    print(f"requests: {figures.requests} sent by the clients, {served} Modbus requests served "
          f"(the server's count, over the phases' last lifetimes)")
    for name, p in figures.phases.items():
        print(f"phase {name}: " + json.dumps(p))
    for kind, (n, ok) in sorted(figures.faults.items()):
        print(f"faults injected {kind}: {n}, reached the safe state: {ok}")
    print(f"parameter sets after kill -9 during save: {figures.param_sets[1]} intact of "
          f"{figures.param_sets[0]}")
    # Deadlines are figures, not verdicts: the machine may be shared with other work that
    # RESOURCE_LOCK does not hold off (builds). A server that stops ticking fails above.
    for name in ("idle", "modbus_load", "hostile_http"):
        p = figures.phases.get(name)
        if p:
            print(f"deadlines {name}: host loop missed {p['host_missed_periods']} periods, "
                  f"p99.9 lateness {p['lateness_p99_9_us']} us, max {p['lateness_max_us']} us; "
                  f"unit missed {p['unit_missed_deadlines']}")
        if p and not p["ticks"]:
            figures.problems.append(f"{name}: the tick did not run")
    if not figures.faults:
        figures.problems.append("no fault was injected (duration too short)")
    for p in figures.problems:
        print("PROBLEM:", p)
    return 1 if figures.problems else 0


if __name__ == "__main__":
    sys.exit(main())
