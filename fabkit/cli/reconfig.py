"""`fabkit reconfig workspace | synth`: the reconfigurable workspace and topology synthesis on a
robot file (docs/reconfiguration.md). Lengths mm, angles on the command line degrees.

Exit codes as `fabkit` (:mod:`fabkit.cli.common`): 0 success, 1 no candidate for the target, 2
invalid input (nothing written), 3 an output cannot be written.
"""

from __future__ import annotations

import argparse
import functools
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from fabkit.bundle.writer import make_folder, write_file, write_folder
from fabkit.cli.common import EXIT_FAILED, EXIT_OK, emit, fail, finite, point
from fabkit.errors import BundleError, UsageError

WORKSPACE_FORMATS = ("stl", "ply", "glb", "png")
CHAPTER_LIMITS = {"r_min": 110.0, "length_min": 550.0, "length_max": 700.0, "bend_max_deg": math.degrees(5.0)}


def _workspace(args: argparse.Namespace) -> tuple[Any, Any]:
    """(robot, workspace) from the robot file and the limit options; a UsageError names the
    option."""
    from fabkit.api import load_robot as robot_from_file

    robot, spec, geometry = robot_from_file(args.robot)
    limits = {
        "r_min": geometry.min_bend_radius_mm,
        "length_min": geometry.length_min_mm,
        "length_max": geometry.length_max_mm,
        "bend_max_deg": math.degrees(geometry.bend_angle_max_rad),
    }
    if args.chapter_limits:
        limits.update(CHAPTER_LIMITS)
    for key, option in (
        ("r_min", "--r-min"),
        ("length_min", "--length-min"),
        ("length_max", "--length-max"),
        ("bend_max_deg", "--bend-max"),
    ):
        value = getattr(args, key)
        if value is not None:
            if not value > 0:
                unit = "deg" if key == "bend_max_deg" else "mm"
                raise UsageError(f"{option}: {value:g} {unit} must be positive")
            limits[key] = value
    if limits["length_max"] < limits["length_min"]:
        raise UsageError(
            f"--length-max: {limits['length_max']:g} mm must be at least the minimum length "
            f"({limits['length_min']:g} mm)"
        )
    if limits["bend_max_deg"] > 360.0:
        raise UsageError(f"--bend-max: {limits['bend_max_deg']:g} deg must be at most 360 deg")
    ws = _cached_workspace(
        limits["r_min"],
        limits["length_min"],
        limits["length_max"],
        math.radians(limits["bend_max_deg"]),
        spec.base.height,
        spec.distal.joint_offset,
        spec.distal.reach,
    )
    return robot, ws


@functools.lru_cache(maxsize=4)
def _cached_workspace(
    r_min: float,
    length_min: float,
    length_max: float,
    bend_max: float,
    base_height: float,
    joint_offset: float,
    reach: float,
) -> Any:
    """One workspace per set of limits within a process (its regions are built on first use)."""
    from fabkit.reconfig import ReconfigurableWorkspace

    return ReconfigurableWorkspace(
        r_min,
        length_min,
        length_max,
        bend_max,
        base_height=base_height,
        joint_offset=joint_offset,
        reach=reach,
    )


def _limits_json(ws: Any) -> dict[str, float]:
    return {
        "r_min_mm": ws.r_min,
        "length_min_mm": ws.length_min,
        "length_max_mm": ws.length_max,
        "bend_max_rad": ws.bend_max,
        "bend_max_deg": math.degrees(ws.bend_max),
        "base_height_mm": ws.base_height,
        "joint_offset_mm": ws.joint_offset,
        "reach_mm": ws.reach,
    }


def cmd_workspace(args: argparse.Namespace) -> int:
    out = Path(args.output)
    fmt = out.suffix.lower().lstrip(".")
    if fmt not in WORKSPACE_FORMATS:
        raise UsageError(f"-o: {out.name}: the suffix must be one of .stl .ply .glb .png")
    _, ws = _workspace(args)
    if fmt == "png":
        from fabkit.reconfig.plots import workspace_png

        data = workspace_png(ws, args.which)
    else:
        from fabkit.exporters import export
        from fabkit.reconfig.scene import region_mesh, region_scene

        region = region_scene if fmt == "glb" else region_mesh
        data = export(region(ws, args.which, segments=args.segments), fmt)
    write_file(out, data)
    emit(
        {
            "output": str(out),
            "bytes": len(data),
            "which": args.which,
            "volume_m3": ws.volume_m3(args.which),
            "limits": _limits_json(ws),
        }
    )
    return EXIT_OK


def cmd_synth(args: argparse.Namespace) -> int:
    from fabkit.exporters import export
    from fabkit.reconfig.plots import synthesis_png, workspace_png
    from fabkit.reconfig.scene import scene_index, synthesis_scene
    from fabkit.reconfig.synthesis import synthesize_topologies, why_no_candidate

    p5, p6 = np.array(args.p5, dtype=float), np.array(args.p6, dtype=float)
    if np.linalg.norm(p6 - p5) < 1.0:
        raise UsageError(
            f"--p6: must be at least 1 mm from --p5 (it is {np.linalg.norm(p6 - p5):.3g} mm): "
            "P6 gives the distal link's direction"
        )
    out = Path(args.output)
    if out.exists() and not out.is_dir():
        raise BundleError(f"-o: {out} exists and is not a folder")
    robot, ws = _workspace(args)
    candidates = synthesize_topologies(
        robot, p5, p6, workspace=ws, n_dihedral=args.n_dihedral, keep_invalid=args.all, grid=args.grid
    )
    if not any(c.valid for c in candidates):
        return fail(f"no candidate: {why_no_candidate(ws, p5, p6, args.n_dihedral)}", EXIT_FAILED)
    scene = synthesis_scene(ws, robot, candidates, p5, p6, segments=args.segments)
    files = {
        "scene": "scene.glb",
        "index": "candidates.json",
        "overview": "overview.png",
        "workspace": "reachable.png",
    }
    blobs = {
        "scene.glb": export(scene, "glb"),
        "overview.png": synthesis_png(ws, candidates, p5, p6),
        "reachable.png": workspace_png(ws, "p5"),
    }
    index = scene_index(ws, candidates, p5, p6, files=files, extra={"limits": _limits_json(ws)})
    blobs["candidates.json"] = (json.dumps(index, indent=2) + "\n").encode()
    descriptions = _candidate_descriptions(args, robot, candidates)
    make_folder(out)
    for name, data in blobs.items():
        write_file(out / name, data)
    if descriptions:
        write_folder(out / "urdf", descriptions)
    best = candidates[0]
    emit(
        {
            "output": str(out),
            "files": sorted(blobs) + [f"urdf/{name}" for name in sorted(descriptions)],
            "candidates": len(candidates),
            "valid": sum(c.valid for c in candidates),
            "best": {
                "candidate": best.index,
                "score": best.score,
                "d13": best.d13,
                "d14": best.d14,
                "d23": best.d23,
                "d24": best.d24,
                "chirality": best.chirality,
                "phi1_deg": math.degrees(best.phi1),
                "phi2_deg": math.degrees(best.phi2),
            },
        }
    )
    return EXIT_OK


def _candidate_descriptions(args: argparse.Namespace, robot: Any, candidates: Any) -> dict[str, bytes]:
    """With --urdf or --mjcf: each valid candidate's robot description (``candidate_NN.urdf``,
    ``candidate_NN.xml``, ``meshes/``), at its joint angles for the target; name -> bytes."""
    formats = [f for f, wanted in (("urdf", args.urdf), ("mjcf", args.mjcf)) if wanted]
    if not formats:
        return {}
    from fabkit.api import load_robot
    from fabkit.cli.robot import description_files, link_materials
    from fabkit.generators.robot_description import robot_description
    from fabkit.reconfig.scene import candidate_node

    _, spec, geometry = load_robot(args.robot)
    design, derived = link_materials(spec)
    files: dict[str, bytes] = {}
    for cand in candidates:
        if not cand.valid or cand.link_shape is None:
            continue
        description = robot_description(
            candidate_node(cand),
            cand.robot(),
            cand.link_shape.centre_line(241),
            link_diameter=geometry.diameter_mm,
            design=design,
            derived=derived,
            base_height=spec.base.height,
        )
        files.update(description_files(description, formats))
    return files


def add_reconfig_commands(sub: Any) -> None:
    """Register `fabkit reconfig ...` on the top-level subparsers."""
    parser = sub.add_parser("reconfig", help="reconfigurable workspace and topology synthesis")
    rsub = parser.add_subparsers(dest="reconfig_command", required=True, parser_class=type(parser))

    def common(p: argparse.ArgumentParser) -> argparse.ArgumentParser:
        p.add_argument("robot", nargs="?", help="robot file (TOML); default: the chapter's robot")
        p.add_argument(
            "--chapter-limits",
            action="store_true",
            help="the chapter's link limits (r_min 110 mm, 550-700 mm, a = 5 rad) instead of the "
            "robot's link geometry",
        )
        p.add_argument("--r-min", type=finite, help="minimum bend radius, mm")
        p.add_argument("--length-min", type=finite, help="shortest link, mm")
        p.add_argument("--length-max", type=finite, help="longest link, mm")
        p.add_argument("--bend-max", dest="bend_max_deg", type=finite, help="maximum total bend, deg")
        p.add_argument(
            "--segments",
            type=int,
            default=96,
            choices=range(8, 513),
            metavar="N",
            help="segments of the revolved meshes (8-512)",
        )
        return p

    p = common(rsub.add_parser("workspace", help="the reconfigurable workspace as a mesh or picture"))
    p.add_argument("-o", "--output", required=True, help="FILE.stl, .ply, .glb or .png")
    p.add_argument(
        "--which",
        choices=["joint", "p5", "p5_free"],
        default="p5",
        help="region of the distal joint, of the end effector with the distal joint straight "
        "(default) or free",
    )
    p.set_defaults(func=cmd_workspace)

    p = common(rsub.add_parser("synth", help="link topologies that put the end effector at a pose"))
    p.add_argument("--p5", **point(), required=True, help="end-effector target, mm")
    p.add_argument(
        "--p6", **point(), required=True, help="a point on the distal link (its direction from P5), mm"
    )
    p.add_argument("-o", "--output", required=True, help="folder for scene.glb, candidates.json and pictures")
    p.add_argument(
        "--n-dihedral",
        type=int,
        default=72,
        choices=range(1, 3601),
        metavar="N",
        help="samples of the distal link's turn about P5 -> P6 (1-3600)",
    )
    p.add_argument(
        "--grid",
        type=int,
        default=48,
        choices=range(8, 257),
        metavar="N",
        help="samples per joint of each candidate's workspace surface (8-256)",
    )
    p.add_argument("--all", action="store_true", help="also list the candidates the link cannot reach")
    p.add_argument(
        "--urdf",
        action="store_true",
        help="also write each valid candidate as a URDF with its meshes (urdf/candidate_NN.urdf)",
    )
    p.add_argument(
        "--mjcf", action="store_true", help="also write each valid candidate as MJCF (urdf/candidate_NN.xml)"
    )
    p.set_defaults(func=cmd_synth)
