"""Scenes for AR viewers: one GLB per synthesis, and its JSON index.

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

The index (:func:`scene_index`) lists, per candidate, the node names, distances, chirality, joint
angles, score and the distal pose.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fabkit.reconfig.synthesis import Candidate, DistalGeometry, distal_link_pose
from fabkit.reconfig.workspace import ReconfigurableWorkspace

if TYPE_CHECKING:
    import trimesh

    from fabkit.kinematics.robot import MalleableRobot

FloatArray = NDArray[np.float64]
MM = 1e-3
Z_UP_TO_Y_UP = np.array([[1.0, 0, 0, 0], [0, 0, 1.0, 0], [0, -1.0, 0, 0], [0, 0, 0, 1.0]])
"""(x, y, z) -> (x, z, -y): fabkit's +Z up to glTF's +Y up (a rotation, right-handed)."""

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


def _material(name: str, rgba: Sequence[float]) -> Any:
    from trimesh.visual.material import PBRMaterial

    blend = rgba[3] < 1.0
    return PBRMaterial(
        name=name,
        baseColorFactor=[float(c) for c in rgba],
        metallicFactor=0.0,
        roughnessFactor=0.8,
        alphaMode="BLEND" if blend else "OPAQUE",
        doubleSided=blend,
    )


def _painted(mesh: trimesh.Trimesh, kind: str) -> trimesh.Trimesh:
    """A copy in metres with the kind's material."""
    import trimesh

    out = trimesh.Trimesh(np.asarray(mesh.vertices) * MM, np.asarray(mesh.faces), process=False)
    out.visual = trimesh.visual.TextureVisuals(material=_material(kind, COLOURS[kind]))
    return out


def _node(scene: trimesh.Scene, name: str, parent: Any, matrix: FloatArray | None = None) -> None:
    scene.graph.update(frame_from=parent, frame_to=name, matrix=np.eye(4) if matrix is None else matrix)


def _add(
    scene: trimesh.Scene,
    name: str,
    parent: str,
    mesh: trimesh.Trimesh,
    kind: str,
    matrix_mm: FloatArray | None = None,
) -> None:
    m = np.eye(4) if matrix_mm is None else matrix_mm.copy()
    m[:3, 3] *= MM
    scene.add_geometry(
        _painted(mesh, kind), node_name=name, geom_name=name, parent_node_name=parent, transform=m
    )


def _tube(points: FloatArray, radius: float, sections: int = 12) -> trimesh.Trimesh:
    """A closed tube (mm) along a polyline (n, 3) mm."""
    import trimesh

    p = np.asarray(points, dtype=float)
    t = np.gradient(p, axis=0)
    t /= np.linalg.norm(t, axis=1)[:, None]
    ref = np.array([0.0, 0.0, 1.0]) if abs(t[0, 2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    n1 = np.empty_like(p)
    prev = np.cross(t[0], ref)
    for i in range(len(p)):  # parallel transport, no twist
        v = prev - (prev @ t[i]) * t[i]
        n1[i] = v / np.linalg.norm(v)
        prev = n1[i]
    n2 = np.cross(t, n1)
    ang = np.linspace(0, 2 * np.pi, sections, endpoint=False)
    ring = p[:, None] + radius * (
        np.cos(ang)[None, :, None] * n1[:, None] + np.sin(ang)[None, :, None] * n2[:, None]
    )
    verts = np.vstack([ring.reshape(-1, 3), p[:1], p[-1:]])
    k = np.arange(sections)
    k1 = (k + 1) % sections
    faces = []
    for i in range(len(p) - 1):
        a, b = i * sections, (i + 1) * sections
        faces += [np.stack([a + k, b + k, b + k1], 1), np.stack([a + k, b + k1, a + k1], 1)]
    cap0, cap1 = len(verts) - 2, len(verts) - 1
    last = (len(p) - 1) * sections
    faces += [
        np.stack([np.full(sections, cap0), k1, k], 1),
        np.stack([np.full(sections, cap1), last + k, last + k1], 1),
    ]
    return trimesh.Trimesh(verts, np.concatenate(faces), process=False)


def _merged(parts: Sequence[trimesh.Trimesh]) -> tuple[FloatArray, NDArray[np.int64]]:
    """Vertices and faces of several meshes as one."""
    verts, faces, count = [], [], 0
    for part in parts:
        verts.append(np.asarray(part.vertices, dtype=float))
        faces.append(np.asarray(part.faces, dtype=np.int64) + count)
        count += len(part.vertices)
    return np.concatenate(verts), np.concatenate(faces)


def distal_link_mesh(robot: MalleableRobot, tube_diameter: float = 42.0) -> trimesh.Trimesh:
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
    mesh = trimesh.Trimesh(*_merged(parts), process=False)
    return mesh


def synthesis_scene(
    workspace: ReconfigurableWorkspace,
    robot: MalleableRobot,
    candidates: Sequence[Candidate],
    p5: ArrayLike,
    p6: ArrayLike,
    *,
    segments: int = 64,
) -> trimesh.Scene:
    """The scene of one synthesis (module docstring for its nodes)."""
    import trimesh

    scene = trimesh.Scene()
    root = "fabkit_reconfig"
    _node(scene, root, scene.graph.base_frame, Z_UP_TO_Y_UP)
    _node(scene, "table_frame", root)
    for k, axis in enumerate("xyz"):
        d = np.zeros(3)
        d[k] = 100.0
        _add(
            scene,
            f"table_frame_{axis}",
            "table_frame",
            trimesh.creation.cylinder(radius=3.0, segment=np.array([np.zeros(3), d]), sections=12),
            axis,
        )
    reach = workspace.extent("p5")
    table = trimesh.creation.box(extents=[2 * reach, 2 * reach, 20.0])
    table.apply_translation([0.0, 0.0, -10.0])
    _add(scene, "table", root, table, "table")
    height = max(workspace.base_height, 20.0)
    _add(
        scene,
        "robot_base",
        root,
        trimesh.creation.cylinder(radius=60.0, segment=np.array([[0, 0, 0], [0, 0, height]]), sections=32),
        "robot_base",
    )
    for which in ("joint", "p5"):
        _add(scene, f"reachable_{which}", root, workspace.mesh(which, segments), f"reachable_{which}")
    for name, point, size in (("target_p5", p5, 15.0), ("target_p6", p6, 10.0)):
        ball = trimesh.creation.icosphere(subdivisions=2, radius=size)
        ball.apply_translation(np.asarray(point, dtype=float))
        _add(scene, name, root, ball, name)
    for cand in candidates:
        group = candidate_node(cand)
        _node(scene, group, root)
        if cand.link_shape is not None:
            line = cand.link_shape.centre_line(120)
            line = np.vstack([line, cand.link_shape.joint_point])
            _add(scene, f"{group}_link", group, _tube(line, 8.0), "link")
        cand_robot = cand.robot()
        _add(
            scene,
            f"{group}_distal_link",
            group,
            distal_link_mesh(cand_robot),
            "distal_link",
            cand.distal_pose(),
        )
        _add(scene, f"{group}_workspace", group, cand.workspace, "workspace")
    return scene


def candidate_node(candidate: Candidate) -> str:
    """The candidate's group node name: ``candidate_NN``, NN its dihedral sample."""
    return f"candidate_{candidate.index:02d}"


def scene_glb(scene: trimesh.Scene) -> bytes:
    """The scene as GLB bytes."""
    data = scene.export(file_type="glb")
    return bytes(data)


def region_bytes(
    workspace: ReconfigurableWorkspace, which: str, file_type: str, segments: int = 128
) -> bytes:
    """One region's mesh as bytes: ``file_type`` "stl", "ply" (mm) or "glb" (metres, +Y up as
    glTF requires)."""
    if file_type == "glb":
        return region_scene_glb(workspace, which, segments)
    if file_type not in ("stl", "ply"):
        raise ValueError(f"file_type: {file_type!r} must be stl, ply or glb")
    data = workspace.mesh(which, segments).export(file_type=file_type)
    return data if isinstance(data, bytes) else str(data).encode()


def region_scene_glb(workspace: ReconfigurableWorkspace, which: str, segments: int = 128) -> bytes:
    """One region as a GLB (metres, +Y up), node ``reachable_<which>``."""
    import trimesh

    scene = trimesh.Scene()
    _node(scene, "fabkit_reconfig", scene.graph.base_frame, Z_UP_TO_Y_UP)
    kind = f"reachable_{which}" if which != "p5_free" else "reachable_p5"
    mesh = _painted(workspace.mesh(which, segments), kind)
    scene.add_geometry(
        mesh,
        node_name=f"reachable_{which}",
        geom_name=f"reachable_{which}",
        parent_node_name="fabkit_reconfig",
    )
    return scene_glb(scene)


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
