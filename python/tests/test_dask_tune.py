"""The genetic tuner with its evaluations on a dask.distributed LocalCluster of two worker
processes (fixture `client`, conftest.py): the same tuned.toml, tuned_grid.toml,
history.csv and summary.json as a local `servopneu tune` with the same seed (summary.json
but for wall_s and threads); a worker killed while it evaluates a candidate loses no
evaluation; the CLI's `tune --dask` hands over; bad input is refused before anything is
submitted. Run by ctest (label python)."""
import json
import os
import signal
import subprocess
import threading
import time

import pytest

import servopneu
from conftest import CLI, scenario_path

TINY = scenario_path("tuning", "tiny.toml")
PARAMS = ["controller.pid.kp=2:30", "controller.pid.kd=0:0.6"]
SHORT = {"generations": 2, "population": 6, "seed": 3}
FILES = ("tuned.toml", "tuned_grid.toml", "history.csv")
NOT_COMPARED = {"wall_s", "threads"}  # the only fields two equal tunes may differ in


def cli(*args):
    return subprocess.run([CLI, *args], capture_output=True, text=True, timeout=240)


def cli_args(params, options):
    out = []
    for p in params:
        out += ["--param", p]
    for key, value in options.items():
        out += [f"--{key}", str(value)]
    return out


def read(folder, name, mode="r"):
    with open(os.path.join(folder, name), mode) as f:
        return f.read()


def assert_same_tune(a, b):
    for name in FILES:
        assert read(a, name, "rb") == read(b, name, "rb"), name
    sa, sb = (json.loads(read(f, "summary.json")) for f in (a, b))
    assert {k: v for k, v in sa.items() if k not in NOT_COMPARED} == \
        {k: v for k, v in sb.items() if k not in NOT_COMPARED}


def local_tune(cases, params, options, out):
    """The reference: `servopneu tune` when the CLI is built, else the same C++ locally."""
    if CLI and os.path.exists(CLI):
        done = cli("tune", cases, *cli_args(params, options), "--out", out, "--threads", "2")
        assert done.returncode == 0, done.stderr
    else:
        servopneu.tune(cases, params, out=out, threads=2, **options)


def slow_grid(tmp_path):
    """8 cases of 2 s: a candidate's task long enough to kill its worker while it runs."""
    grid = tmp_path / "slow.toml"
    base = scenario_path("robustness", "base", "step.toml")
    grid.write_text(f'[sweep]\nbase = "{base}"\nlaw = "pid"\n\n[grid]\n'
                    'step_mm = [-10.0, -2.0, 2.0, 10.0]\n'
                    '"axis.payload_kg" = [0.0, 2.0]\n'
                    '"run.duration_s" = [2.0]\n')
    return str(grid)


def test_dask_tune_equals_the_local_tune(client, tmp_path):
    local, dask = str(tmp_path / "local"), str(tmp_path / "dask")
    local_tune(TINY, PARAMS, SHORT, local)
    seen = []
    summary = servopneu.tune(TINY, PARAMS, client=client, out=dask, on_generation=seen.append,
                             **SHORT)
    assert summary["threads"] == 2 and summary["evaluations"] > SHORT["population"]
    assert [g["generation"] for g in seen] == [0, 1, 2]
    assert_same_tune(local, dask)
    # Tuning without a client from Python is the same tune as well.
    python_local = str(tmp_path / "python_local")
    servopneu.tune(TINY, PARAMS, out=python_local, threads=1, **SHORT)
    assert_same_tune(local, python_local)


def test_bad_input_is_refused_before_anything_is_submitted(client, tmp_path):
    out = tmp_path / "out"
    with pytest.raises(servopneu.ScenarioError, match="unknown key 'controller.pid.kq'"):
        servopneu.tune(TINY, ["controller.pid.kq=1:2"], client=client, out=str(out), **SHORT)
    with pytest.raises(servopneu.ScenarioError, match="MIN 5 must be smaller than MAX 5"):
        servopneu.tune(TINY, ["controller.pid.kp=5:5"], client=client, out=str(out), **SHORT)
    assert not out.exists()


def test_a_worker_killed_mid_tune_loses_no_evaluation(client, tmp_path):
    grid = slow_grid(tmp_path)
    options = {"generations": 3, "population": 6, "seed": 7}
    dask, local = str(tmp_path / "dask"), str(tmp_path / "local")
    pids = client.run(os.getpid)
    outcome = {}

    def tune_on_the_cluster():
        try:
            outcome["summary"] = servopneu.tune(grid, PARAMS, client=client, out=dask, **options)
        except BaseException as e:  # reported by the assertion below
            outcome["error"] = e

    tuning = threading.Thread(target=tune_on_the_cluster)
    tuning.start()
    # Wait until a worker evaluates a candidate, then kill that worker's process.
    deadline = time.monotonic() + 120
    victim = None
    while victim is None and time.monotonic() < deadline and tuning.is_alive():
        for address, keys in client.processing().items():
            if any(str(k).startswith("servopneu-tune-") for k in keys):
                victim = address
        time.sleep(0.005)
    assert victim is not None, "no candidate was seen running"
    os.kill(pids[victim], signal.SIGKILL)
    tuning.join(timeout=240)
    assert not tuning.is_alive()
    assert "error" not in outcome, outcome.get("error")
    # The scheduler ran the lost candidates again: every evaluation is there, unchanged.
    servopneu.tune(grid, PARAMS, out=local, threads=2, **options)
    assert_same_tune(local, dask)
    restarted = client.run(os.getpid)
    assert pids[victim] not in restarted.values()


def test_the_cli_hands_over_tune_to_dask(client, tmp_path):
    if not CLI or not os.path.exists(CLI):
        pytest.skip("the servopneu CLI is not built")
    local, dask = str(tmp_path / "local"), str(tmp_path / "dask")
    local_tune(TINY, PARAMS, SHORT, local)
    args = cli_args(PARAMS, SHORT)
    done = cli("tune", TINY, *args, "--out", dask, "--dask", client.scheduler.address)
    assert done.returncode == 0, done.stderr
    assert "Dask worker threads" in done.stderr and "tune: generation 2/2" in done.stderr
    assert done.stdout.startswith("controller.pid.kp=") and "written to " + dask in done.stdout
    assert_same_tune(local, dask)
    # Bad input: the CLI's message and exit code, nothing written, no cluster needed.
    bad = str(tmp_path / "bad")
    refused = cli("tune", TINY, "--param", "controller.pid.kq=1:2", "--out", bad, "--dask",
                  "tcp://127.0.0.1:1")
    assert refused.returncode == 2 and "unknown key 'controller.pid.kq'" in refused.stderr
    assert not os.path.exists(bad)
    unreachable = cli("tune", TINY, *args, "--out", bad, "--dask", "tcp://127.0.0.1:1")
    assert unreachable.returncode == 2 and "scheduler" in unreachable.stderr
    assert not os.path.exists(bad)
