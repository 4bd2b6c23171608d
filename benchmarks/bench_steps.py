"""CPU time of every step of a build run inline, one after another in this process (the cadquery
and trimesh imports are made first and not counted), largest first: where a build's time goes.

Run: python benchmarks/bench_steps.py [PRESET]
"""

from __future__ import annotations

import sys
import time


def main() -> None:
    preset = sys.argv[1] if len(sys.argv) > 1 else "tutorial"
    import cadquery  # noqa: F401  (the import floor, not a step)
    import trimesh  # noqa: F401

    import fabkit.bundle.run as run
    from fabkit.params.load import load_preset

    design = load_preset(preset)
    times: dict[str, float] = {}
    step = run._run

    def timed(name, kwargs):
        start = time.process_time()
        try:
            return step(name, kwargs)
        finally:
            times[name] = time.process_time() - start

    run._run = timed
    start = time.perf_counter()
    run.make_products(design, f"preset:{preset}", workers=1)
    wall = time.perf_counter() - start
    cpu = sum(times.values())
    print(f"fabkit build --preset {preset}, steps inline: {wall:.2f} s, {cpu:.2f} s CPU in steps")
    for name, t in sorted(times.items(), key=lambda item: -item[1]):
        if t >= 0.005:
            print(f"  {t:6.2f} s  {name}")


if __name__ == "__main__":
    main()
