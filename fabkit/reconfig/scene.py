"""Scenes for AR viewers: one scene (a GLB) per synthesis, and its JSON index.

glTF's conventions hold: metres, +Y up. A root node ``fabkit_reconfig`` turns fabkit's base frame
(mm, +Z up, P1 the origin on the table top) into glTF's; everything else is a child of it, named:

- ``table_frame`` (with ``table_frame_x|y|z``: 100 mm axes in red, green, blue), ``table`` (its top
  at z = 0), ``robot_base`` (the base joint up to where the link leaves it);
- ``reachable_joint`` and ``reachable_p5``: the reconfigurable workspace of the distal joint and of
  the end effector (distal joint straight), translucent (alphaMode BLEND);
- ``target_p5``, ``target_p6``: the pose the user asked for;
- per candidate ``candidate_NN`` (NN its dihedral sample) with ``candidate_NN_link`` (a tube along
  the link's centre line), ``candidate_NN_distal_link`` (the distal link mesh, modelled in its own
  frame and placed by the node's matrix: the chapter's transform, P3 the origin, z towards P4, the
  roll fixed by P5) and ``candidate_NN_workspace`` (the robot's workspace surface, translucent).

The scene is a :class:`fabkit.meshes.MeshScene` (neutral: the exporters write its GLB, from the
command line); fabkit.reconfig imports no exporter.

The index (:func:`scene_index`) lists, per candidate, the node names, distances, chirality, joint
angles, score and the distal pose.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fabkit.meshes import Z_UP_TO_Y_UP, Material, Mesh, MeshScene
from fabkit.reconfig.synthesis import Candidate, DistalGeometry, distal_link_pose
from fabkit.reconfig.workspace import ReconfigurableWorkspace

if TYPE_CHECKING:
    import trimesh

    from fabkit.kinematics.robot import MalleableRobot

FloatArray = NDArray[np.float64]
MM = 1e-3

COLOURS = {
    "table": (0.55, 0.42, 0.30, 1.0),
    "robot_base": (0.25, 0.25, 0.28, 1.0),
    "reachable_joint": (0.20, 0.45, 0.95, 0.18),
    "reachable_p5": (0.20, 0.80, 0.35, 0.12),
    "target_p5": (0.90, 0.10, 0.10, 1.0),
    "target_p6": (0.95, 0.60, 0.10, 1.0),
    "link": (0.85, 0.70, 0.20, 1.0),
    "distal_link": (0.70, 0.72, 0.78, 1.0),
    "workspace": (0.60, 0.30, 0.85, 0.30),
    "x": (0.9, 0.1, 0.1, 1.0),
    "y": (0.1, 0.8, 0.1, 1.0),
    "z": (0.1, 0.2, 0.9, 1.0),
}
"""Base colour and alpha (linear RGBA in [0, 1]) of each kind of node."""


def _material(kind: str) -> Material:
    r, g, b, a = COLOURS[kind]
    return Material(kind, (r, g, b, a))


def _neutral(mesh: trimesh.Trimesh) -> Mesh:
    """A trimesh primitive as the neutral mesh (mm) the exporters take."""
    return Mesh(np.asarray(mesh.vertices, dtype=float), np.asarray(mesh.faces, dtype=np.int64))


def tube_mesh(points: FloatArray, radius: float, sections: int = 12) -> Mesh:
    """A closed tube (mm) along a polyline (n, 3) mm."""
    p = np.asarray(points, dtype=float)
    t = np.gradient(p, axis=0)
    t /= np.linalg.norm(t, axis=1)[:, None]
    ref = np.array([0.0, 0.0, 1.0]) if abs(t[0, 2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    n1 = np.empty_like(p)
    # parallel transport, no twist; on plain floats: a sequence of 3-vectors, where numpy's
    # per-call cost is most of the time (the app draws 72 tubes a synthesis)
    px, py, pz = np.cross(t[0], ref).tolist()
    for i, (tx, ty, tz) in enumerate(t.tolist()):
        along = px * tx + py * ty + pz * tz
        px, py, pz = px - along * tx, py - along * ty, pz - along * tz
        norm = math.sqrt(px * px + py * py + pz * pz)
        px, py, pz = px / norm, py / norm, pz / norm
        n1[i] = (px, py, pz)
    n2 = np.cross(t, n1)
    ang = np.linspace(0, 2 * np.pi, sections, endpoint=False)
    ring = p[:, None] + radius * (
        np.cos(ang)[None, :, None] * n1[:, None] + np.sin(ang)[None, :, None] * n2[:, None]
    )
    verts = np.vstack([ring.reshape(-1, 3), p[:1], p[-1:]])
    k = np.arange(sections)
    k1 = (k + 1) % sections
    a = (np.arange(len(p) - 1) * sections)[:, None]  # each ring's first vertex
    b = a + sections
    # counter-clockwise seen from outside (the ring turns counter-clockwise about the line), as
    # the caps are: a closed surface whose normals face out
    walls = np.stack(
        [np.stack([a + k, b + k1, b + k], -1), np.stack([a + k, a + k1, b + k1], -1)], 1
    ).reshape(-1, 3)
    cap0, cap1 = len(verts) - 2, len(verts) - 1
    last = (len(p) - 1) * sections
    caps = [
        np.stack([np.full(sections, cap0), k1, k], 1),
        np.stack([np.full(sections, cap1), last + k, last + k1], 1),
    ]
    return Mesh(verts, np.concatenate([walls, *caps]))


def _merged(parts: Sequence[Mesh]) -> Mesh:
    """Several meshes as one (vertices not merged)."""
    starts = np.cumsum([0] + [len(m.vertices) for m in parts[:-1]])
    return Mesh(
        np.concatenate([m.vertices for m in parts]),
        np.concatenate([np.asarray(m.faces, dtype=np.int64) + k for m, k in zip(parts, starts, strict=True)]),
    )


def distal_link_mesh(robot: MalleableRobot, tube_diameter: float = 42.0) -> Mesh:
    """The distal link in its own frame (:func:`distal_link_pose`, mm): a short cylinder on the
    joint axis P3 P4 and a tube (the chapter's 42 mm) from the axis to the end effector, capped by
    a ball at P5."""
    import trimesh

    pose = distal_link_pose(robot.points)
    inv = np.linalg.inv(pose)
    local = (inv[:3, :3] @ robot.points.T).T + inv[:3, 3]
    p3, p4, p5 = local[3], local[4], local[5]
    geo = DistalGeometry.of(robot)
    e = (p4 - p3) / np.linalg.norm(p4 - p3)
    foot = p3 - geo.f3 * e
    r = tube_diameter / 2
    parts = [
        trimesh.creation.cylinder(radius=r * 1.2, segment=np.array([p3, p4]), sections=24),
        trimesh.creation.cylinder(radius=r, segment=np.array([foot, p5]), sections=24),
        trimesh.creation.icosphere(subdivisions=2, radius=r * 1.1).apply_translation(p5),
    ]
    return _merged([_neutral(m) for m in parts])


def region_mesh(
    workspace: ReconfigurableWorkspace, which: str, segments: int = 128, tolerance: float = 0.05
) -> Mesh:
    """One region's solid as a watertight mesh (mm): for its STL or PLY (``tolerance``: mm from
    the boundary polylines; a live view takes a coarser one)."""
    return Mesh(*workspace.mesh_arrays(which, segments, tolerance))


def synthesis_scene(
    workspace: ReconfigurableWorkspace,
    robot: MalleableRobot,
    candidates: Sequence[Candidate],
    p5: ArrayLike,
    p6: ArrayLike,
    *,
    segments: int = 64,
    tolerance: float = 0.05,
) -> MeshScene:
    """The scene of one synthesis (module docstring for its nodes), in fabkit's frame (mm, +Z
    up) under the root ``fabkit_reconfig``; its GLB is glTF's (metres, +Y up)."""
    import trimesh

    scene = MeshScene("fabkit_reconfig")
    scene.add("table_frame")
    for k, axis in enumerate("xyz"):
        d = np.zeros(3)
        d[k] = 100.0
        axis_mesh = trimesh.creation.cylinder(radius=3.0, segment=np.array([np.zeros(3), d]), sections=12)
        scene.add(f"table_frame_{axis}", _neutral(axis_mesh), _material(axis), parent="table_frame")
    reach = workspace.extent("p5")
    table = trimesh.creation.box(extents=[2 * reach, 2 * reach, 20.0])
    table.apply_translation([0.0, 0.0, -10.0])
    scene.add("table", _neutral(table), _material("table"))
    height = max(workspace.base_height, 20.0)
    base = trimesh.creation.cylinder(radius=60.0, segment=np.array([[0, 0, 0], [0, 0, height]]), sections=32)
    scene.add("robot_base", _neutral(base), _material("robot_base"))
    for which in ("joint", "p5"):
        scene.add(
            f"reachable_{which}",
            region_mesh(workspace, which, segments, tolerance),
            _material(f"reachable_{which}"),
        )
    for name, point, size in (("target_p5", p5, 15.0), ("target_p6", p6, 10.0)):
        ball = trimesh.creation.icosphere(subdivisions=2, radius=size)
        ball.apply_translation(np.asarray(point, dtype=float))
        scene.add(name, _neutral(ball), _material(name))
    for cand in candidates:
        group = candidate_node(cand)
        scene.add(group)
        if cand.link_shape is not None:
            line = cand.link_shape.centre_line(120)
            line = np.vstack([line, cand.link_shape.joint_point])
            scene.add(f"{group}_link", tube_mesh(line, 8.0), _material("link"), parent=group)
        scene.add(
            f"{group}_distal_link",
            distal_link_mesh(cand.robot()),
            _material("distal_link"),
            parent=group,
            matrix=cand.distal_pose(),
        )
        surface = Mesh(cand.workspace_vertices, cand.workspace_faces)
        scene.add(f"{group}_workspace", surface, _material("workspace"), parent=group)
    return scene


def candidate_node(candidate: Candidate) -> str:
    """The candidate's group node name: ``candidate_NN``, NN its dihedral sample."""
    return f"candidate_{candidate.index:02d}"


def region_scene(workspace: ReconfigurableWorkspace, which: str, segments: int = 128) -> MeshScene:
    """One region as a scene (its GLB: metres, +Y up), node ``reachable_<which>`` under the root
    ``fabkit_reconfig``."""
    scene = MeshScene("fabkit_reconfig")
    kind = f"reachable_{which}" if which != "p5_free" else "reachable_p5"
    scene.add(f"reachable_{which}", region_mesh(workspace, which, segments), _material(kind))
    return scene


def scene_index(
    workspace: ReconfigurableWorkspace,
    candidates: Sequence[Candidate],
    p5: ArrayLike,
    p6: ArrayLike,
    *,
    files: dict[str, str] | None = None,
    extra: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """The JSON index of a synthesis scene (units in the keys)."""
    from fabkit.version import __version__ as version

    ws = workspace
    out: dict[str, Any] = {
        "schema": "fabkit.reconfig-synthesis",
        "schema_version": 1,
        "fabkit_version": version,
        "units": {
            "length": "mm in this file; m in the GLB",
            "angle": "rad and deg",
            "up": "+z here, +y in the GLB",
        },
        "target": {"p5_mm": [float(x) for x in np.asarray(p5)], "p6_mm": [float(x) for x in np.asarray(p6)]},
        "workspace": {
            "r_min_mm": ws.r_min,
            "length_min_mm": ws.length_min,
            "length_max_mm": ws.length_max,
            "bend_max_rad": ws.bend_max,
            "base_height_mm": ws.base_height,
            "joint_offset_mm": ws.joint_offset,
            "reach_mm": ws.reach,
            "volume_joint_m3": ws.volume_m3("joint"),
            "volume_p5_m3": ws.volume_m3("p5"),
        },
        "ranking": "score = sigma_min / sigma_max of dP5/d(phi1, phi2) at the target (1: both joints move "
        "the end effector equally and at right angles); valid candidates first",
        "dihedral_convention": "a2 = cos(psi) e1 + sin(psi) e2; u = P5->P6, e1 = +z made normal to u, "
        "e2 = u x e1",
        "candidates": [],
    }
    if files:
        out["files"] = files
    if extra:
        out.update(extra)
    for cand in candidates:
        entry = cand.as_dict()
        group = candidate_node(cand)
        entry["nodes"] = {
            "group": group,
            "link": f"{group}_link" if cand.link_shape is not None else None,
            "distal_link": f"{group}_distal_link",
            "workspace": f"{group}_workspace",
        }
        entry["distal_pose_gltf"] = _pose_gltf(cand.distal_pose())
        out["candidates"].append(entry)
    if not math.isfinite(out["workspace"]["volume_p5_m3"]):
        raise ValueError("workspace volume is not finite")
    return out


def _pose_gltf(pose_mm: FloatArray) -> list[list[float]]:
    """The distal pose in the GLB's frame (m, +Y up) as the root's child sees it."""
    m = pose_mm.copy()
    m[:3, 3] *= MM
    return (Z_UP_TO_Y_UP @ m).tolist()
