#!/usr/bin/python3
"""Why integrator.long_steps is judged open loop (issue 14, docs/twin.md "long steps").

1. The thesis's fig 9/10 move with 2 um sensor noise, seeds 1..N, under the reference
   integrator (Dormand-Prince, rtol 1e-9), the fixed 250 us steps and the long steps:
   final error in counts and settled, per seed. In closed loop the quantized, noisy sensor
   and the law's switching amplify any difference in the twin, so which seeds settle
   changes between any two integrators, the reference and the fixed steps too.
2. The integrator's own error on those moves: each seed's closed-loop valve commands
   (from the reference run) replayed open loop on the Twin under each integrator, max
   |x - x_ref| over the run and after the move (t > 0.3 s, the settling phase), and max
   |x_long - x_fixed|: what the long steps add to the fixed steps' own error.

usage: PYTHONPATH=build/python /usr/bin/python3 bench/long_steps_closed_loop.py [SEEDS]
"""
import os
import sys

import numpy as np

import servopneu

SOURCE = os.environ.get("SERVOPNEU_SOURCE_DIR",
                        os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
SCENARIO = os.path.join(SOURCE, "scenarios", "thesis", "fig9_10.toml")
NOISE = ["sensor.position_noise_m=2e-6"]
MODES = {"reference": ['integrator.mode="reference"'],
         "fixed": ["integrator.long_steps=false"],
         "long": ["integrator.long_steps=true"]}


def scenario(mode, seed):
    return servopneu.load_scenario(SCENARIO, NOISE + MODES[mode] + [f"run.seed={seed}"])


def replay(mode, seed, commands, period_s, delay_s):
    """The valve commands of a closed-loop run, held as the loop holds them, open loop."""
    twin = servopneu.Twin(scenario(mode, seed))
    twin.reset()
    previous, x = 5.0, np.empty(len(commands))
    for k, command in enumerate(commands):
        x[k] = twin.state["x_m"]
        if delay_s > 0:
            twin.step(delay_s, previous)
        twin.step(period_s - delay_s, command)
        previous = command
    return x


def main():
    seeds = list(range(1, 1 + (int(sys.argv[1]) if len(sys.argv) > 1 else 20)))
    batches = {m: servopneu.run_batch([scenario(m, s) for s in seeds]) for m in MODES}
    settled = {m: 0 for m in MODES}
    worst = {m: [0.0, 0.0] for m in ("fixed", "long")}
    long_vs_fixed = 0.0
    print("seed  " + "  ".join(f"{m:>14}" for m in MODES) + "   replay max|x-x_ref| um fixed/long "
          "(all, t>0.3 s)   |long-fixed|")
    for i, seed in enumerate(seeds):
        cells = []
        for m, b in batches.items():
            counts = int(b.metrics["final_error_counts"][i])
            ok = bool(b.metrics["settled"][i])
            settled[m] += ok
            cells.append(f"{counts:+d} {'settled' if ok else 'no':>8}")
        ref = scenario("reference", seed)
        commands = batches["reference"].result(i)["valve_cmd_v"]
        delay_s = ref.parameters["controller"]["computation_delay_ms"] * 1e-3
        xs = {m: replay(m, seed, commands, ref.period_s, delay_s) for m in MODES}
        after = int(round(0.3 / ref.period_s))
        errors = []
        for m in ("fixed", "long"):
            d = np.abs(xs[m] - xs["reference"]) * 1e6
            worst[m] = [max(worst[m][0], d.max()), max(worst[m][1], d[after:].max())]
            errors.append(f"{d.max():.3f} ({d[after:].max():.3f})")
        added = np.abs(xs["long"] - xs["fixed"]).max() * 1e6
        long_vs_fixed = max(long_vs_fixed, added)
        errors[-1] += f"   {added:.3f}"
        print(f"{seed:4d}  " + "  ".join(f"{c:>14}" for c in cells) + "   " + " / ".join(errors))
    print("settled: " + ", ".join(f"{m} {settled[m]}/{len(seeds)}" for m in MODES))
    print("replay, worst over the seeds: " + ", ".join(
        f"{m} {worst[m][0]:.3f} um ({worst[m][1]:.3f} um after 0.3 s)" for m in worst) +
        f"; long vs fixed {long_vs_fixed:.3f} um")


if __name__ == "__main__":
    main()
