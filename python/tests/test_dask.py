"""Sweeps on a dask.distributed LocalCluster of two worker processes: the same runs.csv
and summary.json as the local sweep, byte for byte but for the timing fields; a worker
killed mid-sweep loses no point; the CLI's --dask hands over. Run by ctest (label python)."""
import json
import os
import signal
import subprocess
import sys
import time

import pytest

import servopneu
from conftest import CLI, SOURCE, scenario_path

QUICK = scenario_path("robustness", "quick.toml")
TIMING = {"wall_s", "jobs", "runs_per_s"}


def summary_without_timing(folder):
    """summary.json's text with the three timing lines left out, and the parsed rest."""
    with open(os.path.join(folder, "summary.json")) as f:
        text = f.read()
    lines = [line for line in text.splitlines()
             if not any(line.strip().startswith(f'"{key}"') for key in TIMING)]
    parsed = {k: v for k, v in json.loads(text).items() if k not in TIMING}
    return lines, parsed


def assert_same_sweep(a, b):
    with open(os.path.join(a, "runs.csv"), "rb") as fa, open(os.path.join(b, "runs.csv"), "rb") as fb:
        assert fa.read() == fb.read()
    assert summary_without_timing(a) == summary_without_timing(b)


def local_sweep(grid, out):
    """The reference: `servopneu sweep` when the CLI is built, else the same C++ call."""
    if CLI and os.path.exists(CLI):
        done = subprocess.run([CLI, "sweep", grid, "--out", out, "--jobs", "2"],
                              capture_output=True, text=True, timeout=240)
        assert done.returncode == 0, done.stderr
    else:
        servopneu.SweepPlan(grid).run_local(out, 2)


def slow_grid(tmp_path):
    """48 runs of 20 s: chunks long enough to kill a worker while it runs one (runs of 2 s
    in chunks of 6 took some 15 ms a chunk, so a kill 50 ms after one was seen running
    could come after every chunk had ended, and the test then failed with nothing lost)."""
    grid = tmp_path / "slow.toml"
    base = scenario_path("robustness", "base", "step.toml")
    grid.write_text(f'[sweep]\nbase = "{base}"\nlaw = "smc_fig17_18"\n\n[grid]\n'
                    'step_mm = [1.0, 5.0, 10.0, 20.0]\n'
                    '"axis.payload_kg" = [0.0, 0.5, 1.0, 2.0]\n'
                    '"axis.inclination_deg" = [0.0, 45.0, 90.0]\n'
                    '"run.duration_s" = [20.0]\n')
    return str(grid)


def test_dask_sweep_equals_the_local_sweep(client, tmp_path):
    local, dask = str(tmp_path / "local"), str(tmp_path / "dask")
    local_sweep(QUICK, local)
    summary = servopneu.sweep(QUICK, client, out=dask, chunk_size=3)
    assert summary["runs"] == 8 and summary["jobs"] == 2
    assert_same_sweep(local, dask)


def test_a_bad_grid_is_refused_before_anything_runs(client, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(f'[sweep]\nbase = "{scenario_path("robustness", "base", "step.toml")}"\n'
                   '[grid]\n"axis.payload_kg" = [-1.0]\n')
    with pytest.raises(servopneu.ScenarioError, match="axis.payload_kg"):
        servopneu.sweep(str(bad), client, out=str(tmp_path / "out"))
    assert not (tmp_path / "out").exists()


def test_a_worker_killed_mid_sweep_loses_no_point(client, tmp_path):
    grid = slow_grid(tmp_path)
    from servopneu.dask_sweep import run_chunk
    plan = servopneu.SweepPlan(grid)
    bounds = [(b, min(b + 12, len(plan))) for b in range(0, len(plan), 12)]
    futures = [client.submit(run_chunk, plan.base_path, plan.base_text, plan.overrides(b, e), 1,
                             pure=False) for b, e in bounds]
    pids = client.run(os.getpid)
    # Wait until a chunk is running on a worker, then kill that worker's process.
    deadline = time.monotonic() + 60
    victim = None
    while victim is None and time.monotonic() < deadline:
        for address, keys in client.processing().items():
            if keys:
                victim = address
        time.sleep(0.01)
    assert victim is not None
    time.sleep(0.05)
    os.kill(pids[victim], signal.SIGKILL)
    chunks = client.gather(futures)
    rerun = client.run_on_scheduler(
        lambda dask_scheduler: sum(dask_scheduler.tasks[f.key].suspicious for f in futures))
    assert rerun >= 1  # the scheduler saw a chunk lost with its worker and ran it again
    dask, local = str(tmp_path / "dask"), str(tmp_path / "local")
    plan.write(dask, chunks, 1.0, 2)
    plan.run_local(local, 2)
    assert_same_sweep(local, dask)


def test_the_cli_hands_over_to_dask(client, tmp_path):
    if not CLI or not os.path.exists(CLI):
        pytest.skip("the servopneu CLI is not built")
    local, dask = str(tmp_path / "local"), str(tmp_path / "dask")
    local_sweep(QUICK, local)
    done = subprocess.run([CLI, "sweep", QUICK, "--out", dask, "--dask", client.scheduler.address],
                          capture_output=True, text=True, timeout=240)
    assert done.returncode == 0, done.stderr
    assert "Dask worker threads" in done.stdout
    assert_same_sweep(local, dask)
    refused = subprocess.run([CLI, "sweep", QUICK, "--out", str(tmp_path / "x"), "--dask",
                              "tcp://127.0.0.1:1"], capture_output=True, text=True, timeout=120)
    assert refused.returncode != 0 and "scheduler" in refused.stderr
