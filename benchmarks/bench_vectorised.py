"""Designs checked per second: every registered rule over a batch of designs (numpy) against the
scalar `check_design` loop, in the same process.

Run: PYTHONPATH=. python benchmarks/bench_vectorised.py [batch size, default 1e6]. The batch varies
every numeric parameter (1000 random valid designs tiled), so no column is a broadcast constant.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from fabkit.checks.batch import evaluate
from fabkit.checks.report import RULES, check_design
from fabkit.derived.arrays import DesignArrays
from tests.checks.random_designs import random_designs


def main() -> None:
    n = int(float(sys.argv[1])) if len(sys.argv) > 1 else 1_000_000
    designs = random_designs(1000, seed=1, mild=0.2)
    start = time.perf_counter()
    for d in designs[:500]:
        check_design(d)
    scalar_rate = 500 / (time.perf_counter() - start)

    small = DesignArrays.from_designs(designs)
    columns = {k: np.tile(v, n // len(designs) + 1)[:n] for k, v in small.columns().items()}
    batch = DesignArrays(columns, base=designs[0])
    evaluate(DesignArrays({k: v[:1000] for k, v in columns.items()}, base=designs[0]))  # warm up
    times = []
    for _ in range(3):
        start = time.perf_counter()
        result = evaluate(batch)
        ok = result.ok
        times.append(time.perf_counter() - start)
    best = min(times)
    rate = n / best
    print(f"rules evaluated          {len(RULES)} rules, {len(result.checks)} comparisons")
    print(f"scalar check_design      {scalar_rate:12.0f} designs/s")
    print(f"batch evaluate ({n:.0e})  {rate:12.0f} designs/s  ({best:.3f} s, {ok.mean():.1%} ok)")
    print(f"speed-up                 {rate / scalar_rate:12.0f} x")


if __name__ == "__main__":
    main()
