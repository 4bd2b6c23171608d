"""`fabkit size` time and the `fabkit build-many` speed-up on a local Dask cluster.

Run: PYTHONPATH=. python benchmarks/bench_sizing.py [designs, default 6] [groups, default laser,docs]

1. `size()` on the README's request and on a diameter range (in-process, median of 5), and the
   whole command as a fresh interpreter against `python -c "import fabkit"` (its floor).
2. build-many: the same N sized designs built one after another in this process, then on a warm
   LocalCluster of this machine's cores, then as the command does it (its own cluster, started
   and stopped); prints the times and the ratios.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _timing import median_time

from fabkit.params import load_preset
from fabkit.sizing.solve import Request, size


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 6
    base = load_preset("tutorial")
    size(Request((40.0,), 120, 200, 300), base)  # warm up imports
    one = median_time(lambda: size(Request((40.0,), 120, 200, 300), base))
    rng = median_time(lambda: size(Request(tuple(float(d) for d in range(40, 51)), 120, 200, 280), base), 3)
    print(f"size(), 40 mm, 120 deg, 200-300 mm     {one * 1e3:8.0f} ms")
    print(f"size(), 40-50 mm range (11 diameters)  {rng * 1e3:8.0f} ms")
    tmp = Path(tempfile.mkdtemp())
    env = dict(os.environ)
    cmd = [
        sys.executable,
        "-m",
        "fabkit",
        "size",
        "--diameter",
        "40",
        "--bend-angle",
        "120",
        "--length-min",
        "200",
        "--length-max",
        "300",
        "-o",
        str(tmp / "x.toml"),
    ]
    floor = median_time(
        lambda: subprocess.run([sys.executable, "-c", "import fabkit"], env=env, check=True), 3
    )
    whole = median_time(lambda: subprocess.run(cmd, env=env, check=True, stderr=subprocess.DEVNULL), 3)
    print(
        f"fabkit size (fresh interpreter)        {whole * 1e3:8.0f} ms "
        f"(import fabkit alone {floor * 1e3:.0f} ms)"
    )

    from fabkit.api import build_bundle
    from fabkit.batch.many import build_many
    from fabkit.params import load_design
    from fabkit.sizing.report import sized_file

    files = []
    for k in range(n):
        sol = size(Request((40.0 + 2 * k,), 90 + 5 * k, 160, 230), base)
        d = sol.design.model_copy(update={"meta": sol.design.meta.model_copy(update={"name": f"link-{k}"})})
        sol.design = d
        path = tmp / f"link-{k}.toml"
        path.write_text(sized_file(sol, "bench"))
        files.append(str(path))
    groups = tuple(sys.argv[2].split(",")) if len(sys.argv) > 2 else ("laser", "docs")
    start = time.perf_counter()
    for f in files:
        build_bundle(load_design(f), tmp / "serial" / Path(f).stem, source=f, groups=groups)
    serial = time.perf_counter() - start

    from distributed import Client, LocalCluster

    cores = os.cpu_count() or 1
    start = time.perf_counter()
    cluster = LocalCluster(n_workers=cores, threads_per_worker=1, processes=True, dashboard_address=None)
    with Client(cluster) as client:
        client.run(lambda: __import__("fabkit.api") and __import__("fabkit.bundle"))
    startup = time.perf_counter() - start
    start = time.perf_counter()
    results = build_many(files, tmp / "dask", scheduler=cluster.scheduler_address, groups=groups)
    parallel = time.perf_counter() - start
    cluster.close()
    assert all(r.ok for r in results), [r.error for r in results if not r.ok]
    cold = time.perf_counter()
    build_many(files, tmp / "cold", groups=groups)
    cold = time.perf_counter() - cold
    print(f"build-many {n} designs ({'+'.join(groups)}), one after another   {serial:6.1f} s")
    print(
        f"  on a warm LocalCluster of {cores} workers                {parallel:6.1f} s  "
        f"(speed-up {serial / parallel:.2f} x; starting it took {startup:.1f} s)"
    )
    print(
        f"  `build-many` as the command runs it (starts its cluster) {cold:6.1f} s  "
        f"(speed-up {serial / cold:.2f} x)"
    )
    shutil.rmtree(tmp)


if __name__ == "__main__":
    main()
