#!/usr/bin/python3
"""The hundred-moves PLC day (tests/e2e/plc_hundred_moves_test.py) offline: the same move
list (its plan_moves, seed 9) on the Python binding's Unit on serve's built-in axis
(jerk-limited profiles, chamber pressure sensors), without Modbus and without real time,
so a law change is measured over many days in seconds. Per move as the test does: the
set-point, the end of the profile (the demand at rest on the target), bit 10 within 1 s
of it, kept for 0.3 s (1 s after a move of 100 mm or more). Between moves the PLC's gap
is drawn per day (1-10 ticks, --jitter-seeds): the real test's timing varies the starts,
and the count varies by a few from one day to the next as it does there.

usage: PYTHONPATH=build/python plc_day_offline.py [--days N] [--set NAME=VALUE ...] [-v]
  --set   a unit parameter by its dictionary name (docs/plc.md), e.g.
          product_smc.breakaway_pulse.trigger_count_allowance=0 (the trigger of before)
Prints each day's count and the total; -v lists the failed moves."""
import argparse
import importlib.util
import os
import random
import sys

import servopneu

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TARGET_REACHED = 1 << 10


def plan_moves():
    """The test's own move plan (imported, not copied: the test reads its binary from argv)."""
    path = os.path.join(ROOT, "tests", "e2e", "plc_hundred_moves_test.py")
    spec = importlib.util.spec_from_file_location("plc_hundred_moves_test", path)
    module = importlib.util.module_from_spec(spec)
    argv, sys.argv = sys.argv, [path, "unused"]
    try:
        spec.loader.exec_module(module)
    finally:
        sys.argv = argv
    return module


def day(t, overrides, gap_seed, verbose):
    scenario = servopneu.Scenario.from_dict(
        {}, {"demand.kind": "jerk_limited", "sensor.pressure_sensors": True})
    unit = servopneu.Unit(scenario)
    if overrides:
        unit.set_parameters(overrides)
    unit.enable()
    unit.step(50)
    col = {name: k for k, name in enumerate(unit.columns)}
    ticks = lambda s: int(round(s / t.TICK_S))  # noqa: E731
    gaps = random.Random(gap_seed)
    passed, start_nm = 0, t.START_NM
    for index, (_, _, target_nm) in enumerate(t.plan_moves(random.Random(t.SEED), t.MOVES)):
        target_m = target_nm * 1e-9
        unit.move_to(target_m)
        end_s = after_s = None
        for k in range(ticks(12.0)):
            r = unit.step(1)[-1]
            if k > 5 and r[col["y_d_dot_m_s"]] == 0.0 and abs(r[col["y_d_m"]] - target_m) < 1e-6:
                end_s = r[col["t_s"]]
                break
        for _ in range(ticks(3.0) if end_s is not None else 0):
            r = unit.step(1)[-1]
            if int(r[col["statusword"]]) & TARGET_REACHED:
                after_s = r[col["t_s"]] - end_s
                break
        dropped = False
        if after_s is not None:
            long_move = abs(target_nm - start_nm) >= t.LONG_MOVE_NM
            hold = unit.step(ticks(t.LONG_HOLD_CHECK_S if long_move else t.HOLD_CHECK_S))
            dropped = any(not int(r[col["statusword"]]) & TARGET_REACHED for r in hold)
        if after_s is not None and after_s <= t.REACHED_AFTER_END_S and not dropped:
            passed += 1
        elif verbose:
            why = ("never" if after_s is None else
                   f"late {after_s:.2f} s" if after_s > t.REACHED_AFTER_END_S else
                   f"dropped while holding (rose {after_s:.2f} s after the end)")
            print(f"  day {gap_seed} move {index}: {start_nm / 1e6:.2f} -> {target_nm / 1e6:.2f} mm: {why}")
        unit.step(1 + gaps.randrange(10))
        start_nm = target_nm
    return passed


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--days", type=int, default=16)
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    parser.add_argument("-v", "--verbose", action="store_true")
    args = parser.parse_args()
    overrides = {}
    for item in args.set:
        name, sep, value = item.partition("=")
        try:
            overrides[name] = float(value)
        except ValueError:
            sep = ""
        if not sep:
            sys.exit(f"plc_day_offline: --set {item}: expected NAME=NUMBER")
    t = plan_moves()
    counts = [day(t, overrides, seed, args.verbose) for seed in range(1, args.days + 1)]
    print(" ".join(str(c) for c in counts),
          f" total {sum(counts)} of {len(counts) * t.MOVES}")


if __name__ == "__main__":
    main()
