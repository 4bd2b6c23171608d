"""The one Dask connector: a local cluster ends with its block; an address nobody answers at is an
input error that names it."""

from __future__ import annotations

import socket

import pytest

pytest.importorskip("distributed")

from fabkit.cluster import dask_client  # noqa: E402
from fabkit.errors import UsageError  # noqa: E402


def test_a_local_cluster_runs_work_and_ends_with_the_block():
    with dask_client(workers=2, processes=False) as client:
        assert client.submit(sum, [1, 2, 3]).result() == 6
        assert len(client.scheduler_info()["workers"]) == 2
        cluster = client.cluster
    assert client.status == "closed" and cluster.status.name == "closed"


def test_a_scheduler_nobody_answers_at_is_named(monkeypatch):
    import dask

    with socket.socket() as s:  # a port on this machine with nothing behind it
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    address = f"tcp://127.0.0.1:{port}"
    with dask.config.set({"distributed.comm.timeouts.connect": "1s"}):
        with pytest.raises(UsageError, match=f"--scheduler {address}: cannot connect"):
            with dask_client(address):
                pass
