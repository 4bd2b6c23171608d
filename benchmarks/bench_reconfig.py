"""fabkit.reconfig: `contains` on 1e5 points and a 72-candidate synthesis with workspace meshes,
each against a baseline run in the same process.

Run: python benchmarks/bench_reconfig.py
Prints times and ratios (baseline time / fabkit time; > 1 means fabkit is faster):

- contains: the vectorised test (lookup cells decided whole, the exact test only near the boundary)
  against the exact test called point by point (per-point time from 300 points, scaled to 1e5);
- synthesis: synthesize_topologies (72 dihedral samples, a 48 x 48 workspace surface each) against
  the same candidates done naively: each robot rebuilt with MalleableRobot.from_distances, its
  surface sampled by scalar forward kinematics point by point and meshed by trimesh with processing.
  Target: at most 0.2 s for the 72 candidates once the reachable region is built.
"""

from __future__ import annotations

import math
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from _timing import best_time  # noqa: E402

from fabkit.api import load_robot as robot_from_file  # noqa: E402
from fabkit.kinematics.robot import MalleableRobot  # noqa: E402
from fabkit.reconfig import ReconfigurableWorkspace  # noqa: E402
from fabkit.reconfig.synthesis import synthesize_topologies  # noqa: E402


def main() -> None:
    robot, spec, _ = robot_from_file(None)
    start = time.perf_counter()
    ws = ReconfigurableWorkspace.chapter(
        base_height=spec.base.height, joint_offset=spec.distal.joint_offset, reach=spec.distal.reach
    )
    for which in ("joint", "p5"):
        ws.boundary(which)
        ws.contains(np.zeros((1, 3)), which)
    print(f"build (joint and p5 regions: boundaries, lookups): {time.perf_counter() - start:.2f} s (once)")

    rng = np.random.default_rng(0)
    e = ws.extent("p5")
    pts = rng.uniform([-e, -e, ws.base_height - e], [e, e, ws.base_height + e], (100_000, 3))
    t_vec = best_time(lambda: ws.contains(pts, "p5"))
    sub = pts[:300]
    rho = np.hypot(sub[:, 0], sub[:, 1])

    def naive() -> None:
        for r, z in zip(rho, sub[:, 2], strict=True):
            ws.meridian_margin(np.array([r]), np.array([z]), "p5")

    t_naive = best_time(naive, 2) * len(pts) / len(sub)
    inside = ws.contains(pts, "p5")
    naive_inside = np.array(
        [ws.meridian_margin(r, z, "p5") >= -1e-6 for r, z in zip(rho, sub[:, 2], strict=True)]
    )
    assert (naive_inside.ravel() == inside[:300]).all()
    print(
        f"contains, 1e5 points: {t_vec * 1e3:.1f} ms ({len(pts) / t_vec:.3g} points/s); "
        f"per-point exact test: {t_naive:.1f} s (scaled from 300); ratio {t_naive / t_vec:.0f} x"
    )

    pts_r = robot.fk_points(0.3, 0.8)
    p5, p6 = pts_r[5], 0.5 * (pts_r[3] + pts_r[4])
    cands = synthesize_topologies(robot, p5, p6, workspace=ws, n_dihedral=72, keep_invalid=True)
    t_syn = best_time(
        lambda: synthesize_topologies(robot, p5, p6, workspace=ws, n_dihedral=72, keep_invalid=True)
    )

    def naive_synthesis() -> None:
        import trimesh

        s = robot.sq
        grid = np.linspace(0.0, 2 * math.pi, 48, endpoint=False)
        for c in cands:
            r = MalleableRobot.from_distances(
                c.d13,
                c.d14,
                c.d23,
                c.d24,
                d12=math.sqrt(s[1, 2]),
                d34=math.sqrt(s[3, 4]),
                d35=math.sqrt(s[3, 5]),
                d45=math.sqrt(s[4, 5]),
                d01=math.sqrt(s[0, 1]),
                phi1=c.phi1,
                phi2=c.phi2,
                mirror=c.mirror,
            )
            ws.link_shape(0.5 * (c.points[3] + c.points[4]), c.points[4] - c.points[3])
            v = np.array([r.fk(float(a), float(b)) for a in grid for b in grid])
            trimesh.Trimesh(v, c.workspace_faces, process=True)

    t_naive_syn = best_time(naive_synthesis, 2)
    print(
        f"synthesis, 72 candidates with 48 x 48 workspace meshes: {t_syn * 1e3:.0f} ms (target <= 200 ms); "
        f"naive: {t_naive_syn * 1e3:.0f} ms; ratio {t_naive_syn / t_syn:.1f} x; "
        f"{sum(c.valid for c in cands)} valid"
    )


if __name__ == "__main__":
    main()
