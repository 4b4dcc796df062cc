"""The Python API against the C++ it binds: the loader's checks and messages, runs bit
for bit equal to the CLI's, batches equal to single runs, the Twin equal to an open-loop
run, the Unit in the loop, pickling. Run by ctest (label python)."""
import csv
import os
import pickle
import subprocess
import threading
import time

import numpy as np
import pytest

import servopneu
from conftest import CLI, scenario_path

PULSE = scenario_path("open_loop", "valve_pulse.toml")
STEP = scenario_path("robustness", "base", "step.toml")


def cli(*args):
    if not CLI or not os.path.exists(CLI):
        pytest.skip("the servopneu CLI is not built")
    return subprocess.run([CLI, *args], capture_output=True, text=True, timeout=120)


def closed_step(**overrides):
    keys = {"run.duration_s": 0.6, "demand.to_mm": 110.0}
    keys.update(overrides)
    return servopneu.load_scenario(STEP, keys)


# ---- scenarios ------------------------------------------------------------------------

def test_bad_value_names_file_line_and_key_as_the_cli_does(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[axis]\npreset = "dsnu25"\npayload_kg = -3.0\n')
    with pytest.raises(servopneu.ScenarioError) as caught:
        servopneu.load_scenario(str(bad))
    e = caught.value
    assert isinstance(e, ValueError)
    assert (e.file, e.line, e.key) == (str(bad), 3, "axis.payload_kg")
    assert "out of range" in str(e) and "allowed" in str(e)
    run = cli("run", str(bad), "--out", str(tmp_path / "out"))
    assert run.returncode == 2
    assert run.stderr.strip() == f"servopneu: error: {e}"


def test_unknown_key_and_bad_override_are_named():
    with pytest.raises(servopneu.ScenarioError) as caught:
        servopneu.load_scenario(PULSE, ["axis.payload_kgg=1.0"])
    assert caught.value.file == "--set" and caught.value.key == "axis.payload_kgg"
    assert "did you mean" in str(caught.value)
    with pytest.raises(servopneu.ScenarioError) as caught:
        servopneu.load_scenario(PULSE, {"sensor.kind": "laser"})
    assert caught.value.key == "sensor.kind" and "unknown choice" in str(caught.value)


def test_from_dict_checks_like_a_file():
    with pytest.raises(servopneu.ScenarioError) as caught:
        servopneu.Scenario.from_dict({"axis": {"payload_kg": 1e9}})
    assert caught.value.file == "<dict>" and caught.value.line is None
    assert caught.value.key == "axis.payload_kg"
    with pytest.raises(servopneu.ScenarioError, match="unknown key 'axis.no_such_key'"):
        servopneu.Scenario.from_dict({"axis": {"no_such_key": 1}})


def test_dict_toml_and_pickle_round_trips_keep_the_scenario():
    s = servopneu.load_scenario(PULSE, {"axis.payload_kg": 0.3, "sensor.kind": "absolute_ssi"})
    assert s.to_dict()["axis"]["payload_kg"] == 0.3
    assert s.to_dict()["sensor"]["kind"] == "absolute_ssi"
    assert s.parameters["axis"]["payload_kg"] == 0.3
    for copy in (servopneu.Scenario.from_dict(s.to_dict()),
                 servopneu.Scenario.from_toml(s.to_toml()),
                 pickle.loads(pickle.dumps(s))):
        assert copy.parameters == s.parameters
        assert copy.to_dict() == s.to_dict()
    again = pickle.loads(pickle.dumps(closed_step()))
    assert np.array_equal(servopneu.run(again).trace.data, servopneu.run(closed_step()).trace.data)
    flat = servopneu.Scenario.from_dict({"axis.preset": "dsnu25", "run.duration_s": 0.2})
    assert flat.duration_s == 0.2 and not flat.closed_loop
    assert closed_step().closed_loop


def test_keys_lists_the_scenario_keys():
    keys = {k["key"]: k for k in servopneu.keys()}
    assert "axis.payload_kg" in keys and keys["axis.payload_kg"]["unit"] == "kg"
    assert len(keys) > 100


# ---- runs -----------------------------------------------------------------------------

def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(x) for x in row] for row in rows[1:]])


def test_open_loop_run_equals_the_cli_trace_bit_for_bit(tmp_path):
    result = servopneu.run(servopneu.load_scenario(PULSE))
    assert result.trace.columns[0] == "t_s" and "x_m" in result.trace
    assert len(result.trace) == 501
    out = tmp_path / "out"
    assert cli("run", PULSE, "--out", str(out)).returncode == 0
    columns, data = read_csv(out / "trace.csv")
    assert columns == result.trace.columns
    assert np.array_equal(data, result.trace.data)


def test_closed_loop_run_has_the_metrics():
    result = servopneu.run(closed_step())
    assert set(servopneu.metric_keys()) <= set(result.metrics)
    assert abs(result.metrics["final_error_mm"]) < 0.1
    assert result.trace["x_m"][-1] == pytest.approx(0.110, abs=1e-4)
    assert result.passed == (result.failure == "")


def test_run_batch_equals_single_runs():
    scenarios = [closed_step(**{"axis.payload_kg": m}) for m in (0.0, 0.5, 1.0, 2.0)]
    batch = servopneu.run_batch(scenarios, threads=2)
    n, _, columns = batch.trace.shape
    assert (n, columns) == (4, len(scenarios[0].columns))
    for i, s in enumerate(scenarios):
        single = servopneu.run(s)
        assert batch.rows[i] == len(single.trace)
        assert np.array_equal(batch.trace[i, : batch.rows[i]], single.trace.data)
        for key in servopneu.metric_keys():
            want = float(single.metrics[key]) if single.metrics[key] is not None else np.nan
            assert np.array_equal(batch.metrics[key][i], want, equal_nan=True), key
        assert batch.passed[i] == single.passed
        assert batch.failure[i] == single.failure
    lean = servopneu.run_batch(scenarios, threads=1, trace=False)
    assert lean.trace.shape[0] == 0
    for key in servopneu.metric_keys():
        assert np.array_equal(lean.metrics[key], batch.metrics[key], equal_nan=True)


def test_run_batch_releases_the_gil():
    # Long enough to watch on a quiet machine too (24 runs of 2 s took 41 ms on a fresh
    # Debian root, under the 50 ms this test needs to judge).
    scenarios = [closed_step(**{"run.duration_s": 4.0, "axis.payload_kg": 0.05 * i}) for i in range(96)]
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    start = time.monotonic()
    servopneu.run_batch(scenarios, threads=1, trace=False)
    end = time.monotonic()
    stop.set()
    counter.join()
    # The Python thread kept running while the batch ran: the GIL was released (held, the
    # thread could not append a single tick between the call's start and its end).
    inside = [t for t in ticks if start + 0.005 < t < end - 0.005]
    assert end - start > 0.05 and len(inside) >= 3, (end - start, len(inside))


def test_run_batch_refuses_mixed_kinds():
    with pytest.raises(ValueError, match="one kind of run"):
        servopneu.run_batch([closed_step(), servopneu.load_scenario(PULSE)])


# ---- Twin and Unit --------------------------------------------------------------------

@pytest.mark.parametrize("long_steps", ["true", "false"])
def test_twin_stepped_from_python_equals_the_open_loop_run(long_steps):
    # integrator.long_steps = auto takes the long steps in the open-loop run but not in the
    # Twin (whose caller may close a loop, docs/twin.md): equal when forced either way.
    s = servopneu.load_scenario(PULSE, [f"integrator.long_steps={long_steps}"])
    reference = servopneu.run(s).trace
    twin = servopneu.Twin(s)
    volts = reference["valve_cmd_v"]
    x, x_meas = [twin.state["x_m"]], [twin.position_m]
    for k in range(len(reference) - 1):
        twin.step(s.period_s, volts[k])
        x.append(twin.state["x_m"])
        x_meas.append(twin.sensors["position_m"])
    assert np.array_equal(np.array(x), reference["x_m"])
    assert np.array_equal(np.array(x_meas), reference["x_meas_m"])
    with pytest.raises(ValueError, match="allowed: 0 to 10 V"):
        twin.step(0.002, 11.0)
    twin.reset(0.05)
    assert twin.state["x_m"] == 0.05 and twin.t_s == 0.0


def test_unit_positions_the_twin_with_its_parameters_by_name():
    unit = servopneu.Unit(closed_step())
    parameters = unit.parameters
    assert len(parameters) > 20
    name = next(iter(parameters))
    assert unit.parameter(name) == parameters[name]
    with pytest.raises(KeyError, match="unknown unit parameter"):
        unit.set_parameters({"no_such_parameter": 1.0})
    unit.enable()
    unit.step(50)
    assert unit.state["enabled"]
    with pytest.raises(RuntimeError, match="while the drive is enabled"):
        unit.set_parameters({name: parameters[name]})
    unit.move_to(0.110)
    rows = unit.step(500)  # 1 s
    assert rows.shape == (500, len(unit.columns))
    assert unit.state["x_m"] == pytest.approx(0.110, abs=1e-4)
    assert rows[-1, unit.columns.index("x_m")] == pytest.approx(0.110, abs=1e-4)
