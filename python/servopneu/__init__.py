"""servopneu: the servopneumatic twin and positioning unit from Python (docs/python.md).

Everything runs the project's C++ (sim/): the scenario loader and its checks, the twin,
the firmware unit, the metrics and the pass criterion. SI units throughout (m, s, Pa, V).
"""

from . import _servopneu as _core
from ._servopneu import (PASS_CRITERION, Scenario, ScenarioError, SweepPlan, TunePlan, Twin,
                         Unit, default_threads, keys, load_scenario, metric_keys)

__all__ = ["BatchResult", "PASS_CRITERION", "Result", "Scenario", "ScenarioError", "SweepPlan",
           "Trace", "TunePlan", "Twin", "Unit", "default_threads", "keys", "load_scenario",
           "metric_keys", "run", "run_batch", "sweep", "tune"]


class Trace:
    """A run's trace: `data` (rows x columns, float64), columns by name: trace["x_m"]."""

    def __init__(self, columns, data):
        self.columns = list(columns)
        self.data = data
        self._index = {name: i for i, name in enumerate(self.columns)}

    def __getitem__(self, name):
        try:
            return self.data[:, self._index[name]]
        except KeyError:
            raise KeyError(f"no column {name!r}; the columns are {', '.join(self.columns)}") from None

    def __contains__(self, name):
        return name in self._index

    def __len__(self):
        return self.data.shape[0]

    def keys(self):
        return list(self.columns)


class Result:
    """One run: trace (Trace), metrics (dict, docs/metrics.md), summary (summary.json),
    failure (why the run fails PASS_CRITERION, empty if it passes), passed."""

    def __init__(self, columns, data, summary, failure):
        self.trace = Trace(columns, data)
        self.summary = summary
        self.metrics = summary.get("metrics", {})
        self.failure = failure
        self.passed = failure == ""


class BatchResult:
    """run_batch's outputs, batch dimension first: trace (n, rows, columns; NaN after a
    run's last row), rows (n,), metrics {key: (n,)} (NaN where a run has none; settled as
    1.0/0.0), passed (n,) by PASS_CRITERION, failure and error (lists of n)."""

    def __init__(self, out):
        self.columns = list(out["columns"])
        self.trace = out["trace"]
        self.rows = out["rows"]
        self.metrics = out["metrics"]
        self.passed = out["passed"]
        self.failure = out["failure"]
        self.error = out["error"]
        self._index = {name: i for i, name in enumerate(self.columns)}

    def __len__(self):
        return len(self.rows)

    def column(self, name):
        """One column of every run: (n, rows)."""
        return self.trace[:, :, self._index[name]]

    def result(self, i):
        """Run i's trace as a Trace."""
        return Trace(self.columns, self.trace[i, : self.rows[i]])


def run(scenario):
    """Runs one scenario (open or closed loop) -> Result. The GIL is released while it runs."""
    out = _core._run(scenario)
    return Result(out["columns"], out["data"], out["summary"], out["failure"])


def run_batch(scenarios, threads=None, trace=True):
    """Runs many scenarios of one kind on a C++ thread pool (threads=None: all cores) with
    the GIL released, into arrays allocated before the runs start -> BatchResult.
    trace=False keeps only the metrics (large batches). A run that fails does not stop the
    batch: its error is in BatchResult.error."""
    scenarios = list(scenarios)
    return BatchResult(_core._run_batch(scenarios, 0 if threads is None else int(threads), bool(trace)))


def sweep(grid, client, out=None, chunk_size=None, threads_per_chunk=None):
    """A grid file (docs/experiments.md) on a dask.distributed cluster -> summary dict; with
    `out`, DIR/runs.csv and DIR/summary.json as `servopneu sweep` writes them. See
    servopneu.dask_sweep.sweep."""
    from .dask_sweep import sweep as _sweep
    return _sweep(grid, client, out=out, chunk_size=chunk_size, threads_per_chunk=threads_per_chunk)


def tune(cases, params, client=None, out=None, **options):
    """`servopneu tune` from Python: the genetic tuner over the cases of a grid (or one
    scenario) file -> summary dict; with `out`, DIR/tuned.toml, tuned_grid.toml, history.csv
    and summary.json as the CLI writes them. client=None tunes on this machine's threads; a
    distributed.Client evaluates each generation's candidates on its workers, with the same
    result. Options (the CLI's): overrides, holdout, generations, population, seed,
    quantile, quantile_weight, fail_weight, threads, threads_per_candidate, progress,
    on_generation. See servopneu.dask_tune.tune."""
    from .dask_tune import tune as _tune
    return _tune(cases, params, client=client, out=out, **options)
