"""STL and GLB as an independent reader sees them: the one STL writer's files read back watertight
by trimesh (the parts', the robot's workspace, a reconfiguration region), and every GLB up the
way docs/conventions.md says (glTF's +Y, under a root node that turns fabkit's +Z into it), read
node by node and accessor by accessor with pygltflib."""

from __future__ import annotations

import io
import json
import subprocess
import sys

import numpy as np
import pytest

from fabkit.exporters import export
from fabkit.meshes import Mesh

trimesh = pytest.importorskip("trimesh")
pygltflib = pytest.importorskip("pygltflib")

COMPONENTS = {5126: np.float32, 5125: np.uint32}
WIDTH = {"SCALAR": 1, "VEC3": 3}


def world_positions(data: bytes) -> dict[str, np.ndarray]:
    """Every mesh node's vertices in the GLB's world frame (m), from the file's own node matrices
    and accessors."""
    gltf = pygltflib.GLTF2.load_from_bytes(data)
    blob = gltf.binary_blob()
    parent = {c: i for i, n in enumerate(gltf.nodes) for c in (n.children or [])}

    def local(i: int) -> np.ndarray:
        m = gltf.nodes[i].matrix
        return np.eye(4) if m is None else np.array(m, float).reshape(4, 4).T  # column-major

    def accessor(k: int) -> np.ndarray:
        acc = gltf.accessors[k]
        view = gltf.bufferViews[acc.bufferView]
        start = (view.byteOffset or 0) + (acc.byteOffset or 0)
        values = np.frombuffer(blob, COMPONENTS[acc.componentType], acc.count * WIDTH[acc.type], start)
        return values.reshape(acc.count, WIDTH[acc.type]).astype(float)

    out = {}
    for i, node in enumerate(gltf.nodes):
        if node.mesh is None:
            continue
        m, j = local(i), i
        while j in parent:
            j = parent[j]
            m = local(j) @ m
        v = accessor(gltf.meshes[node.mesh].primitives[0].attributes.POSITION)
        out[node.name] = v @ m[:3, :3].T + m[:3, 3]
    return out


def _watertight_stl(data: bytes):
    loaded = trimesh.load(io.BytesIO(data), file_type="stl")  # merges the STL's corners
    assert len(data) == 84 + 50 * len(loaded.faces)
    assert loaded.is_watertight and loaded.is_winding_consistent
    return loaded


@pytest.mark.cad
def test_part_stls_read_back_watertight_with_the_solids_volume(full_bundles):
    import cadquery as cq

    bundle = full_bundles["tutorial"]
    stls = sorted((bundle / "print").glob("*.stl"))
    assert stls
    for stl in stls:
        loaded = _watertight_stl(stl.read_bytes())
        volume = cq.importers.importStep(str(stl.with_suffix(".step"))).val().Volume()  # OCCT's
        assert loaded.volume == pytest.approx(volume, rel=0.01), stl.name


def test_robot_workspace_stl_reads_back_watertight(tmp_path):
    out = tmp_path / "w.stl"
    run = subprocess.run(
        [sys.executable, "-m", "fabkit", "robot", "workspace", "-o", str(out), "--resolution", "24"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    loaded = _watertight_stl(out.read_bytes())
    assert len(loaded.faces) == json.loads(run.stdout)["triangles"] == 2 * 24 * 24
    assert loaded.euler_number == 0  # the joint torus: a closed surface of genus 1


def test_region_stl_reads_back_watertight_with_its_volume(robot_ws_small):
    from fabkit.reconfig.scene import region_mesh

    loaded = _watertight_stl(export(region_mesh(robot_ws_small, "p5", 48), "stl"))
    expected = robot_ws_small.volume_m3("p5") * 1e9
    assert loaded.volume == pytest.approx(expected, rel=0.01)


@pytest.fixture(scope="module")
def robot_ws_small():
    pytest.importorskip("scipy")
    from fabkit.reconfig import ReconfigurableWorkspace

    return ReconfigurableWorkspace.chapter(base_height=60.0, joint_offset=40.0)


def test_a_mesh_glb_is_the_mesh_turned_up_in_metres():
    """A lone mesh: glTF's (x, y, z) is fabkit's (x, z, -y) in metres, so its +Z is glTF's +Y."""
    rng = np.random.default_rng(7)
    tet = Mesh(
        rng.uniform(-50, 50, (4, 3)) + [0, 0, 300], np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    )
    world = world_positions(export(tet, "glb"))["mesh"]
    expected = np.column_stack([tet.vertices[:, 0], tet.vertices[:, 2], -tet.vertices[:, 1]]) * 1e-3
    assert np.allclose(world, expected, atol=1e-7)
    assert world[:, 1].mean() == pytest.approx(0.3, abs=0.06)  # 300 mm up is 0.3 m up (+Y)


@pytest.mark.cad
@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_the_link_glb_stands_along_gltf_plus_y(full_bundles, preset):
    """The link's axis (+Z, from the proximal mounting face at 0 to the distal one at the link's
    length) is glTF's +Y: the distal termination sits one link length above the proximal along
    +Y, both centred on the Y axis, in metres."""
    from fabkit.derived import derive
    from fabkit.params import load_preset

    design = load_preset(preset)
    length_m = derive(design).link_length_mm * 1e-3
    data = (full_bundles[preset] / "print" / "link-assembly.glb").read_bytes()
    gltf = pygltflib.GLTF2.load_from_bytes(data)
    assert gltf.nodes[0].name == "link-assembly" and gltf.scenes[0].nodes == [0]
    world = world_positions(data)
    every = np.concatenate(list(world.values()))
    assert every[:, 1].min() == pytest.approx(0.0, abs=1e-6)
    assert every[:, 1].max() == pytest.approx(length_m, abs=1e-6)
    for name in ("termination-proximal", "termination-distal"):
        v = world[name]
        centre = 0.5 * (v.min(axis=0) + v.max(axis=0))
        assert abs(centre[0]) < 1e-4 and abs(centre[2]) < 1e-4, name  # on glTF's Y axis
    prox, dist = world["termination-proximal"], world["termination-distal"]
    assert prox[:, 1].min() == pytest.approx(0.0, abs=1e-6)
    assert dist[:, 1].max() == pytest.approx(length_m, abs=1e-6)


@pytest.mark.cad
def test_the_khronos_validator_finds_nothing_in_the_link_and_mesh_glbs(full_bundles, tmp_path):
    from tests.gltf_validator import assert_valid, validator_dir

    where = validator_dir()
    if where is None:
        pytest.skip("the Khronos glTF validator (npm gltf-validator) is not installed")
    for preset in ("tutorial", "chapter"):
        assert_valid((full_bundles[preset] / "print" / "link-assembly.glb").read_bytes(), tmp_path, where)
    tet = Mesh(np.eye(4, 3) * 10, np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]))
    assert_valid(export(tet, "glb"), tmp_path, where)
