"""`fabkit robot fk | ik | classify | workspace`: the kinematics on a robot file, JSON out.

Angles on the command line and in the JSON are degrees (radians too, in the JSON); lengths mm.
Exit codes as `fabkit` (:mod:`fabkit.cli.common`): 0 success, 1 an unreachable target, 2 invalid
input, 3 output not written.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

from fabkit.cli.common import EXIT_FAILED, EXIT_OK, emit, finite, point


def _robot(args):
    from fabkit.api import load_robot

    return load_robot(args.robot)


def _vec(v) -> list[float]:
    return [round(float(x), 9) for x in v]


def cmd_fk(args) -> int:
    robot, _, _ = _robot(args)
    phi1, phi2 = math.radians(args.phi1), math.radians(args.phi2)
    points = robot.fk_points(phi1, phi2)
    emit(
        {
            "phi1_deg": args.phi1,
            "phi2_deg": args.phi2,
            "phi1_rad": phi1,
            "phi2_rad": phi2,
            "end_effector_mm": _vec(points[5]),
            "points_mm": {f"P{i}": _vec(p) for i, p in enumerate(points)},
        }
    )
    return EXIT_OK


def cmd_ik(args) -> int:
    import numpy as np

    robot, _, _ = _robot(args)
    target = np.array(args.target, dtype=float)
    sol = robot.ik(target, tolerance=args.tolerance)
    residual = float(robot.workspace_residual(target))
    branches = []
    for phi1, phi2 in sol:
        if np.isnan(phi1):
            continue
        error = float(np.linalg.norm(robot.fk(phi1, phi2) - target))
        branches.append(
            {
                "phi1_deg": math.degrees(phi1),
                "phi2_deg": math.degrees(phi2),
                "phi1_rad": float(phi1),
                "phi2_rad": float(phi2),
                "error_mm": error,
            }
        )
    emit(
        {
            "target_mm": _vec(target),
            "topology_class": robot.topology_class(),
            "workspace_residual_mm": residual,
            "reachable": bool(branches),
            "branches": branches,
        }
    )
    if not branches:
        print(
            f"fabkit: target {_vec(target)} mm is not on this robot's workspace "
            f"(residual {residual:.3g} mm; tolerance {args.tolerance:g} mm)",
            file=sys.stderr,
        )
        return EXIT_FAILED
    return EXIT_OK


def cmd_classify(args) -> int:
    import numpy as np

    from fabkit.kinematics import tolerances as tol

    robot, spec, geometry = _robot(args)
    g = robot.axes_geometry()
    emit(
        {
            "topology_class": robot.topology_class(),
            "axes_angle_deg": math.degrees(g.angle),
            "common_normal_mm": g.distance,
            "foot_on_base_axis_mm": _vec(g.foot_on_base_axis),
            "tolerances": {
                "axis_parallel_deg": math.degrees(tol.AXIS_PARALLEL_RAD),
                "axes_meet_mm": tol.AXES_MEET_MM,
                "at_base_mm": tol.AT_BASE_MM,
            },
            "topology_distances_mm": {
                k: float(np.sqrt(robot.sq[i, j]))
                for k, (i, j) in {"d13": (1, 3), "d14": (1, 4), "d23": (2, 3), "d24": (2, 4)}.items()
            },
            "link_geometry": geometry.as_dict(),
        }
    )
    return EXIT_OK


def cmd_workspace(args) -> int:
    from fabkit.bundle.writer import write_file
    from fabkit.errors import UsageError
    from fabkit.exporters import export, formats
    from fabkit.exporters.plot import workspace_png
    from fabkit.meshes import Mesh

    out = Path(args.output)
    fmt = out.suffix.lower().lstrip(".")
    if fmt not in (*formats(Mesh), "png"):
        raise UsageError(f"-o: {out.name}: the suffix must be one of .stl .ply .glb .png")
    robot, _, _ = _robot(args)
    vertices, faces = robot.workspace_grid(args.resolution, args.resolution)
    if fmt == "png":
        data = workspace_png(vertices, faces, robot.points, f"workspace ({robot.topology_class()})")
    else:
        data = export(Mesh(vertices, faces), fmt)
    write_file(out, data)
    emit(
        {
            "output": str(out),
            "bytes": len(data),
            "vertices": len(vertices),
            "triangles": len(faces),
            "topology_class": robot.topology_class(),
        }
    )
    return EXIT_OK


def add_robot_commands(sub) -> None:
    robot = sub.add_parser("robot", help="kinematics of the 2-DOF malleable robot")
    rsub = robot.add_subparsers(dest="robot_command", required=True, parser_class=type(robot))

    def with_file(p):
        p.add_argument("robot", nargs="?", help="robot file (TOML); default: the chapter's robot")
        return p

    p = with_file(rsub.add_parser("fk", help="end effector for joint angles"))
    p.add_argument("--phi1", type=finite, required=True, help="joint 1, deg")
    p.add_argument("--phi2", type=finite, required=True, help="joint 2, deg")
    p.set_defaults(func=cmd_fk)

    p = with_file(rsub.add_parser("ik", help="every joint solution for a target"))
    p.add_argument("--target", **point(), required=True, help="end-effector target, mm")
    p.add_argument(
        "--tolerance",
        type=finite,
        default=1e-6,
        help="accept a branch whose FK lands within this distance (mm)",
    )
    p.set_defaults(func=cmd_ik)

    p = with_file(rsub.add_parser("classify", help="topology class of the robot"))
    p.set_defaults(func=cmd_classify)

    p = with_file(rsub.add_parser("workspace", help="the workspace surface as a mesh or picture"))
    p.add_argument("-o", "--output", required=True, help="FILE.stl, .ply, .glb or .png")
    p.add_argument(
        "--resolution",
        type=int,
        default=96,
        choices=range(8, 513),
        metavar="N",
        help="samples per joint (8-512)",
    )
    p.set_defaults(func=cmd_workspace)
