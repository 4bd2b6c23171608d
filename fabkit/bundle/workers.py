"""The server the build's workers come from (multiprocessing's forkserver): started as early as
the command knows it will build, because it imports cadquery (about as long as the rest of a
build's start) while the command loads, checks and starts on the light steps.

Light on purpose: nothing here imports the steps, the generators or cadquery.
"""

from __future__ import annotations

import contextlib
import importlib.util
import multiprocessing
import os
import signal
import threading
from collections.abc import Callable, Iterator
from typing import Any

CAD_MODULES = ("cadquery", "lib3mf")

BASE_PRELOAD = ["fabkit.bundle.server", "fabkit.bundle.steps", "fabkit.bundle.continuum_steps"]
"""What the server imports for every build (``fabkit.bundle.server`` first: it ties the server's
life to the build's, :mod:`fabkit.bundle.lifetime`)."""
CAD_PRELOAD = ["cadquery", "fabkit.generators.parts"]
"""And for a build that makes CAD parts. Nothing in a build imports trimesh (0.5 s)."""
CONTINUUM_PRELOAD = ["fabkit.control.parts"]


def cad_available() -> bool:
    """True when the CAD stack the printed parts need (``fabkit-malleable[print]``) can be imported."""
    try:
        return all(importlib.util.find_spec(m) is not None for m in CAD_MODULES)
    except ImportError:
        return False


def default_workers() -> int:
    """Worker processes for a build: ``FABKIT_WORKERS`` or the machine's cores (1: run inline).
    Inside a daemonic process (a Dask or multiprocessing worker, which may not have children, and
    whose pool already runs builds side by side) the steps run inline."""
    if multiprocessing.current_process().daemon:
        return 1
    value = os.environ.get("FABKIT_WORKERS", "")
    if value.isdigit() and int(value) >= 1:
        return int(value)
    return max(1, min(os.cpu_count() or 1, 4))


def start_server(
    cad: bool, continuum: bool = False
) -> tuple[multiprocessing.context.BaseContext, Callable[[], bool]]:
    """Start the workers' server (once per process: a later call finds it running and changes
    nothing) and return its context and a test that is true once the server has imported its
    modules (:mod:`fabkit.bundle.ready`): a worker asked for before then would keep the build
    waiting. ``cad``: preload cadquery and the parts; ``continuum``: the continuum robot's parts
    too."""
    from multiprocessing import forkserver, util

    preload = BASE_PRELOAD + (CAD_PRELOAD if cad else [])
    if cad and continuum:
        preload += CONTINUUM_PRELOAD
    # in multiprocessing's own temporary folder, removed with this process
    marker = os.path.join(util.get_temp_dir(), "fabkit-server-ready")
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload([*preload, "fabkit.bundle.ready"])
    previous = os.environ.get("FABKIT_SERVER_READY")
    os.environ["FABKIT_SERVER_READY"] = marker
    try:
        with uninterrupted():
            forkserver.ensure_running()
    finally:
        if previous is None:
            del os.environ["FABKIT_SERVER_READY"]
        else:
            os.environ["FABKIT_SERVER_READY"] = previous
    return context, lambda: os.path.exists(marker)


@contextlib.contextmanager
def uninterrupted() -> Iterator[None]:
    """Hold SIGINT and SIGTERM while the block runs, then deliver them to whatever handler was in
    place. Starting a worker (or the server) is a conversation between this process, the pipe and
    the new process: cut in its middle, the worker is left half made and prints its own traceback
    after this process has gone."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    held: list[int] = []
    previous: dict[signal.Signals, Any] = {}
    for sig in (signal.SIGINT, signal.SIGTERM):
        if signal.getsignal(sig) is not signal.SIG_IGN:
            previous[sig] = signal.signal(sig, lambda signum, frame: held.append(signum))
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        for signum in dict.fromkeys(held):
            signal.raise_signal(signum)
