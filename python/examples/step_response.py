#!/usr/bin/python3
"""A 10 mm step of the positioning unit on the twin, plotted with matplotlib.

    PYTHONPATH=build/python python3 python/examples/step_response.py --out step.png

Runs scenarios/robustness/base/step.toml (the dsnu25 lab axis, the unit's default law)
with the step and the duration set from Python, prints the metrics (docs/metrics.md) and
plots the demand, the true and the measured position, and the valve command."""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import servopneu  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
STEP = os.path.join(HERE, "..", "..", "scenarios", "robustness", "base", "step.toml")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="step_response.png", help="PNG to write")
    parser.add_argument("--law", default=None, help="controller.law (servopneu keys)")
    args = parser.parse_args()

    overrides = {"demand.kind": "step", "demand.from_mm": 100.0, "demand.to_mm": 110.0,
                 "run.duration_s": 1.0}
    if args.law:
        overrides["controller.law"] = args.law
    scenario = servopneu.load_scenario(STEP, overrides)
    result = servopneu.run(scenario)
    trace, m = result.trace, result.metrics
    shown = {k: "n/a" if m[k] is None else f"{m[k]:.4f}"
             for k in ("final_error_mm", "overshoot_mm", "settling_time_s")}
    print(f"final error {shown['final_error_mm']} mm, overshoot {shown['overshoot_mm']} mm, "
          f"settling {shown['settling_time_s']} s; pass: {result.passed} {result.failure}")

    fig, (ax_x, ax_u) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    t = trace["t_s"]
    ax_x.plot(t, trace["x_m"] * 1e3, label="x (true)")
    ax_x.plot(t, trace["x_meas_m"] * 1e3, label="x (measured)", lw=0.8)
    if "y_d_m" in trace:
        ax_x.plot(t, trace["y_d_m"] * 1e3, "--", label="demand")
    ax_x.set_ylabel("position [mm]")
    ax_x.legend()
    ax_x.set_title(f"10 mm step, {scenario.parameters['controller']['law']}")
    ax_u.plot(t, trace["valve_cmd_v"])
    ax_u.set_ylabel("valve [V]")
    ax_u.set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(args.out, dpi=80)
    print(f"written to {args.out}")
    if abs(m["final_error_mm"]) > 0.5:
        raise SystemExit("the step did not arrive within 0.5 mm")


if __name__ == "__main__":
    main()
