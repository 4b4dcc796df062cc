#!/usr/bin/python3
"""Modbus round trip on loopback and the real-time twin's tick timing under load.

Starts `servopneu serve`, polls it with a pymodbus client at a fixed request rate for a
while (default 1000 requests/s for 60 s, reading the status block: input registers 0-13),
and prints the round-trip p50/p99/p99.9 and the tick jitter p99/p99.9 and missed
deadlines the twin measured over the same time. The ratio printed against the first
second's p50 shows whether the round trip degrades over the run.

usage: modbus_bench.py SERVOPNEU_BINARY [SECONDS] [REQUESTS_PER_S]
"""
import json
import os
import socket
import subprocess
import sys
import tempfile
import threading
import time

from pymodbus.client import ModbusTcpClient


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def percentile(sorted_values, q):
    if not sorted_values:
        return float("nan")
    return sorted_values[min(len(sorted_values) - 1, int(q * len(sorted_values)))]


def main():
    binary = sys.argv[1]
    seconds = float(sys.argv[2]) if len(sys.argv) > 2 else 60.0
    rate = float(sys.argv[3]) if len(sys.argv) > 3 else 1000.0
    port = free_port()
    stats = os.path.join(tempfile.mkdtemp(), "stats.json")
    serve = subprocess.Popen([binary, "serve", "--http", "off", "--modbus-tcp", f"127.0.0.1:{port}",
                              "--duration", str(seconds + 3), "--stats-json", stats],
                             stderr=subprocess.PIPE, text=True)
    # A request is answered by the next control tick (the tick applies the mailbox), so
    # one synchronous client gets one answer per tick or so: several clients, as several
    # PLC/HMI connections would, share the rate.
    clients = 4
    rtts, errors = [], [0]
    lock = threading.Lock()

    def poll():
        client = ModbusTcpClient("127.0.0.1", port=port, timeout=1)
        while not client.connect():
            time.sleep(0.05)
        period = clients / rate
        mine = []
        start = time.monotonic()
        next_t = start
        while time.monotonic() - start < seconds:
            t0 = time.perf_counter()
            r = client.read_input_registers(0, 14, slave=1)
            mine.append((time.perf_counter() - t0) * 1e6)
            if r.isError():
                with lock:
                    errors[0] += 1
            next_t += period
            delay = next_t - time.monotonic()
            if delay > 0:
                time.sleep(delay)
        client.close()
        with lock:
            rtts.extend(mine)

    time.sleep(0.5)
    start = time.monotonic()
    threads = [threading.Thread(target=poll) for _ in range(clients)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    achieved = len(rtts) / (time.monotonic() - start)
    errors = errors[0]
    serve.wait(timeout=seconds + 30)
    with open(stats) as f:
        ticks = json.load(f)
    first_second = sorted(rtts[: int(rate / clients)])
    everything = sorted(rtts)
    print(f"modbus: {len(rtts)} requests in {seconds:.0f} s ({achieved:.0f} req/s achieved), {errors} errors")
    print(f"modbus round trip: p50 {percentile(everything, 0.5):.0f} us, p99 {percentile(everything, 0.99):.0f} us, "
          f"p99.9 {percentile(everything, 0.999):.0f} us; p50 vs the first second: "
          f"{percentile(everything, 0.5) / percentile(first_second, 0.5):.2f}x")
    print(f"tick: {ticks['ticks']} ticks, missed deadlines {ticks['missed_deadlines']}, jitter p50 "
          f"{ticks['jitter_p50_us']:.0f} us, p99 {ticks['jitter_p99_us']:.0f} us, p99.9 {ticks['jitter_p999_us']:.0f} us, "
          f"max {ticks['jitter_max_us']:.0f} us, tick work max {ticks['exec_max_us']:.0f} us, "
          f"SCHED_FIFO {'yes' if ticks['realtime_priority'] else 'no'}")


if __name__ == "__main__":
    main()
