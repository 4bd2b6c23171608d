"""`fabkit robot fk | ik | classify | workspace`: the kinematics on a robot file, JSON out.

Angles on the command line and in the JSON are degrees (radians too, in the JSON); lengths mm.
Exit codes as `fabkit`: 0 success, 1 an unreachable target, 2 invalid input, 3 output not written.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path

EXIT_OK, EXIT_UNREACHABLE, EXIT_INPUT = 0, 1, 2


class _Finite(argparse.Action):
    def __call__(self, parser, namespace, values, option_string=None):
        items = values if isinstance(values, list) else [values]
        for v in items:
            if not math.isfinite(v) or abs(v) > 1e7:
                parser.error(f"{option_string}: {v} is not a finite value within +-1e7")
        setattr(namespace, self.dest, values)


def link_design_instead_of_robot(data: dict, path: str) -> str | None:
    """The message for a link design given where a robot file belongs (``None`` if ``data`` does
    not look like one): what the file is, and what a robot file needs."""
    from fabkit.params.model import LinkDesign
    from fabkit.params.robot import RobotFile

    design_only = set(LinkDesign.model_fields) - set(RobotFile.model_fields) - {"meta"}
    if not design_only & set(data):
        return None
    sections = "; ".join(
        f"[{name}] ({', '.join(info.annotation.model_fields)})"  # type: ignore[union-attr]
        for name, info in RobotFile.model_fields.items()
    )
    return (
        f"{path} is a link design (a parameter file for `fabkit check` and `fabkit build`), "
        f"not a robot file. A robot file has the sections {sections}, all optional; to put "
        f"this link in a robot, build it (`fabkit build {path}`) and write a robot file with "
        f'[link] geometry = "output/NAME/link-geometry.json" (or "preset:NAME" for a preset)'
    )


def _robot(args):
    from fabkit.api import load_robot
    from fabkit.errors import ParameterError
    from fabkit.params.load import read_toml

    if args.robot is not None:
        message = link_design_instead_of_robot(read_toml(args.robot), args.robot)
        if message:
            raise ParameterError([message], args.robot)
    return load_robot(args.robot)


def _emit(data: dict) -> None:
    sys.stdout.write(json.dumps(data, indent=2) + "\n")


def _vec(v) -> list[float]:
    return [round(float(x), 9) for x in v]


def cmd_fk(args) -> int:
    robot, _, _ = _robot(args)
    phi1, phi2 = math.radians(args.phi1), math.radians(args.phi2)
    points = robot.fk_points(phi1, phi2)
    _emit(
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
    _emit(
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
        return EXIT_UNREACHABLE
    return EXIT_OK


def cmd_classify(args) -> int:
    import numpy as np

    from fabkit.kinematics import tolerances as tol

    robot, spec, geometry = _robot(args)
    g = robot.axes_geometry()
    _emit(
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
    from fabkit.exporters import export, formats
    from fabkit.exporters.plot import workspace_png
    from fabkit.meshes import Mesh

    out = Path(args.output)
    fmt = out.suffix.lower().lstrip(".")
    if fmt not in (*formats(Mesh), "png"):
        raise ValueError(f"-o: {out.name}: the suffix must be one of .stl .ply .glb .png")
    robot, _, _ = _robot(args)
    vertices, faces = robot.workspace_grid(args.resolution, args.resolution)
    if fmt == "png":
        data = workspace_png(vertices, faces, robot.points, f"workspace ({robot.topology_class()})")
    else:
        data = export(Mesh(vertices, faces), fmt)
    tmp = out.with_name(f".{out.name}.partial-{os.getpid()}")
    try:
        tmp.write_bytes(data)
        os.replace(tmp, out)
    except OSError:
        tmp.unlink(missing_ok=True)
        raise
    _emit(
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
    p.add_argument("--phi1", type=float, required=True, action=_Finite, help="joint 1, deg")
    p.add_argument("--phi2", type=float, required=True, action=_Finite, help="joint 2, deg")
    p.set_defaults(func=cmd_fk)

    p = with_file(rsub.add_parser("ik", help="every joint solution for a target"))
    p.add_argument(
        "--target",
        type=float,
        nargs=3,
        required=True,
        metavar=("X", "Y", "Z"),
        action=_Finite,
        help="end-effector target, mm",
    )
    p.add_argument(
        "--tolerance",
        type=float,
        default=1e-6,
        action=_Finite,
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
