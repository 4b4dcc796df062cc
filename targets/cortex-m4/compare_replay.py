#!/usr/bin/python3
"""Compares the replay lines of the Cortex-M4 image with those of the host build.
Columns: law<<16|tick status count y v a y_d v_d a_d u dac. Tick, SSI status and count
must match exactly; floats within 1e-5 relative or a small absolute floor per signal
(newlib's and glibc's exp/tanh/pow may round apart by an ulp, which a law's integrator
then carries), and the DAC code within one code. Prints the largest differences and the
number of bit-identical ticks; exit 1 on any mismatch or a length difference."""
import struct
import sys

FLOAT_COLS = ["y", "v", "a", "y_d", "v_d", "a_d", "u"]
REL_TOL = 1e-5
# Absolute floors: 1 nm, 0.1 um/s, 0.1 mm/s^2 for the states and demands, 1e-6 of the
# valve range for u (a fifteenth of one DAC code).
ABS_TOL = [1e-9, 1e-7, 1e-4, 1e-9, 1e-7, 1e-4, 1e-6]


def parse(path):
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                print("compare: " + path + ": " + line[1:].strip())
                continue
            w = line.split()
            if len(w) != 11:
                raise SystemExit(f"{path}: malformed line {len(rows)}: {line!r}")
            ints = [int(x, 16) for x in w]
            floats = [struct.unpack(">f", bytes.fromhex(x))[0] for x in w[3:10]]
            rows.append((ints[0], ints[1], ints[2], floats, ints[10]))
    return rows


def main():
    host, target = parse(sys.argv[1]), parse(sys.argv[2])
    if len(host) != len(target) or not host:
        print(f"compare: {len(host)} host lines, {len(target)} target lines")
        return 1
    worst = [0.0] * len(FLOAT_COLS)
    bad = 0
    identical = 0
    for h, t in zip(host, target):
        same = True
        if h[:3] != t[:3] or abs(h[4] - t[4]) > 1:
            print(f"compare: tick {h[0]:#x}: host {h[:3]} dac {h[4]}, target {t[:3]} dac {t[4]}")
            bad += 1
            same = False
        for i, (a, b) in enumerate(zip(h[3], t[3])):
            d = abs(a - b)
            worst[i] = max(worst[i], d)
            if d > ABS_TOL[i] + REL_TOL * max(abs(a), abs(b)):
                print(f"compare: tick {h[0]:#x}: {FLOAT_COLS[i]} host {a!r} target {b!r}")
                bad += 1
            if a != b or h[4] != t[4]:
                same = False
        identical += same
    print(f"compare: {len(host)} ticks, {identical} bit-identical, {bad} mismatches; largest "
          "differences " + ", ".join(f"{n} {w:.3g}" for n, w in zip(FLOAT_COLS, worst)))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
