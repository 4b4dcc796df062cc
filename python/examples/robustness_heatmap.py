#!/usr/bin/python3
"""A robustness heat map from run_batch: the settling time of a move over payload x step
size, every run on the C++ thread pool, the metrics straight into numpy arrays.

    PYTHONPATH=build/python python3 python/examples/robustness_heatmap.py --out map.png

Each cell is scenarios/robustness/base/step.toml with axis.payload_kg and demand.to_mm
overridden; a cell that fails the pass criterion (servopneu.PASS_CRITERION) is hatched."""
import argparse
import os
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import servopneu  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
STEP = os.path.join(HERE, "..", "..", "scenarios", "robustness", "base", "step.toml")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="robustness_heatmap.png", help="PNG to write")
    parser.add_argument("--law", default=None, help="controller.law (default: the unit's)")
    parser.add_argument("--threads", type=int, default=None, help="default: all cores")
    args = parser.parse_args()

    payloads_kg = np.array([0.0, 0.5, 1.0, 2.0, 3.0, 5.0])
    steps_mm = np.array([0.5, 1.0, 5.0, 10.0, 20.0, 50.0])
    overrides = {"run.duration_s": 1.2, "demand.from_mm": 100.0}
    if args.law:
        overrides["controller.law"] = args.law
    base = servopneu.load_scenario(STEP, overrides)
    law = base.parameters["controller"]["law"]
    scenarios = [base.with_overrides({"axis.payload_kg": float(m), "demand.to_mm": 100.0 + float(s)})
                 for m in payloads_kg for s in steps_mm]
    start = time.monotonic()
    batch = servopneu.run_batch(scenarios, threads=args.threads, trace=False)
    wall_s = time.monotonic() - start
    shape = (len(payloads_kg), len(steps_mm))
    settling = batch.metrics["settling_time_s"].reshape(shape)
    passed = batch.passed.reshape(shape)
    simulated_s = sum(s.duration_s for s in scenarios)
    print(f"{len(scenarios)} runs in {wall_s:.2f} s ({simulated_s / wall_s:.0f} simulated s per s); "
          f"{int(passed.sum())} pass ({servopneu.PASS_CRITERION})")

    fig, ax = plt.subplots(figsize=(7, 5))
    image = ax.imshow(np.where(np.isfinite(settling), settling, np.nan), origin="lower",
                      cmap="viridis", aspect="auto")
    fig.colorbar(image, ax=ax, label="settling time [s] (blank: never settled)")
    for i, j in zip(*np.nonzero(~passed)):
        ax.add_patch(plt.Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, hatch="//", lw=0))
    ax.set_xticks(range(len(steps_mm)), [f"{s:g}" for s in steps_mm])
    ax.set_yticks(range(len(payloads_kg)), [f"{m:g}" for m in payloads_kg])
    ax.set_xlabel("step [mm]")
    ax.set_ylabel("payload [kg]")
    ax.set_title(f"{law}: settling time, hatched = fails the pass criterion")
    fig.tight_layout()
    fig.savefig(args.out, dpi=80)
    print(f"written to {args.out}")
    if any(batch.error):
        raise SystemExit(f"runs failed: {[e for e in batch.error if e]}")


if __name__ == "__main__":
    main()
