"""`servopneu tune` (docs/experiments.md "Tuning") with the genetic algorithm's evaluations
on a dask.distributed cluster: the request is checked on the client by the C++ of the CLI
(the same messages), the algorithm runs on the client, and each generation's candidates go
to the workers as tasks, one candidate (all its cases) per task; the client writes
tuned.toml, tuned_grid.toml, history.csv and summary.json with the CLI's writer. With the
same seed and options the files equal a local `servopneu tune`'s, byte for byte, but for
summary.json's wall_s and threads.

A task is a pure function of what it carries (the base scenario's text, the cases'
overrides with the candidate's values, the cost's options), and each cost lands in its
candidate's slot: a worker that dies mid-tune loses no evaluation, the scheduler runs its
tasks again on the workers left, and the result does not change.

    python3 -m servopneu.dask_tune CASES --param KEY=MIN:MAX ... --out DIR --scheduler tcp://HOST:8786
    python3 -m servopneu.dask_tune CASES --param KEY=MIN:MAX ... --out DIR --local 2
"""
import argparse
import itertools
import sys
import uuid

from . import _servopneu as _core
from .dask_cluster import run_on_cluster


def evaluate_candidate(source, base_text, case_overrides, cost, threads):
    """On a worker: one candidate's robust cost over its cases (the overrides of each)."""
    return _core._candidate_cost(source, base_text, case_overrides, cost, threads)


def dask_evaluator(plan, client, threads=1):
    """A generation's candidates -> their costs, in order, computed on the cluster."""
    token = uuid.uuid4().hex[:8]
    generation = itertools.count()

    def evaluate(candidates):
        g = next(generation)
        futures = [
            client.submit(evaluate_candidate, plan.base_path, plan.base_text,
                          plan.candidate_overrides(values), plan.cost_options, threads,
                          key=f"servopneu-tune-{token}-{g}-{i}", pure=False)
            for i, values in enumerate(candidates)
        ]
        return [float(cost) for cost in client.gather(futures)]

    return evaluate


def plan_tune(cases, params, overrides=(), holdout=None, generations=20, population=24, seed=1,
              quantile=90.0, quantile_weight=1.0, fail_weight=5.0, threads=None):
    """The request checked as `servopneu tune` checks it (ScenarioError with its message)."""
    return _core.TunePlan(str(cases), [str(p) for p in params], [str(o) for o in overrides],
                          "" if holdout is None else str(holdout), int(generations),
                          int(population), int(seed), float(quantile), float(quantile_weight),
                          float(fail_weight), 0 if threads is None else int(threads))


def worker_threads(client):
    n = sum(w["nthreads"] for w in client.scheduler_info()["workers"].values())
    if n == 0:
        raise RuntimeError(f"the cluster at {client.scheduler.address} has no workers")
    return n


def tune(cases, params, client=None, out=None, overrides=(), holdout=None, generations=20,
         population=24, seed=1, quantile=90.0, quantile_weight=1.0, fail_weight=5.0,
         threads=None, threads_per_candidate=None, progress=None, on_generation=None):
    """Tunes `params` ("section.key=MIN:MAX") over the cases of a grid or scenario file ->
    summary dict (summary.json's content); with `out`, writes the CLI's four files there.

    client: a distributed.Client whose workers evaluate each generation's candidates
    (None: this machine's C++ threads). threads: local threads for the checks and the
    final judgement of the initial and tuned values (None: all cores);
    threads_per_candidate: C++ threads of one candidate's cases on a worker (default 1).
    progress: "bar" or "lines" on stderr; on_generation: callable(dict) after each one.
    Raises ScenarioError for bad input before anything runs or is submitted."""
    plan = plan_tune(cases, params, overrides, holdout, generations, population, seed, quantile,
                     quantile_weight, fail_weight, threads)
    evaluate, reported = None, 0
    if client is not None:
        per_candidate = int(threads_per_candidate or 1)
        evaluate = dask_evaluator(plan, client, per_candidate)
        reported = worker_threads(client) * per_candidate
    done = plan.tune("" if out is None else str(out), evaluate, progress or "", on_generation,
                     reported)
    return done["summary"]


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python3 -m servopneu.dask_tune",
                                     description="servopneu tune on a dask.distributed cluster")
    parser.add_argument("cases", help="grid file (the cases) or one closed-loop scenario (TOML)")
    parser.add_argument("--param", action="append", required=True,
                        help="a key to tune and its bounds: section.key=MIN:MAX")
    parser.add_argument("--set", action="append", default=[], help="override a key in every case")
    parser.add_argument("--out", required=True, help="output folder")
    parser.add_argument("--holdout", default=None, help="a grid the tuned values are judged on too")
    parser.add_argument("--generations", type=int, default=20)
    parser.add_argument("--population", type=int, default=24)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--quantile", type=float, default=90.0)
    parser.add_argument("--quantile-weight", type=float, default=1.0)
    parser.add_argument("--fail-weight", type=float, default=5.0)
    parser.add_argument("--jobs", type=int, default=None,
                        help="C++ threads per candidate on a worker (default 1)")
    parser.add_argument("--progress", action="store_true",
                        help="draw the progress bar even when stderr is not a terminal")
    where = parser.add_mutually_exclusive_group(required=True)
    where.add_argument("--scheduler", help="scheduler address, e.g. tcp://10.0.0.1:8786")
    where.add_argument("--local", type=int, metavar="WORKERS",
                       help="start a LocalCluster of this many one-thread worker processes")
    args = parser.parse_args(argv)
    if args.jobs is not None and args.jobs < 1:
        parser.error("--jobs must be at least 1")

    try:  # bad input is refused before any cluster is reached, as the CLI refuses it
        plan = plan_tune(args.cases, args.param, args.set, args.holdout, args.generations,
                         args.population, args.seed, args.quantile, args.quantile_weight,
                         args.fail_weight)
    except _core.ScenarioError as e:
        print(f"servopneu: error: {e}", file=sys.stderr)
        return 2
    progress = "bar" if args.progress or sys.stderr.isatty() else "lines"

    def work(client):
        print(f"servopneu: tuning {len(args.param)} parameters on {plan.cases} cases of "
              f"{args.cases}: {args.generations} generations x {args.population} on "
              f"{worker_threads(client)} Dask worker threads", file=sys.stderr, flush=True)
        per_candidate = args.jobs or 1
        return plan.tune(args.out, dask_evaluator(plan, client, per_candidate), progress, None,
                         worker_threads(client) * per_candidate)

    code, done = run_on_cluster("tune", args.scheduler, args.local, work)
    if code != 0:
        return code
    sys.stdout.write(done["report"])
    return 0


if __name__ == "__main__":
    sys.exit(main())
