"""fabkit.kinematics against Robotics Toolbox for Python on the same robot, in the same process.

Run: pip install -e '.[bench]' && python benchmarks/bench_kinematics.py
Prints times and ratios (RTB time / fabkit time; > 1 means fabkit is faster) for scalar FK and IK,
batched FK (target: >= 1e6 configurations/s on one core) and batched IK with all branches (target:
>= 2e5 targets/s). The RTB model is an ETS of the same two joints built from the robot's points,
checked to agree with fabkit's FK before timing.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from _timing import best_time  # noqa: E402

from fabkit.api import load_robot  # noqa: E402


def rtb_model(robot):
    import roboticstoolbox as rtb
    from spatialmath import SE3

    p = robot.points
    f1, f2 = robot.joint_angles()
    z2 = (p[4] - p[3]) / np.linalg.norm(p[4] - p[3])
    x2 = p[5] - p[3] - ((p[5] - p[3]) @ z2) * z2
    x2 /= np.linalg.norm(x2)
    frame2 = np.eye(4)
    frame2[:3, :3] = np.column_stack([x2, np.cross(z2, x2), z2])
    frame2[:3, 3] = p[3]
    tool = np.linalg.inv(frame2) @ np.append(p[5], 1.0)
    ets = (
        rtb.ET.Rz()
        * rtb.ET.SE3(SE3(frame2, check=False))
        * rtb.ET.Rz()
        * rtb.ET.tx(tool[0])
        * rtb.ET.tz(tool[2])
    )
    return rtb.Robot(ets), (f1, f2)


def main() -> None:
    robot, _, _ = load_robot(None)
    rng = np.random.default_rng(0)
    n_batch = 1_000_000
    phi = rng.uniform(0, 2 * np.pi, size=(2, n_batch))
    targets = robot.fk(*phi[:, :200_000])

    try:
        model, (f1, f2) = rtb_model(robot)
    except ImportError:
        model = None
        print("roboticstoolbox-python not installed: pip install -e '.[bench]'; fabkit only")

    t_fk1 = best_time(lambda: [robot.fk(0.3, 0.7) for _ in range(2000)]) / 2000
    t_ik1 = best_time(lambda: [robot.ik(targets[0]) for _ in range(500)]) / 500
    t_fkb = best_time(lambda: robot.fk(*phi), 3)
    t_ikb = best_time(lambda: robot.ik(targets), 3)
    sol = robot.ik(targets)
    err = np.nanmax(np.linalg.norm(robot.fk(sol[..., 0], sol[..., 1]) - targets[:, None], axis=-1))
    print(f"fabkit scalar FK       {t_fk1 * 1e6:9.1f} us")
    print(f"fabkit scalar IK       {t_ik1 * 1e6:9.1f} us (all branches)")
    print(f"fabkit batched FK      {n_batch / t_fkb:12.3e} configurations/s (target 1e6)")
    print(
        f"fabkit batched IK      {len(targets) / t_ikb:12.3e} targets/s, all branches "
        f"(target 2e5); max |FK(IK(p)) - p| = {err:.2e} mm"
    )
    if model is None:
        return
    q = np.array([0.3 - f1, 0.7 - f2])
    agree = np.linalg.norm(model.fkine(q).t - robot.fk(0.3, 0.7))
    assert agree < 1e-9, f"RTB model disagrees with fabkit by {agree} mm"
    qs = np.column_stack([phi[0, :20_000] - f1, phi[1, :20_000] - f2])
    r_fk1 = best_time(lambda: [model.fkine(q) for _ in range(2000)]) / 2000
    r_fkb = best_time(lambda: model.fkine(qs), 3) / len(qs)
    ik_targets = targets[:200]
    mask = np.array([1, 1, 1, 0, 0, 0], float)

    def rtb_ik():
        for t in ik_targets:
            model.ik_LM(np.eye(4) @ _translation(t), mask=mask, q0=np.zeros(2), ilimit=100, slimit=5)

    r_ik1 = best_time(rtb_ik, 2) / len(ik_targets)
    print(f"RTB scalar FK          {r_fk1 * 1e6:9.1f} us   ratio RTB/fabkit {r_fk1 / t_fk1:8.1f}")
    print(
        f"RTB scalar IK (ik_LM)  {r_ik1 * 1e6:9.1f} us   ratio RTB/fabkit {r_ik1 / t_ik1:8.1f}"
        "   (one numerical branch)"
    )
    print(
        f"RTB batched FK         {1 / r_fkb:12.3e} configurations/s   ratio fabkit/RTB "
        f"{(n_batch / t_fkb) * r_fkb:8.1f}"
    )
    print(
        f"RTB batched IK         {1 / r_ik1:12.3e} targets/s   ratio fabkit/RTB "
        f"{(len(targets) / t_ikb) * r_ik1:8.1f}"
    )


def _translation(t):
    m = np.eye(4)
    m[:3, 3] = t
    return m


if __name__ == "__main__":
    main()
