"""A second, independent URDF reader (yourdfpy, on trimesh) loads `fabkit robot urdf`'s file
with its meshes: every mesh watertight, tool0 where fabkit's FK puts the end effector."""

from __future__ import annotations

import numpy as np
import trimesh
import yourdfpy

from fabkit.api import load_robot


def test_yourdfpy_loads_the_urdf_and_its_watertight_meshes(run_cli, tmp_path):
    code, _, err = run_cli("robot", "urdf", "-o", tmp_path)
    assert code == 0, err
    urdf = yourdfpy.URDF.load(str(tmp_path / "chapter_robot.urdf"), build_collision_scene_graph=True)
    assert urdf.robot.name == "chapter_robot"
    assert sorted(urdf.actuated_joint_names) == ["joint_1", "joint_2"]
    meshes = sorted(tmp_path.glob("meshes/*.stl"))
    assert len(meshes) == 4
    for path in meshes:
        mesh = trimesh.load(path, force="mesh")
        assert mesh.is_watertight and mesh.is_winding_consistent, path.name
    geometry = urdf.scene.geometry
    assert len(geometry) == 4 and all(g.is_watertight for g in geometry.values())
    robot = load_robot(None)[0]
    for phi in np.random.default_rng(3).uniform(0, 2 * np.pi, (20, 2)):
        urdf.update_cfg(phi)
        tool = urdf.get_transform("tool0", "base_link")
        assert np.linalg.norm(tool[:3, 3] * 1e3 - robot.fk(*phi)) < 1e-6
    # the meshes are mm, scaled to metres: the sheath's extent is the link's, about 0.6 m
    extent = urdf.scene.bounds[1] - urdf.scene.bounds[0]
    assert 0.5 < extent.max() < 2.0
