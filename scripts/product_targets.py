#!/usr/bin/python3
"""The unit's default law against the positioning targets (docs/control.md, "The product
law: where it stands against its targets"), measured on the product grids with every
sensor it is sold with, and printed as one table.

Sweeps, each with `servopneu sweep` on a copy of the grid that adds one key:
  scenarios/robustness/product.toml and product_long.toml (2736 moves: both directions,
  one count to 150 mm, three axes, 0-10 kg, horizontal and vertical, 4 and 7 bar, spring
  0 and 2 kN/m), once per sensor: the 0.01 mm incremental encoder, the 1 um absolute
  transducer (absolute_ssi), the interpolated fine encoder (fine_incremental);
  scenarios/robustness/product_perturbed.toml (twins that differ from what the unit was
  set up for: friction x0.5 and x2, another valve size, a payload it is not told of).

Every figure is over all the points of its grids, the infeasible ones included (the
sweep's `feasible` column; the table says how many), and judged by the sensor's own count
where the target says so. The targets:
  within one count       |final error| <= 1 count (incremental), >= 99 %
  absolute within 2 um   |true final error| <= 2 um with the absolute transducer, >= 99 %
  fine encoder band      reported: the share within 1, 2, 5 and 10 um, p50 and p95
  overshoot              <= 0.1 mm in >= 99 %, never above 0.5 mm
  settled after profile  p95 <= 0.5 s after the profile's end, moves up to 100 mm (a move
                         that never settles counts as never)
  hold                   peak-to-peak <= 1 count over the hold phase (the last 30 % of the
                         run after the demand's start, docs/metrics.md), on the moves
                         settled before that phase begins (a later one's peak-to-peak is
                         its approach)
  perturbed twins        the sweep's pass criterion, goal >= 95 %

usage: product_targets.py SERVOPNEU OUT_DIR [--jobs N] [--quick] [--pressure-sensors]
                          [--grid-line LINE ...]
  --quick             product_quick.toml instead of product.toml and product_long.toml (a
                      check that the script works, not the figures)
  --pressure-sensors  every axis with the chamber pressure sensors (a product option the
                      law uses: product_smc.flow_gain)
  --grid-line LINE    a line added to every sweep's [grid] (a variant of the law, e.g.
                      '"controller.product_smc.endgame.edge_cross" = [1]'); repeatable
Writes OUT_DIR/<sweep>/ (each sweep's runs.csv and summary.json), OUT_DIR/targets.json
and OUT_DIR/targets.md (the table, also printed). Exit 0 when every sweep ran, whatever
the figures; 2 on bad arguments or a failed sweep.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
GRIDS = os.path.join(ROOT, "scenarios", "robustness")
COUNT_MM = {"incremental": 0.01}  # the targets judged in counts are the incremental's
SENSORS = ("incremental", "absolute_ssi", "fine_incremental")


def fail(message):
    print(f"product_targets: {message}", file=sys.stderr)
    sys.exit(2)


def grid_copy(grid_name, out_dir, extra_lines):
    """The grid with its base made absolute (the copy lives elsewhere) and keys added."""
    source = os.path.join(GRIDS, grid_name)
    lines = []
    with open(source) as f:
        for line in f:
            if line.startswith("base = "):
                base = line.split("=", 1)[1].strip().strip('"')
                line = f'base = "{os.path.join(GRIDS, base)}"\n'
            lines.append(line)
    if not any(line.strip() == "[grid]" for line in lines):
        fail(f"{source}: no [grid] table")
    lines += [line + "\n" for line in extra_lines]
    path = os.path.join(out_dir, grid_name)
    with open(path, "w") as f:
        f.writelines(lines)
    return path


def sweep(servopneu, grid_name, out_dir, jobs, extra_lines, label):
    folder = os.path.join(out_dir, label)
    os.makedirs(folder, exist_ok=True)
    grid = grid_copy(grid_name, folder, extra_lines)
    result = subprocess.run([servopneu, "sweep", grid, "--out", os.path.join(folder, "sweep"),
                             "--jobs", str(jobs)], capture_output=True, text=True)
    if result.returncode != 0:
        fail(f"sweep of {grid_name} ({label}) failed ({result.returncode}): "
             f"{result.stderr.strip()}")
    with open(os.path.join(folder, "sweep", "runs.csv")) as f:
        return list(csv.DictReader(f))


def number(row, key):
    value = row.get(key, "")
    try:
        return float(value)
    except ValueError:
        return math.nan


def share(rows, predicate):
    return sum(1 for r in rows if predicate(r)) / len(rows) if rows else math.nan


def percentile(values, q):
    values = sorted(values)
    if not values:
        return math.nan
    return values[min(len(values) - 1, int(q / 100.0 * len(values)))]


def step_mm(row):
    if row.get("step_mm"):
        return abs(number(row, "step_mm"))
    return abs(number(row, "demand.to_mm") - number(row, "demand.from_mm"))


def figures(rows_by_sensor, perturbed):
    inc = rows_by_sensor["incremental"]
    absolute = rows_by_sensor["absolute_ssi"]
    fine = rows_by_sensor["fine_incremental"]
    count_mm = COUNT_MM["incremental"]
    settled_before_hold = [
        r for r in inc if r["settled"] == "true" and number(r, "profile_end_s") +
        number(r, "settled_after_profile_s") <= number(r, "hold_start_s")]
    up_to_100 = [r for r in inc if step_mm(r) <= 100.0 + 1e-9]
    after = [number(r, "settled_after_profile_s") if r["settled"] == "true" else math.inf
             for r in up_to_100]
    fine_um = [abs(number(r, "final_error_mm")) * 1e3 for r in fine]
    out = {
        "points": len(inc),
        "infeasible_points": sum(1 for r in inc if r.get("feasible") == "false"),
        "within_one_count": share(inc, lambda r: abs(number(r, "final_error_counts")) <= 1),
        "absolute_within_2um": share(absolute,
                                     lambda r: abs(number(r, "final_error_mm")) <= 0.002),
        "fine_within_um": {str(b): share(fine, lambda r, b=b: abs(number(r, "final_error_mm"))
                                         * 1e3 <= b) for b in (1, 2, 5, 10)},
        "fine_p50_um": percentile(fine_um, 50),
        "fine_p95_um": percentile(fine_um, 95),
        "overshoot_within_0_1mm": share(inc, lambda r: number(r, "overshoot_mm") <= 0.1),
        "overshoot_max_mm": max(number(r, "overshoot_mm") for r in inc),
        "overshoot_above_0_5mm": sum(1 for r in inc if number(r, "overshoot_mm") > 0.5),
        "settled_after_profile_p95_s": percentile(after, 95),
        "settled_up_to_100mm": share(up_to_100, lambda r: r["settled"] == "true"),
        "hold_within_one_count": share(settled_before_hold,
                                       lambda r: number(r, "hold_peak_to_peak_mm")
                                       <= count_mm + 1e-12),
        "settled_before_hold": len(settled_before_hold),
        "pass_rate": share(inc, lambda r: r["pass"] == "true"),
        "perturbed_pass_rate": share(perturbed, lambda r: r["pass"] == "true"),
        "perturbed_points": len(perturbed),
    }
    return out


def pct(x):
    return "n/a" if math.isnan(x) else f"{100.0 * x:.1f} %"


def table(f, grids, pressure_note):
    s95 = f["settled_after_profile_p95_s"]
    s95_text = "never (more than 5 % never settle)" if math.isinf(s95) else f"{s95:.2f} s"
    rows = [
        ("end within one count (0.01 mm encoder)", ">= 99 %", pct(f["within_one_count"])),
        ("end within 2 um (1 um absolute transducer)", ">= 99 %", pct(f["absolute_within_2um"])),
        ("fine encoder: end within 1 / 2 / 5 / 10 um", "report",
         " / ".join(pct(f["fine_within_um"][b]) for b in ("1", "2", "5", "10"))
         + f" (p50 {f['fine_p50_um']:.2f} um, p95 {f['fine_p95_um']:.0f} um)"),
        ("overshoot <= 0.1 mm", ">= 99 %", pct(f["overshoot_within_0_1mm"])),
        ("overshoot never above 0.5 mm", "0 moves",
         f"{f['overshoot_above_0_5mm']} moves (max {f['overshoot_max_mm']:.2f} mm)"),
        ("settled p95 after the profile's end, moves <= 100 mm", "<= 0.5 s",
         s95_text + f" ({pct(f['settled_up_to_100mm'])} settle)"),
        (f"hold peak-to-peak <= 1 count ({f['settled_before_hold']} moves settled before "
         "the hold phase)", "all", pct(f["hold_within_one_count"])),
        ("pass (final error within 1 count, overshoot < 0.5 mm, settled)", "",
         pct(f["pass_rate"])),
    ]
    if f["perturbed_points"]:
        rows.append((f"perturbed twins pass ({f['perturbed_points']} points)", ">= 95 %",
                     pct(f["perturbed_pass_rate"])))
    lines = [f"Grids: {', '.join(grids)}{pressure_note}; {f['points']} points per sensor "
             f"({f['infeasible_points']} ask more force than the supply gives).", "",
             "| target | goal | measured |", "|---|---|---|"]
    lines += [f"| {a} | {b} | {c} |" for a, b, c in rows]
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("servopneu")
    parser.add_argument("out_dir")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--pressure-sensors", action="store_true",
                        help="every axis with chamber pressure sensors (a product option)")
    parser.add_argument("--grid-line", action="append", default=[], metavar="LINE",
                        help="a line added to every sweep's [grid], e.g. "
                             "'\"controller.product_smc.endgame.edge_cross\" = [1]' (a variant "
                             "measured without a rebuild); repeatable")
    args = parser.parse_args()
    if not os.access(args.servopneu, os.X_OK):
        fail(f"{args.servopneu}: not an executable")
    if args.jobs < 1:
        fail(f"--jobs {args.jobs}: must be at least 1")
    os.makedirs(args.out_dir, exist_ok=True)
    grids = ["product_quick.toml"] if args.quick else ["product.toml", "product_long.toml"]
    pressures = ['"sensor.pressure_sensors" = [true]'] if args.pressure_sensors else []
    for line in args.grid_line:
        if "=" not in line or not line.split("=", 1)[1].strip().startswith("["):
            fail(f"--grid-line {line!r}: must be a [grid] line, KEY = [VALUE]")
    pressures += args.grid_line
    rows_by_sensor = {}
    for sensor in SENSORS:
        rows = []
        for grid in grids:
            rows += sweep(args.servopneu, grid, args.out_dir, args.jobs,
                          [f'"sensor.kind" = ["{sensor}"]'] + pressures, f"{grid[:-5]}_{sensor}")
        rows_by_sensor[sensor] = rows
    perturbed = [] if args.quick else sweep(args.servopneu, "product_perturbed.toml",
                                            args.out_dir, args.jobs, pressures,
                                            "product_perturbed")
    f = figures(rows_by_sensor, perturbed)
    text = table(f, grids + ([] if args.quick else ["product_perturbed.toml"]),
                 ", every axis with pressure sensors" if args.pressure_sensors else "")
    with open(os.path.join(args.out_dir, "targets.json"), "w") as out:
        json.dump(f, out, indent=2, allow_nan=True)
    with open(os.path.join(args.out_dir, "targets.md"), "w") as out:
        out.write(text)
    print(text, end="")


if __name__ == "__main__":
    main()
