#!/usr/bin/python3
"""Whole-process comparison: one `servopneu run` of the 10 s open-loop valve pulse
(scenarios/open_loop/valve_pulse.toml, trace.csv and summary.json written) against the same
physics in Python with scipy's LSODA (bench/twin_lsoda.py, its trace written too), the two
processes in turn, RUNS times each. Prints the median wall and CPU (user + sys, from the
kernel's accounting of each finished child) of each, their ratio per pair, and the largest
position difference between the two traces. Timing depends on the machine's load; the
ratio of pairs measured side by side is the figure to quote.

Also, in the same pairs, the same `servopneu run` with the libraries that only
`servopneu serve` needs (those servopneu-serve links beyond servopneu's: libmodbus,
cpp-httplib, OpenSSL, brotli, zlib) preloaded: the start-up the CLI had while it linked them,
so the split's gain is measured against its baseline in the same run.

And, in the same pairs, the same run in the fixed 250 us steps (`--set
integrator.long_steps=false`): the open-loop default is "auto", the long steps (docs/twin.md).

And the start-up alone, in the same pairs: `servopneu --help` (the dynamic loader, the
runtime's and the command line's set-up, no scenario) against `/bin/true` (a process that
only starts and exits), the floor under any whole-process figure.

usage: run_vs_lsoda.py SERVOPNEU [RUNS]
"""
import csv
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def timed(argv):
    start = time.perf_counter()
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - start
    err = proc.stderr.read().decode()
    proc.stderr.close()
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode != 0:
        sys.exit(f"run_vs_lsoda: {' '.join(argv)} failed ({proc.returncode}): {err}")
    return wall, usage.ru_utime + usage.ru_stime


def linked(binary):
    out = subprocess.run(["ldd", binary], capture_output=True, text=True, check=True).stdout
    return {m.group(1): m.group(2) for m in re.finditer(r"^\s*(\S+) => (\S+)", out, re.M)}


def serve_only_libraries(servopneu):
    serve = os.path.join(os.path.dirname(servopneu), "servopneu-serve")
    if not os.path.exists(serve):
        return []
    own = linked(servopneu)
    return [path for name, path in linked(serve).items() if name not in own]


def timed_with(argv, preload):
    env = dict(os.environ, LD_PRELOAD=":".join(preload))
    start = time.perf_counter()
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - start
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"run_vs_lsoda: {' '.join(argv)} with LD_PRELOAD failed")
    return wall, usage.ru_utime + usage.ru_stime


def column(path, name):
    with open(path, newline="") as f:
        return [float(row[name]) for row in csv.DictReader(f)]


def main():
    servopneu = sys.argv[1]
    runs = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    with tempfile.TemporaryDirectory() as out:
        cpp = [servopneu, "run", os.path.join(ROOT, "scenarios/open_loop/valve_pulse.toml"),
               "--out", out, "--set", "input.duration_s=10"]
        py = ["/usr/bin/python3", os.path.join(HERE, "twin_lsoda.py"), "10",
              os.path.join(out, "lsoda.csv")]
        preload = serve_only_libraries(servopneu)
        timed(cpp)  # warm-up: page cache, dynamic loader
        timed(py)
        fixed_out = os.path.join(out, "fixed")
        fixed = cpp[:4] + [fixed_out] + cpp[5:] + ["--set", "integrator.long_steps=false"]
        pairs = []
        linked_before = []
        fixed_steps = []
        start_up = []
        for _ in range(runs):
            pairs.append((timed(cpp), timed(py)))
            fixed_steps.append(timed(fixed))
            start_up.append((timed([servopneu, "--help"]), timed(["/bin/true"])))
            if preload:
                linked_before.append(timed_with(cpp, preload))
        x_fixed = column(os.path.join(fixed_out, "trace.csv"), "x_m")
        x_cpp = column(os.path.join(out, "trace.csv"), "x_m")
        x_py = column(os.path.join(out, "lsoda.csv"), "x_m")
    diff_um = max(abs(a - b) for a, b in zip(x_cpp, x_py)) * 1e6
    med = statistics.median
    cpp_wall = med(p[0][0] for p in pairs)
    cpp_cpu = med(p[0][1] for p in pairs)
    py_wall = med(p[1][0] for p in pairs)
    py_cpu = med(p[1][1] for p in pairs)
    print(f"10 s open-loop valve pulse, whole process, median of {runs} pairs")
    print(f"  servopneu run      {cpp_wall * 1e3:8.1f} ms wall {cpp_cpu * 1e3:8.1f} ms cpu")
    print(f"  python3 + LSODA    {py_wall * 1e3:8.1f} ms wall {py_cpu * 1e3:8.1f} ms cpu")
    print(f"  LSODA / servopneu: {med(p[1][0] / p[0][0] for p in pairs):.1f}x (wall), "
          f"{med(p[1][1] / max(p[0][1], 1e-6) for p in pairs):.1f}x (cpu)")
    if linked_before:
        print(f"  servopneu run, serve's libraries preloaded (the link before the split): "
              f"{med(b[0] for b in linked_before) * 1e3:.1f} ms wall "
              f"{med(b[1] for b in linked_before) * 1e3:.1f} ms cpu; split / before: "
              f"{med(b[1] for b in linked_before) / max(cpp_cpu, 1e-6):.2f}x (cpu)")
    print(f"  servopneu run, fixed 250 us steps (integrator.long_steps=false): "
          f"{med(f[0] for f in fixed_steps) * 1e3:.1f} ms wall "
          f"{med(f[1] for f in fixed_steps) * 1e3:.1f} ms cpu; LSODA / fixed: "
          f"{med(p[1][0] / f[0] for p, f in zip(pairs, fixed_steps)):.1f}x (wall), "
          f"{med(p[1][1] / max(f[1], 1e-6) for p, f in zip(pairs, fixed_steps)):.1f}x (cpu)")
    print(f"  start-up: servopneu --help {med(u[0][0] for u in start_up) * 1e3:.1f} ms wall "
          f"{med(u[0][1] for u in start_up) * 1e3:.1f} ms cpu; /bin/true "
          f"{med(u[1][0] for u in start_up) * 1e3:.1f} ms wall "
          f"{med(u[1][1] for u in start_up) * 1e3:.1f} ms cpu")
    print(f"  max |x_servopneu - x_lsoda| over {len(x_cpp)} rows: {diff_um:.3f} um "
          f"(fixed steps: {max(abs(a - b) for a, b in zip(x_fixed, x_py)) * 1e6:.3f} um)")


if __name__ == "__main__":
    main()
