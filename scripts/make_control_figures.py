"""Render docs/images/control-shapes.png (a simulated shape under each tendon) and, from a benchmark
run, docs/images/control-errors.png (goal error per policy).

    PYTHONPATH=. python scripts/make_control_figures.py [--benchmark-n 10000]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from fabkit.control import TendonRobot
from fabkit.control.benchmark import run_benchmark
from fabkit.control.plots import errors_png, shape_png

IMAGES = Path(__file__).resolve().parent.parent / "docs" / "images"


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--benchmark-n", type=int, default=10_000)
    parser.add_argument("--skip-benchmark", action="store_true")
    args = parser.parse_args()
    robot = TendonRobot.from_preset("chapter-continuum")
    shapes, labels = [], []
    for i in range(robot.tendons):
        pull = np.zeros(robot.tendons)
        pull[i] = 12.0
        res = robot.solve_lengths(robot.rest_lengths_mm - pull)
        shapes.append(res.shape_mm)
        labels.append(f"tendon {i + 1} pulled 12 mm: {res.tensions_n[i]:.1f} N")
    res = robot.solve_lengths(robot.rest_lengths_mm - 6.0)
    shapes.append(res.shape_mm)
    labels.append(f"all pulled 6 mm: {res.tensions_n.sum():.1f} N, {220 - res.tip_mm[2]:.1f} mm shorter")
    IMAGES.mkdir(parents=True, exist_ok=True)
    (IMAGES / "control-shapes.png").write_bytes(
        shape_png(shapes, labels, robot.design.tendons.radius, "chapter-continuum, upright, own weight")
    )
    if not args.skip_benchmark:
        report = run_benchmark(robot, n_sim=args.benchmark_n)
        (IMAGES / "control-errors.png").write_bytes(errors_png(report["_objects"]["errors"]))


if __name__ == "__main__":
    main()
