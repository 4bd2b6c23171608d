"""A build's helper processes end with the process that started them.

A build killed outright (``kill -9``, the OOM killer) cannot stop its workers; left alone they
would wait for work for ever, each holding a few hundred MB. On Linux the kernel kills a process
whose parent dies when it asked for that (``prctl(PR_SET_PDEATHSIG)``); elsewhere a thread
watches for the parent to go.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading
import time

PR_SET_PDEATHSIG = 1  # linux/prctl.h


def die_with_parent() -> None:
    """End this process when its parent ends."""
    parent = os.getppid()
    if sys.platform.startswith("linux"):
        import ctypes

        with contextlib.suppress(OSError, AttributeError):
            ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
            return
    threading.Thread(target=_watch, args=(parent,), daemon=True).start()


def _watch(parent: int) -> None:
    while os.getppid() == parent:
        time.sleep(1.0)
    os._exit(1)
