"""The full `fabkit build` of a preset against the import floor `python -c "import cadquery,
reportlab.pdfgen.canvas"`, measured in the same run, alternating, with the peak memory of the build
(the build process and its workers).

Run: python benchmarks/bench_build.py [PRESET] [REPEATS]     (issue 9's target: ratio <= 2)
Set FABKIT_WORKERS=1 to measure the build run inline, one step after another.
"""

from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

FLOOR = [sys.executable, "-c", "import cadquery, reportlab.pdfgen.canvas"]


def timed(cmd: list[str]) -> tuple[float, int]:
    """Wall time (s) and the peak resident memory (KiB) of the largest process it ran."""
    start = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    elapsed = time.perf_counter() - start
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"{' '.join(cmd)} failed")
    return elapsed, usage.ru_maxrss


def host_busy(seconds: float = 1.0) -> float | None:
    """The fraction of the machine's CPU time that was not idle over ``seconds`` (Linux's
    /proc/stat; None elsewhere)."""

    def sample() -> tuple[int, int]:
        with open("/proc/stat") as f:
            ticks = [int(v) for v in f.readline().split()[1:]]
        return sum(ticks), ticks[3] + ticks[4]  # idle, iowait

    try:
        total0, idle0 = sample()
        time.sleep(seconds)
        total1, idle1 = sample()
    except OSError:
        return None
    return 1.0 - (idle1 - idle0) / max(total1 - total0, 1)


def compiled() -> None:
    """fabkit's bytecode written, as an installed package has it (pip compiles on install, and
    cadquery's, the floor's, is): a checkout run with PYTHONDONTWRITEBYTECODE=1 would otherwise
    compile every module of the build at every run."""
    import compileall

    import fabkit

    compileall.compile_dir(Path(fabkit.__file__).parent, quiet=1)


def main() -> None:
    compiled()
    preset = sys.argv[1] if len(sys.argv) > 1 else "tutorial"
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    builds, floors, memory = [], [], []
    busy_before = host_busy()
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(repeats):
            floors.append(timed(FLOOR)[0])
            t, _ = timed(
                [
                    sys.executable,
                    "-m",
                    "fabkit",
                    "build",
                    "--preset",
                    preset,
                    "-o",
                    str(Path(tmp) / f"b{k}"),
                    "-q",
                ]
            )
            builds.append(t)
            memory.append(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)
    t_build, t_floor = statistics.median(builds), statistics.median(floors)
    workers = os.environ.get("FABKIT_WORKERS", "the machine's cores")
    print(f"fabkit build --preset {preset} (complete bundle, workers: {workers})")
    print(
        f"  build            {t_build:7.2f} s  (median of {repeats}: {', '.join(f'{t:.2f}' for t in builds)})"
    )
    print(f"  import floor     {t_floor:7.2f} s  (python -c 'import cadquery, reportlab.pdfgen.canvas')")
    print(f"  ratio            {t_build / t_floor:7.2f}  (target <= 2)")
    # the fastest runs: what the build takes when the shared machine leaves it alone
    print(f"  fastest runs     {min(builds) / min(floors):7.2f}  ({min(builds):.2f} s / {min(floors):.2f} s)")
    print(f"  peak memory      {max(memory) / 1024:7.0f} MiB  (largest single process of the build)")
    # other work on a shared host slows the build (on every core) more than the floor (on one)
    if busy_before is not None:
        print(
            f"  host busy        {100 * busy_before:6.0f} %  (of its {os.cpu_count()} cores, in the second "
            "before the run: other work that shares the build's cores)"
        )


if __name__ == "__main__":
    main()
