"""What `python3 -m servopneu.dask_sweep` and `python3 -m servopneu.dask_tune` share: the
cluster they run on (a scheduler's address, or a LocalCluster of one-thread worker
processes) and how its failures become exit codes and messages, as the CLI reports them.
"""
import sys


def run_on_cluster(what, scheduler, local_workers, work):
    """Connects (scheduler address, or local_workers > 0 for a LocalCluster), calls
    work(client) and returns (exit code, its result): 2 when dask.distributed is missing or
    the scheduler cannot be reached, 1 when the work failed (a task past its retries, a
    lost cluster, a write), 0 with the result."""
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        print("servopneu: error: --dask needs dask.distributed (Debian: apt-get install "
              "python3-distributed)", file=sys.stderr)
        return 2, None
    cluster = None
    try:
        if local_workers:
            cluster = LocalCluster(n_workers=local_workers, threads_per_worker=1,
                                   processes=True, dashboard_address=None)
            client = Client(cluster)
        else:
            client = Client(scheduler, timeout="15s")
        with client:
            return 0, work(client)
    except OSError as e:
        print(f"servopneu: error: cannot reach the Dask scheduler {scheduler}: {e}",
              file=sys.stderr)
        return 2, None
    except Exception as e:
        print(f"servopneu: {what} failed: {e}", file=sys.stderr)
        return 1, None
    finally:
        if cluster is not None:
            cluster.close()
