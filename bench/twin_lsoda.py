#!/usr/bin/python3
"""The physics twin's equations (docs/twin.md, plant/axis_dynamics.cpp) for the open-loop
case of scenarios/open_loop/valve_pulse.toml -- dsnu25 with 1 kg payload, polytropic
chambers, ISO 6358 flow with the laminar branch, MPYE spool (2nd order), LuGre friction,
end stops -- integrated with scipy's solve_ivp(method='LSODA') in one call per stretch of
equal valve command (held per 2 ms period), writing the trace at the periods as CSV. The
whole-process baseline of bench/run_vs_lsoda.py. Parameters: plant/axis_params.hpp's
defaults with the dsnu25 preset as of this file's commit.

usage: twin_lsoda.py DURATION_S OUT_CSV
"""
import math
import sys

import numpy as np
from scipy.integrate import solve_ivp

# Cylinder (dsnu25) and load.
BORE, ROD, STROKE = 0.025, 0.010, 0.200
DEAD_A = DEAD_B = 10e-6
MASS = 0.2 + 1.0  # moving mass + payload
K_STOP, C_STOP, DEPTH_C = 1e7, 2e3, 0.1e-3
AA = math.pi * BORE**2 / 4
AB = math.pi * (BORE**2 - ROD**2) / 4
# Gas, polytropic.
R, T = 287.0, 293.15
RT = R * T
ALPHA_IN, ALPHA_OUT, ALPHA = 1.4, 1.0, 1.2
P_ATM = 1.013e5
P_S = 6e5 + P_ATM
P_FLOOR = 100.0
# Valve: MPYE, ISO 6358.
C_MAX, B, R_LAM = 2.83e-8, 0.25, 0.999
OMEGA = 2 * math.pi * 100.0
ZETA = 0.7
OVERLAP, LEAK = 0.015, 1e-11
RHO0 = 1.185 * math.sqrt(293.15 / T)
PHI_LAM = math.sqrt(max(1 - ((R_LAM - B) / (1 - B)) ** 2, 0.0))
SLOPE_LAM = PHI_LAM / (1 - R_LAM)
# LuGre friction.
F_S, F_C, VISC, V_S = 25.0, 18.0, 60.0, 0.01
SIGMA0 = 1e6
SIGMA1 = 2 * math.sqrt(SIGMA0 * MASS)

TICK_S = 0.002


def phi(r):
    if r > R_LAM:
        return SLOPE_LAM * (1 - r)
    if r <= B:
        return 1.0
    s = (r - B) / (1 - B)
    return math.sqrt(max(1 - s * s, 0.0))


def mdot(c, p1, p2):
    if c <= 0:
        return 0.0
    if p1 >= p2:
        return c * RHO0 * p1 * phi(p2 / p1) if p1 > 0 else 0.0
    return -c * RHO0 * p2 * phi(p1 / p2) if p2 > 0 else 0.0


def stribeck(v):
    s2 = (v / V_S) ** 2
    return F_C + (F_S - F_C) * math.exp(-s2)


def stop_force(x, v):
    depth = -x if x < 0 else x - STROKE
    if depth <= 0:
        return 0.0
    damping = C_STOP * min(depth / DEPTH_C, 1.0)
    if x < 0:
        return max(K_STOP * depth - damping * v, 0.0)
    return min(-K_STOP * depth - damping * v, 0.0)


def chamber(c_in, c_out, p, supply):
    from_supply = mdot(c_in, supply, p)
    to_exhaust = mdot(c_out, p, P_ATM)
    m_in = max(from_supply, 0.0) + max(-to_exhaust, 0.0)
    m_out = max(-from_supply, 0.0) + max(to_exhaust, 0.0)
    return m_in, m_out


def rhs(t, s, volts_at):
    x, v, pa, pb, y, dy, z = s
    pa = max(pa, P_FLOOR)
    pb = max(pb, P_FLOOR)
    u_n = (min(max(volts_at(t), 0.0), 10.0) - 5.0) / 5.0
    travel = min(abs(y), 1.0)
    open_c = LEAK + C_MAX * max(travel - OVERLAP, 0.0) / (1 - OVERLAP)
    sa = bexh = sb = aexh = LEAK
    if y > 0:
        sa = bexh = open_c
    elif y < 0:
        sb = aexh = open_c
    ina, outa = chamber(sa, aexh, pa, P_S)
    inb, outb = chamber(sb, bexh, pb, P_S)
    va = max(DEAD_A + AA * x, 1e-8)
    vb = max(DEAD_B + AB * (STROKE - x), 1e-8)
    dpa = (RT * (ALPHA_IN * ina - ALPHA_OUT * outa) - ALPHA * pa * AA * v) / va
    dpb = (RT * (ALPHA_IN * inb - ALPHA_OUT * outb) + ALPHA * pb * AB * v) / vb
    applied = pa * AA - pb * AB - P_ATM * (AA - AB) + stop_force(x, v)
    dz = v - SIGMA0 * abs(v) / stribeck(v) * z
    friction = SIGMA0 * z + SIGMA1 * dz + VISC * v
    ddy = OMEGA**2 * (u_n - y) - 2 * ZETA * OMEGA * dy
    return [v, (applied - friction) / MASS, dpa, dpb, dy, ddy, dz]


def main():
    duration_s = float(sys.argv[1])
    out_csv = sys.argv[2]
    ticks = int(round(duration_s / TICK_S))

    # The command chosen at a period's start is held through it (zero-order hold); the
    # integration restarts where it changes, so that LSODA cannot step over a pulse.
    volts = np.array([5.6 if 0.1 - 1e-12 <= k * TICK_S < 0.11 - 1e-12 else 5.0
                      for k in range(ticks + 1)])
    # At rest at 0.1 m, the chambers at the mean level balancing no load.
    x0 = 0.1
    mean = 0.5 * (P_S + P_ATM)
    pb0 = (2 * mean * AA - P_ATM * (AA - AB)) / (AA + AB)
    pa0 = 2 * mean - pb0
    state = [x0, 0.0, pa0, pb0, 0.0, 0.0, 0.0]
    rows = [state]
    start = 0
    while start < ticks:
        end = start + 1
        while end < ticks and volts[end] == volts[start]:
            end += 1
        u = volts[start]
        sol = solve_ivp(rhs, (start * TICK_S, end * TICK_S), state, method="LSODA",
                        t_eval=np.arange(start + 1, end + 1) * TICK_S, args=(lambda t: u,),
                        rtol=1e-8, atol=[1e-10, 1e-8, 1e-3, 1e-3, 1e-8, 1e-6, 1e-12])
        if not sol.success:
            sys.exit("twin_lsoda: " + sol.message)
        rows.extend(sol.y.T)
        state = sol.y[:, -1]
        start = end
    y = np.array(rows)
    t = np.arange(ticks + 1) * TICK_S
    table = np.column_stack([t, volts, y[:, 0], y[:, 1], y[:, 2], y[:, 3]])
    np.savetxt(out_csv, table, delimiter=",", header="t_s,valve_cmd_v,x_m,v_m_s,pa_pa,pb_pa",
               comments="", fmt="%.17g")


if __name__ == "__main__":
    main()
