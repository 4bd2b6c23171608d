"""`fabkit check --preset tutorial` against the import floor `python -c "import fabkit.checks"`.
Target: at most 1.2 times (issue 12).

The issue's floor was `python -c "import fabkit"`, which then imported the design side (params,
derived, checks). `import fabkit` is lazy now (so the command line takes Ctrl-C from its first
moment) and costs almost nothing; `import fabkit.checks` imports the same modules the old
`import fabkit` did, so the ratio keeps its meaning.

Run: python benchmarks/bench_check.py [repeats]. Prints median wall times and their ratio. The two
commands run alternately, as fresh interpreters in this process, so machine noise (a shared machine)
hits both alike.
"""

from __future__ import annotations

import statistics
import subprocess
import sys

from _timing import elapsed

TARGET = 1.2


def _command(cmd: list[str]):
    """A call that runs ``cmd`` as a fresh process, its output dropped."""
    return lambda: subprocess.run(cmd, check=False, stdout=subprocess.DEVNULL)


def main() -> None:
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 15
    floor_run = _command([sys.executable, "-c", "import fabkit.checks"])
    check_run = _command([sys.executable, "-m", "fabkit", "check", "--preset", "tutorial"])
    floor_run(), check_run()  # warm the file cache
    base, check = [], []
    for _ in range(repeats):  # alternately: a shared machine's noise hits both alike
        base.append(elapsed(floor_run))
        check.append(elapsed(check_run))
    b, c = statistics.median(base), statistics.median(check)
    print(f"import fabkit.checks             {b * 1e3:8.1f} ms (median of {repeats})")
    print(f"fabkit check --preset tutorial   {c * 1e3:8.1f} ms")
    print(f"ratio check / import             {c / b:8.2f} (target <= {TARGET})")


if __name__ == "__main__":
    main()
