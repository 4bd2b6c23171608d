"""The one way fabkit reaches Dask (``fabkit sweep``, ``fabkit build-many``, the continuum robot's
babbling and benchmark): a client of the scheduler at an address, or of a local cluster of
single-threaded worker processes that it starts and ends with the block."""

from __future__ import annotations

import contextlib
import logging
from collections.abc import Iterator
from typing import Any

from fabkit.errors import UsageError


@contextlib.contextmanager
def dask_client(scheduler: str | None = None, workers: int = 2, *, processes: bool = True) -> Iterator[Any]:
    """A :class:`distributed.Client` for the block: of ``scheduler`` (an address such as
    ``tcp://host:8786``; one that cannot be reached is a :class:`UsageError` naming it), or of a new
    local cluster of ``workers`` processes (threads with ``processes=False``), closed with it."""
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            client = Client(scheduler)
        except OSError as exc:  # no scheduler there, or it does not answer
            raise UsageError(f"--scheduler {scheduler}: cannot connect ({exc})") from None
        try:
            yield client
        finally:
            client.close()
        return
    cluster = LocalCluster(
        n_workers=workers,
        threads_per_worker=1,
        processes=processes,
        dashboard_address=None,
        silence_logs=logging.ERROR,
    )
    client = Client(cluster)
    try:
        yield client
    finally:
        client.close()
        cluster.close()
