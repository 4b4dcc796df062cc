#!/usr/bin/python3
"""A PID written in Python closes the loop on the Twin: the controller reads what the
position sensor decodes, the twin integrates each 2 ms period with the valve held.

    PYTHONPATH=build/python python3 python/examples/pid_on_twin.py --out pid.png

The axis: scenarios/open_loop/valve_pulse.toml (dsnu25, 1 kg, incremental encoder);
only its axis is used, the valve command comes from the PID below (volts, 5 V = closed)."""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import servopneu  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
AXIS = os.path.join(HERE, "..", "..", "scenarios", "open_loop", "valve_pulse.toml")


class Pid:
    """u = kp e + ki integral(e) - kd v, v from the measured position (filtered)."""

    def __init__(self, kp_v_per_m, ki_v_per_m_s, kd_v_s_per_m, dt_s):
        self.kp, self.ki, self.kd, self.dt = kp_v_per_m, ki_v_per_m_s, kd_v_s_per_m, dt_s
        self.integral = 0.0
        self.previous = None
        self.v = 0.0

    def __call__(self, target_m, measured_m):
        if self.previous is not None:
            self.v = 0.8 * self.v + 0.2 * (measured_m - self.previous) / self.dt
        self.previous = measured_m
        error = target_m - measured_m
        self.integral += error * self.dt
        return self.kp * error + self.ki * self.integral - self.kd * self.v


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="pid_on_twin.png", help="PNG to write")
    parser.add_argument("--target-mm", type=float, default=120.0)
    args = parser.parse_args()

    twin = servopneu.Twin(servopneu.load_scenario(AXIS))
    dt, target = 0.002, args.target_mm * 1e-3
    pid = Pid(25.0, 20.0, 2.0, dt)
    t, x, x_meas, volts = [], [], [], []
    for _ in range(1000):  # 2 s
        command = float(np.clip(5.0 + pid(target, twin.sensors["position_m"]), 0.0, 10.0))
        twin.step(dt, command)
        t.append(twin.t_s)
        x.append(twin.state["x_m"])
        x_meas.append(twin.position_m)
        volts.append(command)
    error_mm = (target - x[-1]) * 1e3
    print(f"Python PID on the twin: {args.target_mm:.1f} mm target, final error {error_mm:.3f} mm, "
          f"peak {max(x) * 1e3:.3f} mm")

    fig, (ax_x, ax_u) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    ax_x.plot(t, np.array(x) * 1e3, label="x (true)")
    ax_x.plot(t, np.array(x_meas) * 1e3, label="x (measured)", lw=0.8)
    ax_x.axhline(args.target_mm, ls="--", color="k", lw=0.8, label="target")
    ax_x.set_ylabel("position [mm]")
    ax_x.legend()
    ax_x.set_title("PID in Python on servopneu.Twin")
    ax_u.plot(t, volts)
    ax_u.set_ylabel("valve [V]")
    ax_u.set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(args.out, dpi=80)
    print(f"written to {args.out}")
    if abs(error_mm) > 1.0:
        raise SystemExit("the PID did not bring the piston within 1 mm")


if __name__ == "__main__":
    main()
