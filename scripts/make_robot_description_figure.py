"""Render docs/images/robot-description.png from the URDF `fabkit robot urdf` writes: the files
are read back by yourdfpy (meshes and all), posed at the robot file's joint angles, and drawn with
fabkit's own 3D picture code (fabkit.exporters.plot.scene_png), with each frame's x, y, z axes in
red, green and blue.

Run: python scripts/make_robot_description_figure.py
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import yourdfpy

from fabkit.api import load_robot
from fabkit.bundle.writer import write_file
from fabkit.cli import main
from fabkit.exporters import export
from fabkit.generators.mesh import Scene
from fabkit.generators.robot_description import swept_tube

OUT = Path(__file__).resolve().parents[1] / "docs" / "images" / "robot-description.png"
COLOURS = {"base": "#404047", "sheath": "#d9b233", "terminations": "#2659bf", "distal_tube": "#b3b8c7"}
FRAMES = ("base_link", "malleable_link", "distal_link", "tool0")


def figure() -> bytes:
    robot = load_robot(None)[0]
    with tempfile.TemporaryDirectory() as tmp:
        assert main(["robot", "urdf", "-o", tmp]) == 0
        urdf = yourdfpy.URDF.load(str(Path(tmp) / "chapter_robot.urdf"))
    angles = robot.joint_angles()
    urdf.update_cfg(np.array(angles))
    scene = Scene(
        f"chapter_robot.urdf at joint_1 = {np.degrees(angles[0]):.1f} deg, "
        f"joint_2 = {np.degrees(angles[1]):.1f} deg",
        elevation=18.0,
        azimuth=-35.0,
    )
    for node in urdf.scene.graph.nodes_geometry:
        transform, name = urdf.scene.graph[node]
        mesh = urdf.scene.geometry[name]
        vertices = (np.asarray(mesh.vertices) @ transform[:3, :3].T + transform[:3, 3]) * 1e3  # mm
        kind = next(k for k in COLOURS if name.endswith(f"_{k}.stl") or k in name)
        scene.add(vertices, np.asarray(mesh.faces), COLOURS[kind])
    for frame in FRAMES:
        pose = urdf.get_transform(frame, "base_link")
        origin = pose[:3, 3] * 1e3
        for k, colour in enumerate(("#e01a1a", "#1ab31a", "#1a33e6")):
            axis = swept_tube(np.array([origin, origin + 120.0 * pose[:3, k]]), 6.0, sections=12)
            scene.add(axis.vertices, axis.faces, colour)
        label = "base_link, malleable_link (P1)" if frame == "base_link" else frame
        if frame != "malleable_link":  # both at P1: one label
            scene.labels.append((tuple(origin + np.array([15.0, 0.0, 25.0])), label))
    return export(scene, "png")


if __name__ == "__main__":
    write_file(OUT, figure())
    print(OUT)
