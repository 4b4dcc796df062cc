"""A sweep (docs/experiments.md) on a dask.distributed cluster: the grid is checked and
expanded on the client by the C++ loader, its points go to the workers in chunks, each
chunk runs as one C++ batch on the worker (GIL released), and the client writes runs.csv
and summary.json with the same C++ writer as `servopneu sweep`: the same files, byte for
byte, but for the timing fields wall_s, jobs and runs_per_s.

A chunk is a pure function of the base scenario's text and its points' overrides, so a
worker that dies mid-sweep loses nothing: the scheduler reruns its chunks on the workers
left (up to distributed.scheduler.allowed-failures times per chunk), and the results are
the same. Workers need no shared file system, only the servopneu package on their
PYTHONPATH.

    python3 -m servopneu.dask_sweep GRID --out DIR --scheduler tcp://HOST:8786
    python3 -m servopneu.dask_sweep GRID --out DIR --local 2     # a LocalCluster, 2 workers
"""
import argparse
import math
import sys
import tempfile
import time
import uuid

from . import _servopneu as _core
from .dask_cluster import run_on_cluster


def run_chunk(source, base_text, overrides, threads):
    """On a worker: the points (their overrides) of one chunk -> CBOR bytes of their runs."""
    return _core._run_chunk(source, base_text, overrides, threads)


def sweep(grid, client, out=None, chunk_size=None, threads_per_chunk=None, progress=False):
    """Runs the grid file `grid` on the cluster of `client` (a distributed.Client).

    chunk_size: points per task (default: about four chunks per worker thread, so a lost
    worker costs little and the load evens out); threads_per_chunk: C++ threads a chunk
    runs on (default 1: the worker's own threads run chunks side by side).
    Writes out/runs.csv and out/summary.json when `out` is given; returns the summary.
    Raises ScenarioError for a bad grid before anything is submitted."""
    from distributed import as_completed

    plan = _core.SweepPlan(grid)
    n = len(plan)
    worker_threads = sum(w["nthreads"] for w in client.scheduler_info()["workers"].values())
    if worker_threads == 0:
        raise RuntimeError(f"the cluster at {client.scheduler.address} has no workers")
    threads = int(threads_per_chunk or 1)
    if chunk_size is None:
        chunk_size = max(1, math.ceil(n / (4 * worker_threads)))
    bounds = [(b, min(b + chunk_size, n)) for b in range(0, n, chunk_size)]
    token = uuid.uuid4().hex[:8]
    start = time.monotonic()
    futures = [
        client.submit(run_chunk, plan.base_path, plan.base_text, plan.overrides(b, e), threads,
                      key=f"servopneu-sweep-{token}-{b}", pure=False)
        for b, e in bounds
    ]
    size = {f.key: e - b for (b, e), f in zip(bounds, futures)}
    done, last_decile = 0, 0
    for future in as_completed(futures):
        done += size[future.key]
        decile = 10 * done // max(n, 1)
        if progress and decile != last_decile:
            last_decile = decile
            rate = done / max(time.monotonic() - start, 1e-9)
            print(f"dask sweep: {done}/{n} runs done ({rate:.1f} runs/s)", file=sys.stderr,
                  flush=True)
    chunks = client.gather(futures)
    wall_s = time.monotonic() - start
    jobs = worker_threads * threads
    if out is None:
        with tempfile.TemporaryDirectory() as tmp:
            return plan.write(tmp, chunks, wall_s, jobs)
    return plan.write(out, chunks, wall_s, jobs)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python3 -m servopneu.dask_sweep",
                                     description="a sweep grid on a dask.distributed cluster")
    parser.add_argument("grid", help="grid file (TOML, docs/experiments.md)")
    parser.add_argument("--out", required=True, help="output folder for runs.csv and summary.json")
    where = parser.add_mutually_exclusive_group(required=True)
    where.add_argument("--scheduler", help="scheduler address, e.g. tcp://10.0.0.1:8786")
    where.add_argument("--local", type=int, metavar="WORKERS",
                       help="start a LocalCluster of this many one-thread worker processes")
    parser.add_argument("--chunk-size", type=int, default=None, help="points per task")
    parser.add_argument("--jobs", type=int, default=None, help="C++ threads per chunk (default 1)")
    args = parser.parse_args(argv)
    if args.chunk_size is not None and args.chunk_size < 1:
        parser.error("--chunk-size must be at least 1")

    try:
        _core.SweepPlan(args.grid)  # a bad grid is bad input before any cluster is reached
    except _core.ScenarioError as e:
        print(f"servopneu: error: {e}", file=sys.stderr)
        return 2
    code, summary = run_on_cluster(
        "sweep", args.scheduler, args.local,
        lambda client: sweep(args.grid, client, out=args.out, chunk_size=args.chunk_size,
                             threads_per_chunk=args.jobs, progress=True))
    if code != 0:
        return code
    print(f"servopneu: {summary['runs']} runs in {summary['wall_s']:.2f} s on {summary['jobs']} "
          f"Dask worker threads ({summary['runs_per_s']:.1f} runs/s); {summary['passed']} pass "
          f"({100 * summary['pass_rate']:.1f} %: {_core.PASS_CRITERION}); {summary['run_errors']} "
          f"run errors; written to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
