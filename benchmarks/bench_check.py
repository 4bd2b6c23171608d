"""`fabkit check --preset tutorial` against `python -c "import fabkit"` (the floor).

Run: python benchmarks/bench_check.py [repeats]. Prints median wall times and their ratio; both are
measured in this process as fresh interpreters, so machine noise hits both alike.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import time


def wall(cmd: list[str], repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        subprocess.run(cmd, check=False, stdout=subprocess.DEVNULL)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 15
    base = wall([sys.executable, "-c", "import fabkit"], repeats)
    check = wall([sys.executable, "-m", "fabkit", "check", "--preset", "tutorial"], repeats)
    print(f"import fabkit                    {base * 1e3:8.1f} ms (median of {repeats})")
    print(f"fabkit check --preset tutorial   {check * 1e3:8.1f} ms")
    print(f"ratio check / import             {check / base:8.2f}")


if __name__ == "__main__":
    main()
