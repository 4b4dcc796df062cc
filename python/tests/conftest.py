"""What the tests share: the source tree (scenarios), the CLI (SERVOPNEU_CLI), a Dask cluster."""
import os
import sys

import pytest

SOURCE = os.environ.get("SERVOPNEU_SOURCE_DIR",
                        os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
CLI = os.environ.get("SERVOPNEU_CLI", "")
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))


def scenario_path(*parts):
    return os.path.join(SOURCE, "scenarios", *parts)


@pytest.fixture(scope="module")
def client():
    """A dask.distributed LocalCluster of two one-thread worker processes (each under a
    nanny, which restarts a worker process that is killed)."""
    from distributed import Client, LocalCluster
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                           dashboard_address=None)
    with Client(cluster) as c:
        yield c
    cluster.close()
