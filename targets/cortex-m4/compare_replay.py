#!/usr/bin/python3
"""Compares the replay lines of the Cortex-M4 image with those of the host build.
Columns: tick status count y v a y_d v_d a_d u dac; integers must match exactly, floats
within a relative tolerance (the two libms may round transcendental functions apart).
Prints the largest differences; exit 1 on any mismatch or a length difference."""
import struct
import sys

FLOAT_COLS = ["y", "v", "a", "y_d", "v_d", "a_d", "u"]
REL_TOL = 1e-5
ABS_TOL = 1e-9


def parse(path):
    rows = []
    with open(path) as f:
        for line in f:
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
        if h[:3] != t[:3] or h[4] != t[4]:
            print(f"compare: tick {h[0]}: host {h[:3]} dac {h[4]}, target {t[:3]} dac {t[4]}")
            bad += 1
            same = False
        for i, (a, b) in enumerate(zip(h[3], t[3])):
            d = abs(a - b)
            worst[i] = max(worst[i], d)
            if d > ABS_TOL + REL_TOL * max(abs(a), abs(b)):
                print(f"compare: tick {h[0]}: {FLOAT_COLS[i]} host {a!r} target {b!r}")
                bad += 1
            if a != b:
                same = False
        identical += same
    print(f"compare: {len(host)} ticks, {identical} bit-identical, {bad} mismatches; largest "
          "differences " + ", ".join(f"{n} {w:.3g}" for n, w in zip(FLOAT_COLS, worst)))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
