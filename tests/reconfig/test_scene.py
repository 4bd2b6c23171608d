"""Scenes: the Khronos glTF validator's report (where it can be installed), a strict read back with
pygltflib and trimesh (node names, transforms, material alpha), and the JSON index."""

from __future__ import annotations

import io
import json
import struct

import numpy as np
import pytest
import trimesh

from fabkit.api import load_robot as robot_from_file
from fabkit.exporters import export
from fabkit.reconfig.scene import COLOURS, Z_UP_TO_Y_UP, scene_index, synthesis_scene
from fabkit.reconfig.synthesis import synthesize_topologies
from tests.gltf_validator import assert_valid, validator_dir


@pytest.fixture(scope="module")
def synthesis(robot_ws):
    robot = robot_from_file(None)[0]
    pts = robot.fk_points(0.3, 0.8)
    p5, p6 = pts[5], 0.5 * (pts[3] + pts[4])
    cands = synthesize_topologies(robot, p5, p6, workspace=robot_ws, n_dihedral=8, grid=16)
    scene = synthesis_scene(robot_ws, robot, cands, p5, p6, segments=24)
    return robot, cands, p5, p6, export(scene, "glb")


def test_khronos_validator_reports_no_error(synthesis, tmp_path):
    where = validator_dir()
    if where is None:
        pytest.skip(
            "the Khronos glTF validator (npm gltf-validator) is not installed; "
            "test_strict_read_back checks the file instead"
        )
    assert_valid(synthesis[4], tmp_path, where)


def read_glb(data: bytes) -> dict:
    """A strict GLB reader (glTF 2.0, section 4.4): header, chunk lengths and types, 4-byte
    alignment, every accessor inside its buffer view and every buffer view inside the BIN chunk."""
    magic, version, length = struct.unpack_from("<4sII", data, 0)
    assert magic == b"glTF" and version == 2 and length == len(data)
    json_len, json_type = struct.unpack_from("<II", data, 12)
    assert json_type == 0x4E4F534A and json_len % 4 == 0
    doc = json.loads(data[20 : 20 + json_len].decode("utf-8"))
    bin_at = 20 + json_len
    bin_len, bin_type = struct.unpack_from("<II", data, bin_at)
    assert bin_type == 0x004E4942 and bin_at + 8 + bin_len == len(data)
    assert doc["asset"]["version"] == "2.0" and doc["buffers"][0]["byteLength"] <= bin_len
    sizes = {5126: 4, 5125: 4, 5123: 2, 5121: 1}
    comps = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}
    for view in doc["bufferViews"]:
        assert view.get("byteOffset", 0) + view["byteLength"] <= doc["buffers"][0]["byteLength"]
    for acc in doc["accessors"]:
        view = doc["bufferViews"][acc["bufferView"]]
        need = acc.get("byteOffset", 0) + acc["count"] * sizes[acc["componentType"]] * comps[acc["type"]]
        assert need <= view["byteLength"]
    return doc


def _world(doc: dict) -> dict[str, np.ndarray]:
    """Every node's world matrix, from the glTF's own node tree."""
    nodes = doc["nodes"]
    parent = {c: i for i, n in enumerate(nodes) for c in n.get("children", [])}

    def local(n: dict) -> np.ndarray:
        if "matrix" in n:
            return np.array(n["matrix"], dtype=float).reshape(4, 4).T  # column-major
        m = np.eye(4)
        if "rotation" in n:
            x, y, z, w = n["rotation"]
            m[:3, :3] = trimesh.transformations.quaternion_matrix([w, x, y, z])[:3, :3]
        if "scale" in n:
            m[:3, :3] = m[:3, :3] * np.array(n["scale"])
        if "translation" in n:
            m[:3, 3] = n["translation"]
        return m

    out = {}
    for i, n in enumerate(nodes):
        m, j = local(n), i
        while j in parent:
            j = parent[j]
            m = local(nodes[j]) @ m
        out[n["name"]] = m
    return out


def test_strict_read_back(synthesis):
    robot, cands, p5, p6, data = synthesis
    doc = read_glb(data)
    names = [n["name"] for n in doc["nodes"]]
    assert len(names) == len(set(names))
    for fixed in (
        "fabkit_reconfig",
        "table_frame",
        "table",
        "robot_base",
        "reachable_joint",
        "reachable_p5",
        "target_p5",
        "target_p6",
    ):
        assert fixed in names
    world = _world(doc)
    for c in cands:
        group = f"candidate_{c.index:02d}"
        children = {doc["nodes"][k]["name"] for k in doc["nodes"][names.index(group)]["children"]}
        assert children == {f"{group}_distal_link", f"{group}_workspace", f"{group}_link"}
        pose = c.distal_pose()
        pose[:3, 3] *= 1e-3
        assert np.allclose(world[f"{group}_distal_link"], Z_UP_TO_Y_UP @ pose, atol=1e-9)
    # materials: alpha and blending kept
    by_name = {m["name"]: m for m in doc["materials"]}
    for kind in ("reachable_joint", "reachable_p5", "workspace"):
        m = by_name[kind]
        assert m["alphaMode"] == "BLEND"
        assert abs(m["pbrMetallicRoughness"]["baseColorFactor"][3] - COLOURS[kind][3]) <= 1 / 255
    assert by_name["table"].get("alphaMode", "OPAQUE") == "OPAQUE"
    # pygltflib (the reconfig extra) reads the same names and materials
    pygltflib = pytest.importorskip("pygltflib")
    gltf = pygltflib.GLTF2.load_from_bytes(data)
    assert [n.name for n in gltf.nodes] == names
    assert [m.alphaMode for m in gltf.materials] == [m.get("alphaMode", "OPAQUE") for m in doc["materials"]]
    # trimesh's reader: same names and transforms; P5's ball where the target is (metres, +Y up)
    scene = trimesh.load(io.BytesIO(data), file_type="glb")
    assert set(names) <= set(scene.graph.nodes)
    for c in cands:
        node = f"candidate_{c.index:02d}_distal_link"
        matrix, _ = scene.graph.get(node)
        assert np.allclose(matrix, world[node], atol=1e-9)
    ball_m, geom = scene.graph.get("target_p5")
    centre = trimesh.transform_points(scene.geometry[geom].vertices, ball_m).mean(axis=0)
    assert np.allclose(centre, (Z_UP_TO_Y_UP[:3, :3] @ p5) * 1e-3, atol=1e-4)


def test_index_matches_scene_and_candidates(synthesis, robot_ws):
    robot, cands, p5, p6, data = synthesis
    index = scene_index(robot_ws, cands, p5, p6)
    text = json.dumps(index)
    again = json.loads(text)
    gltf_names = {n["name"] for n in read_glb(data)["nodes"]}
    assert len(again["candidates"]) == len(cands)
    for entry, c in zip(again["candidates"], cands, strict=True):
        assert entry["candidate"] == c.index and entry["chirality"] in (-1, 1)
        assert set(entry["nodes"].values()) <= gltf_names
        assert np.isclose(entry["distances_mm"]["d13"], np.linalg.norm(c.points[3] - c.points[1]))
        assert np.isclose(entry["phi1_deg"], np.degrees(c.phi1)) and entry["score"] == c.score


def test_a_tube_is_a_closed_surface_facing_out():
    """Regression: the tube's walls faced in (and against its caps), so a viewer that draws front
    faces only showed a link's or a disc's inside."""
    from fabkit.reconfig.scene import tube_mesh

    radius, sections = 20.0, 24
    bent = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 30.0], [10.0, 0.0, 55.0], [30.0, 5.0, 70.0]])
    for line in (np.array([[0.0, 0.0, -5.0], [0.0, 0.0, 5.0]]), bent):
        mesh = tube_mesh(line, radius, sections)
        t = trimesh.Trimesh(mesh.vertices, mesh.faces, process=False)
        assert t.is_winding_consistent and t.is_watertight
        assert t.volume > 0
    # the 10 mm disc: a prism on a regular 24-gon of circumradius 20 mm, (n/2) r^2 sin(2 pi/n) x h
    disc = tube_mesh(np.array([[0.0, 0.0, -5.0], [0.0, 0.0, 5.0]]), radius, sections)
    volume = trimesh.Trimesh(disc.vertices, disc.faces, process=False).volume
    assert volume == pytest.approx(sections / 2 * radius**2 * np.sin(2 * np.pi / sections) * 10.0, rel=1e-9)
