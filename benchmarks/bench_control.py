"""Speed of the continuum-robot model: one static solve (tension and length control, cold and warm),
the batched solver (configurations per second), the compiled RK4 against numpy and against scipy's
solve_ivp, and babbling on a local Dask cluster against one process. Ratios against baselines measured
in the same process; no timed asserts anywhere.

    PYTHONPATH=. python benchmarks/bench_control.py [--babble N]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from _timing import best_time


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--babble", type=int, default=2000, help="samples for the babbling comparison")
    parser.add_argument("--batch", type=int, default=2000, help="configurations for the batched solver")
    args = parser.parse_args()

    from scipy.integrate import solve_ivp

    from fabkit.cluster import dask_client
    from fabkit.control import TendonRobot, rod
    from fabkit.control.babble import BabbleSpec, babble

    robot = TendonRobot.from_preset("chapter-continuum")
    rest = robot.rest_lengths_mm
    pull = np.array([10.0, 3.0, 0.0, 0.0])
    print("one static solve (chapter-continuum, 22 RK4 steps, numba kernel)")
    cold_t = best_time(lambda: robot.solve_tensions([3.0, 1.0, 0, 0]), 7, warm=True)
    warm0 = robot.solve_tensions([3.0, 1.0, 0, 0])
    warm_t = best_time(lambda: robot.solve_tensions([3.1, 1.05, 0, 0], warm=warm0), 7, warm=True)
    cold_l = best_time(lambda: robot.solve_lengths(rest - pull), 7, warm=True)
    warm1 = robot.solve_lengths(rest - pull)
    warm_l = best_time(lambda: robot.solve_lengths(rest - pull - [0.2, 0.1, 0, 0], warm=warm1), 7, warm=True)
    print(f"  tension control  cold {cold_t * 1e3:7.2f} ms   warm {warm_t * 1e3:7.2f} ms")
    print(
        f"  length control   cold {cold_l * 1e3:7.2f} ms   warm {warm_l * 1e3:7.2f} ms"
        f"   (target <= 20 ms; a compiled C++ Cosserat solve: ~150 ms)"
    )
    rod.DEFAULT_BACKEND = "numpy"
    np_l = best_time(lambda: robot.solve_lengths(rest - pull), 3, warm=True)
    rod.DEFAULT_BACKEND = "auto"
    print(
        f"  length control, numpy RK4 (baseline) {np_l * 1e3:7.2f} ms: numba is {np_l / cold_l:5.1f} x faster"
    )

    # one integration: fixed-step RK4 against scipy's adaptive solve_ivp (RK45), same tip accuracy
    m = robot.model
    tau = np.array([[3.0, 1.0, 0.0, 0.0]])
    x = rod.initial_guess(m, m.tip_force[None], m.tip_moment[None])
    n0, m0 = rod._rod_base(x, tau, m)
    y0 = rod.initial_state(n0, m0, 4)
    ref = solve_ivp(
        lambda s, y: rod.rhs(y[None], tau, m)[0], (0, m.length_mm), y0[0], rtol=1e-11, atol=1e-11
    ).y[:3, -1]
    tip_rk4 = rod.integrate(y0, tau, m)[0][0, :3]
    t_rk4 = best_time(lambda: rod.integrate(y0, tau, m), 7, warm=True)
    t_rk4_np = best_time(lambda: rod.integrate(y0, tau, m, backend="numpy"), 3, warm=True)
    t_ivp = best_time(
        lambda: solve_ivp(
            lambda s, y: rod.rhs(y[None], tau, m)[0], (0, m.length_mm), y0[0], rtol=1e-6, atol=1e-6
        ),
        3,
        warm=True,
    )
    print("one integration base -> tip")
    print(
        f"  RK4 numba {t_rk4 * 1e6:8.1f} us   RK4 numpy {t_rk4_np * 1e3:6.2f} ms   "
        f"solve_ivp RK45 (rtol 1e-6) {t_ivp * 1e3:6.2f} ms; "
        f"RK4 tip error {np.linalg.norm(tip_rk4 - ref):.1e} mm"
    )

    rng = np.random.default_rng(0)
    pulls = rng.uniform(-2, 14, (args.batch, 4))
    t = time.perf_counter()
    sol = robot.solve_batch(rest - pulls)
    dt = time.perf_counter() - t
    t = time.perf_counter()
    for p in pulls[:100]:
        robot.solve_lengths(rest - p)
    one = (time.perf_counter() - t) / 100
    print(
        f"batched length control: {args.batch / dt:8.0f} configurations/s ({sol.converged.mean():.1%} "
        f"converged; target >= 200/s); one by one {1 / one:6.0f}/s: batching x {one * args.batch / dt:.1f}"
    )

    spec = BabbleSpec()
    t = time.perf_counter()
    babble(robot, args.babble, seed=1, spec=spec)
    single = time.perf_counter() - t
    with dask_client(workers=2, processes=True) as cl:
        babble(robot, 200, seed=2, spec=spec, dask_client=cl)  # warm the workers (numba cache, imports)
        t = time.perf_counter()
        babble(robot, args.babble, seed=1, spec=spec, dask_client=cl)
        multi = time.perf_counter() - t
    print(
        f"babbling {args.babble} samples: one process {args.babble / single:7.0f} samples/s, "
        f"local cluster (2 processes) {args.babble / multi:7.0f} samples/s: x {single / multi:.2f}"
    )


if __name__ == "__main__":
    main()
