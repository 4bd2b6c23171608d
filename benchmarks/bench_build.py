"""`fabkit build` for the tutorial preset against `python -c "import fabkit"`, and against importing
the heavy libraries that group needs (the floor it cannot go under).

Run: python benchmarks/bench_build.py [laser|print|all] [repeats]
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HEAVY = {"laser": "import ezdxf, reportlab.pdfgen.canvas, shapely",
         "print": "import cadquery, lib3mf, trimesh",
         "all": "import ezdxf, reportlab.pdfgen.canvas, shapely, cadquery, lib3mf, trimesh, "
                "matplotlib.pyplot"}


def wall(cmd: list[str], repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    group = sys.argv[1] if len(sys.argv) > 1 else "laser"
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    with tempfile.TemporaryDirectory() as tmp:
        only = [] if group == "all" else ["--only", group]
        build = [sys.executable, "-m", "fabkit", "build", "--preset", "tutorial", "-o",
                 str(Path(tmp) / "b"), "-q", *only]
        t_build = wall(build, repeats)
    t_import = wall([sys.executable, "-c", "import fabkit"], repeats)
    t_heavy = wall([sys.executable, "-c", f"import fabkit; {HEAVY[group]}"], repeats)
    what = "complete bundle" if group == "all" else f"--only {group}"
    print(f"fabkit build, {what} (tutorial)".ljust(40) + f"{t_build:8.3f} s (median of {repeats})")
    print(f"python -c 'import fabkit'             {t_import:8.3f} s")
    print(f"import fabkit + heavy dependencies      {t_heavy:8.3f} s")
    print(f"ratio build / import fabkit             {t_build / t_import:8.2f}")
    print(f"ratio build / heavy-import floor        {t_build / t_heavy:8.2f}")


if __name__ == "__main__":
    main()
