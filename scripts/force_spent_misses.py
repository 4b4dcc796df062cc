#!/usr/bin/python3
"""The large misses of a product_targets.py run, each run again to see whether the supply's
force was spent (docs/product-law-log.md, "The large misses").

usage: force_spent_misses.py SERVOPNEU TARGETS_DIR [--counts N]

TARGETS_DIR is the output of scripts/product_targets.py. Every feasible point of the
incremental encoder's grids (product.toml, product_long.toml) that ends more than N counts
off (default 50) without an overshoot above 0.5 mm is run again with `servopneu run` on the
grid's base scenario and its point's keys; its last trace row says where the chambers are.
A miss is "force spent" when the chamber that drives towards the target is within 0.2 bar of
the supply and the other within 0.2 bar of the atmosphere: no command can push harder.
"""
import argparse
import csv
import json
import pathlib
import subprocess
import sys
import tempfile
import tomllib

GRIDS = ("product_incremental", "product_long_incremental")
SPENT_PA = 0.2e5
QUOTED = ("axis.preset", "sensor.kind")


def swept_base(folder):
    # The base scenario of the grid copy that product_targets.py swept in this folder (it
    # made the base absolute there).
    copies = list(folder.glob("*.toml"))
    if len(copies) != 1:
        sys.exit(f"force_spent_misses.py: {folder}: expected the one grid copy of "
                 f"product_targets.py, found {len(copies)}")
    with open(copies[0], "rb") as f:
        return pathlib.Path(tomllib.load(f)["sweep"]["base"])


def point_keys(columns):
    # The grid's keys are the columns before the metrics; step_mm is folded into demand.to_mm.
    keys = columns[1:columns.index("final_error_mm")]
    return [k for k in keys if k != "step_mm"]


def last_row(trace_path):
    with open(trace_path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        last = None
        for last in reader:
            pass
    return dict(zip(header, last))


def rerun(servopneu, base, row, keys, out_dir):
    args = [servopneu, "run", str(base), "--out", str(out_dir), "--set", "controller.law=product_smc"]
    for k in keys:
        value = f'"{row[k]}"' if k in QUOTED else row[k]
        args += ["--set", f"{k}={value}"]
    subprocess.run(args, stdout=subprocess.DEVNULL, check=True)
    end = last_row(out_dir / "trace.csv")
    atmosphere_pa = json.loads((out_dir / "summary.json").read_text())["parameters"]["supply"][
        "atmospheric_pressure_pa"]
    return end, atmosphere_pa


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("servopneu")
    parser.add_argument("targets_dir", type=pathlib.Path)
    parser.add_argument("--counts", type=float, default=50.0)
    a = parser.parse_args()
    misses = spent = 0
    with tempfile.TemporaryDirectory() as tmp:
        out_dir = pathlib.Path(tmp) / "run"
        for grid in GRIDS:
            runs = a.targets_dir / grid / "sweep" / "runs.csv"
            if not runs.exists():
                sys.exit(f"force_spent_misses.py: {runs} not found (run scripts/product_targets.py first)")
            base = swept_base(a.targets_dir / grid)
            with open(runs, newline="") as f:
                reader = csv.DictReader(f)
                rows = list(reader)
                columns = reader.fieldnames
            keys = point_keys(columns)
            for row in rows:
                if row["pass"] == "true" or row["feasible"] != "true":
                    continue
                if abs(float(row["final_error_counts"])) <= a.counts or float(row["overshoot_mm"]) > 0.5:
                    continue
                end, atmosphere_pa = rerun(a.servopneu, base, row, keys, out_dir)
                supply_pa = float(row["supply.pressure_bar_gauge"]) * 1e5 + atmosphere_pa
                towards_plus = float(row["demand.to_mm"]) * 1e-3 > float(end["x_m"])
                pa, pb = float(end["pa_pa"]), float(end["pb_pa"])
                drive, other = (pa, pb) if towards_plus else (pb, pa)
                is_spent = drive > supply_pa - SPENT_PA and other < atmosphere_pa + SPENT_PA
                misses += 1
                spent += is_spent
                print(f"{grid}: {row['axis.preset']} {row['supply.pressure_bar_gauge']} bar "
                      f"{row['axis.payload_kg']} kg {row['axis.inclination_deg']} deg spring "
                      f"{row['axis.spring_n_per_m']} N/m, {row['demand.from_mm']} -> "
                      f"{row['demand.to_mm']} mm: {row['final_error_counts']} counts, chambers "
                      f"{drive / 1e5:.2f} / {other / 1e5:.2f} bar abs (supply {supply_pa / 1e5:.2f})"
                      f"{', force spent' if is_spent else ''}")
    print(f"{misses} misses above {a.counts:g} counts without an overshoot above 0.5 mm; "
          f"{spent} with the supply's force spent")


if __name__ == "__main__":
    main()
