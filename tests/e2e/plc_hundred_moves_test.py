#!/usr/bin/python3
"""A PLC's day on `servopneu serve`: 100 Profile Position moves in a row with the unit's
DEFAULT position window (holding 10-12, read back, never written), absolute and relative
(controlword bit 6), 0.01-150 mm in both directions, seeded, every target inside the
stroke. Each move: the set-point handshake (bit 4 / bit 12), the end of the profile as the
unit's demand shows it (signals y_d, y_d', y_d'' at rest on the target, input 204-207 and
224-225), then target reached (statusword bit 10) within 1 s of that, staying up while the
axis holds (sampled for 0.3 s, 1 s after a move of 100 mm or more). Times are the unit's
(its cycle counter). Prints one row per move and the shortfall, if any.

usage: plc_hundred_moves_test.py SERVOPNEU_BINARY
environment: SERVOPNEU_PLC_MOVES (default 100), SERVOPNEU_PLC_SEED (default 9)
"""
import math
import os
import random
import struct
import sys
import unittest

from pymodbus.client import ModbusTcpClient

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from serve_harness import (CONTROLWORD, ERROR_CODE, FAULT_BIT, POS_WINDOW, POS_WINDOW_TIME,  # noqa: E402
                           TARGET_REACHED, Serve, Unit, signed32, state_of)

BINARY = sys.argv[1]
MOVES = int(os.environ.get("SERVOPNEU_PLC_MOVES", "100"))
SEED = int(os.environ.get("SERVOPNEU_PLC_SEED", "9"))

# The bar: bit 10 within 1 s of the profile's end, kept while holding.
REACHED_AFTER_END_S = 1.0
HOLD_CHECK_S = 0.3
LONG_MOVE_NM, LONG_HOLD_CHECK_S = 100_000_000, 1.0   # the long moves: a longer look at the hold
# The goal is all of them. What the product law achieves on this sequence is in docs/plc.md
# "What a PLC can expect" (85-97 of 100 in December 2026 until the brakes had their own speed,
# 100 of 100 in two runs since; the PLC's timing varies the starts, so the count varies by a
# few). The test fails below 95 of 100 and prints the shortfall against the goal in every run.
REQUIRED_PASSES = MOVES * 95 // 100
TICK_S = 0.002             # the built-in scenario's run.period_s
COUNT_NM = 10_000          # the built-in axis's incremental encoder, 0.01 mm
STROKE_USED_NM = (10_000_000, 190_000_000)   # targets stay 10 mm inside the 0-200 mm stroke
START_NM = 100_000_000     # the built-in axis rests at 100 mm
SIZE_NM = (10_000, 150_000_000)

# Input registers (docs/plc.md "Input registers"): the PLC block and the signals block.
PLC_INPUTS, PLC_INPUT_COUNT = 0, 14
SIGNALS, SIGNAL_COUNT = 200, 26


def f32(hi, lo):
    return struct.unpack(">f", struct.pack(">HH", hi, lo))[0]


class Sample:
    """One look at the unit: statusword and the PLC inputs, then the tick's signals. Its
    time is the unit's own (the cycle counter, input 12-13, times the 2 ms tick), so a
    loaded host that slows the twin does not count against the law."""

    def __init__(self, unit):
        r = unit.input(PLC_INPUTS, PLC_INPUT_COUNT)
        self.t_s = ((r[12] << 16) | r[13]) * TICK_S
        self.statusword = r[0]
        self.position_nm = signed32(r[2], r[3])
        self.error_code = r[8]
        s = unit.input(SIGNALS, SIGNAL_COUNT)
        sig = {name: f32(s[k], s[k + 1]) for name, k in
               (("x_meas_m", 2), ("y_d_m", 4), ("y_d_dot_m_s", 6), ("y_est_m", 8),
                ("e_m", 14), ("u", 22), ("y_d_ddot_m_s2", 24))}
        self.__dict__.update(sig)

    def reached(self):
        return bool(self.statusword & TARGET_REACHED)

    def demand_at_rest_on(self, target_nm):
        return (self.y_d_dot_m_s == 0.0 and self.y_d_ddot_m_s2 == 0.0
                and abs(self.y_d_m * 1e9 - target_nm) < 1_000)


def plan_moves(rng, count):
    """(relative, value written, target) for `count` moves from START_NM: the first three
    are the 150 mm moves both ways (to 25 mm, 25 -> 175 mm, back), then sizes log-uniform
    over 0.01-150 mm in whole counts, the direction drawn and turned when the target would
    leave the used stroke, the size cut to the room there is when it fits neither way."""
    lo, hi = STROKE_USED_NM
    fixed = [(False, 25_000_000), (True, 150_000_000), (False, 25_000_000)]
    moves, target = [], START_NM
    for k in range(count):
        if k < len(fixed):
            relative, value = fixed[k]
            new_target = target + value if relative else value
        else:
            size = int(round(math.exp(rng.uniform(math.log(SIZE_NM[0]), math.log(SIZE_NM[1])))
                             / COUNT_NM)) * COUNT_NM
            size = min(size, max(target - lo, hi - target))
            direction = rng.choice((-1, 1))
            if not lo <= target + direction * size <= hi:
                direction = -direction
            new_target = target + direction * size
            relative = rng.random() < 0.5
            value = new_target - target if relative else new_target
        moves.append((relative, value, new_target))
        target = new_target
    return moves


class Result:
    def __init__(self, index, relative, start_nm, target_nm):
        self.index, self.relative, self.start_nm, self.target_nm = index, relative, start_nm, target_nm
        self.profile_s = None          # set-point acknowledged -> demand at rest on the target
        self.reached_after_end_s = None
        self.dropped_while_holding = False
        self.overshoot_nm = 0
        self.final_error_counts = None
        self.hold_p2p_counts = None
        self.fault = 0
        self.trace = []                # the samples after the profile's end (for a failure)

    @property
    def size_mm(self):
        return abs(self.target_nm - self.start_nm) / 1e6

    def passed(self):
        return (self.fault == 0 and self.reached_after_end_s is not None
                and self.reached_after_end_s <= REACHED_AFTER_END_S
                and not self.dropped_while_holding)

    def why(self):
        if self.fault:
            return f"fault 0x{self.fault:04x}"
        if self.profile_s is None:
            return "the demand never came to rest on the target"
        if self.reached_after_end_s is None:
            return "bit 10 never rose"
        if self.reached_after_end_s > REACHED_AFTER_END_S:
            return f"bit 10 late ({self.reached_after_end_s:.2f} s)"
        if self.dropped_while_holding:
            return "bit 10 dropped while holding"
        return ""


def run_move(unit, index, relative, value, start_nm, target_nm):
    r = Result(index, relative, start_nm, target_nm)
    direction = 1 if target_nm > start_nm else -1
    unit.send_set_point(value, relative)
    acked = Sample(unit).t_s
    end_s = None
    give_up = acked + 10.0
    while True:
        s = Sample(unit)
        if s.t_s > give_up:
            break
        reading_nm = s.x_meas_m * 1e9
        r.overshoot_nm = max(r.overshoot_nm, (reading_nm - target_nm) * direction)
        if s.statusword & FAULT_BIT:
            r.fault = s.error_code
            return r
        if end_s is None:
            if s.demand_at_rest_on(target_nm):
                end_s = s.t_s
                r.profile_s = end_s - acked
                give_up = end_s + 3.0   # look on past the bar, to say how late
            else:
                continue
        r.trace.append(s)
        if s.reached():
            r.reached_after_end_s = max(0.0, s.t_s - end_s)
            break
    if r.reached_after_end_s is None:
        return r
    # Holding: bit 10 must stay up; the reading's spread is the hold's peak to peak.
    readings = []
    long_move = abs(target_nm - start_nm) >= LONG_MOVE_NM
    hold_end = r.trace[-1].t_s + (LONG_HOLD_CHECK_S if long_move else HOLD_CHECK_S)
    while not readings or s.t_s < hold_end:
        s = Sample(unit)
        readings.append(s.x_meas_m * 1e9)
        r.overshoot_nm = max(r.overshoot_nm, (readings[-1] - target_nm) * direction)
        if not s.reached():
            r.dropped_while_holding = True
            r.trace.append(s)
    r.final_error_counts = (readings[-1] - target_nm) / COUNT_NM
    r.hold_p2p_counts = (max(readings) - min(readings)) / COUNT_NM
    return r


def recover(unit, r):
    """Fault reset (bit 7 edge) and enable again, so one fault does not end the day; a
    fault that does not clear names its code and the move that raised it."""
    unit.write(CONTROLWORD, [0x00])
    unit.write(CONTROLWORD, [0x80])
    try:
        unit.wait(lambda sw: state_of(sw) == "switch_on_disabled", 3,
                  "switch on disabled after reset")
    except AssertionError as e:
        raise AssertionError(f"move {r.index}: fault 0x{r.fault:04x} does not clear "
                             f"(error code now 0x{unit.input(ERROR_CODE)[0]:04x}): {e}")
    unit.enable()


def describe(r):
    """Why a move failed, from the samples after its profile's end."""
    if not r.trace:
        return ""
    last = r.trace[-1]
    errors_counts = [(r.target_nm - s.x_meas_m * 1e9) / COUNT_NM for s in r.trace]
    return (f"    move {r.index}: after the profile's end the reading was "
            f"{min(errors_counts):+.1f} .. {max(errors_counts):+.1f} counts off "
            f"(last {errors_counts[-1]:+.1f}), valve command u {min(s.u for s in r.trace):+.3f} .. "
            f"{max(s.u for s in r.trace):+.3f} (last {last.u:+.4f}), estimate "
            f"{(r.target_nm - last.y_est_m * 1e9) / COUNT_NM:+.2f} counts off, "
            f"statusword 0x{last.statusword:04x}")


class HundredMoves(unittest.TestCase):
    def test_every_move_raises_target_reached_within_a_second_of_its_profile_end(self):
        serve = Serve(BINARY).start()
        client = ModbusTcpClient("127.0.0.1", port=serve.port, timeout=2)
        try:
            self.assertTrue(client.connect())
            unit = Unit(client)
            unit.wait(lambda sw: state_of(sw) == "switch_on_disabled", 3, "switch on disabled")
            window_nm = signed32(*unit.holding(POS_WINDOW, 2))
            window_ms = unit.holding(POS_WINDOW_TIME)[0]
            unit.enable()
            results = []
            start_nm = START_NM
            for k, (relative, value, target_nm) in enumerate(plan_moves(random.Random(SEED), MOVES)):
                r = run_move(unit, k, relative, value, start_nm, target_nm)
                results.append(r)
                if r.fault:
                    recover(unit, r)
                start_nm = target_nm
        finally:
            client.close()
            returncode, err = serve.stop()
        self.assertEqual(returncode, 0, err)

        print(f"\ndefault window {window_nm} nm for {window_ms} ms, seed {SEED}")
        print(" move kind    from mm    to mm  size mm  profile s  bit10 after end s  "
              "overshoot mm  final counts  hold p2p counts  result")
        for r in results:
            after = "-" if r.reached_after_end_s is None else f"{r.reached_after_end_s:.3f}"
            profile = "-" if r.profile_s is None else f"{r.profile_s:.3f}"
            final = "-" if r.final_error_counts is None else f"{r.final_error_counts:+.1f}"
            p2p = "-" if r.hold_p2p_counts is None else f"{r.hold_p2p_counts:.1f}"
            print(f"{r.index:5d} {'rel' if r.relative else 'abs'}  {r.start_nm / 1e6:9.2f} "
                  f"{r.target_nm / 1e6:8.2f} {r.size_mm:8.2f} {profile:>10} {after:>18} "
                  f"{max(0, r.overshoot_nm) / 1e6:13.3f} {final:>13} {p2p:>16}  "
                  f"{'ok' if r.passed() else 'FAIL: ' + r.why()}")
        passed = [r for r in results if r.passed()]
        failed = [r for r in results if not r.passed()]
        afters = sorted(r.reached_after_end_s for r in results if r.reached_after_end_s is not None)
        if afters:
            print(f"bit 10 after the profile's end: median {afters[len(afters) // 2]:.3f} s, "
                  f"max {afters[-1]:.3f} s over {len(afters)} moves")
        print(f"overshoot max {max(max(0, r.overshoot_nm) for r in results) / 1e6:.3f} mm")
        print(f"{len(passed)} of {len(results)} moves met the bar (goal: all {len(results)}; "
              f"shortfall {len(failed)}; the test requires {min(REQUIRED_PASSES, len(results))})")
        for r in failed:
            print(f"  FAIL move {r.index} ({r.size_mm:.2f} mm to {r.target_nm / 1e6:.2f} mm): {r.why()}")
            line = describe(r)
            if line:
                print(line)
        self.assertFalse([r.index for r in results if r.fault], "moves that faulted")
        self.assertGreaterEqual(len(passed), min(REQUIRED_PASSES, len(results)),
                                f"shortfall: {len(failed)} moves failed "
                                f"{[r.index for r in failed]}")


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]], verbosity=2)
