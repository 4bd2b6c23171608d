"""The timers every benchmark uses: a figure and the baseline it is given as a ratio to are timed
the same way, in the same process, so that a shared machine's load shows in both.

A benchmark runs as ``python benchmarks/bench_NAME.py``, which puts this folder on the path:
``from _timing import median_time``.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from typing import Any


def elapsed(fn: Callable[[], Any]) -> float:
    """Wall time (s) of one call of ``fn``."""
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def timings(fn: Callable[[], Any], repeats: int, *, warm: bool = False) -> list[float]:
    """Wall times (s) of ``repeats`` calls of ``fn``, after one call that is not timed when
    ``warm`` (a first call's imports, caches and compilation)."""
    if warm:
        fn()
    return [elapsed(fn) for _ in range(repeats)]


def median_time(fn: Callable[[], Any], repeats: int = 5, *, warm: bool = False) -> float:
    """The median of :func:`timings` (s): what a call takes on a machine others share."""
    return statistics.median(timings(fn, repeats, warm=warm))


def best_time(fn: Callable[[], Any], repeats: int = 5, *, warm: bool = False) -> float:
    """The fastest of :func:`timings` (s): what a call takes when the machine leaves it alone."""
    return min(timings(fn, repeats, warm=warm))
