"""`fabkit robot urdf` and `fabkit reconfig synth --urdf --mjcf`: the files read by ROS's parser
(urdfdom's check_urdf), Pinocchio (URDF) and MuJoCo (MJCF), whose forward kinematics of tool0
agree with fabkit's distance-geometry FK within 1e-6 mm at 1000 random joint angles, for the
chapter's robot and three synthesised candidates."""

from __future__ import annotations

import json
import shutil
import subprocess

import mujoco
import numpy as np
import pinocchio
import pytest

from fabkit.api import load_robot
from fabkit.kinematics import MalleableRobot

FK_TOLERANCE_MM = 1e-6
"""The issue's bound; the files carry every digit of a double, so the readers' FK is ~1e-11 mm."""


@pytest.fixture(scope="module", params=["chapter", "candidates"])
def robots(request, tmp_path_factory):
    """[(name, URDF path, MJCF path, fabkit's robot at the files' configuration)]: the chapter's
    robot, or the first three valid candidates of a synthesis (its scene needs trimesh: the
    light install writes the robot file's description only)."""
    from fabkit.cli import main

    out = tmp_path_factory.mktemp("urdf")
    if request.param == "chapter":
        args = ["robot", "urdf", "-o", str(out), "--format", "urdf", "--format", "mjcf"]
        assert main(args) == 0
        found = [("chapter_robot", out, load_robot(None)[0])]
    else:
        pytest.importorskip("trimesh", reason="fabkit reconfig synth's scene needs trimesh")
        args = ["reconfig", "synth", "--chapter-limits", "--p5", "-736.9", "-73.7", "663.1"]
        args += ["--p6", "-600", "-60", "640", "--n-dihedral", "12", "--grid", "8", "-o", str(out)]
        assert main([*args, "--urdf", "--mjcf"]) == 0
        index = json.loads((out / "candidates.json").read_text())
        found = []
        for cand in [c for c in index["candidates"] if c["valid"]][:3]:
            points = np.array([cand["points_mm"][f"P{i}"] for i in range(6)])
            found.append(
                (f"candidate_{cand['candidate']:02d}", out / "urdf", MalleableRobot.from_points(points))
            )
        assert len(found) == 3
    return [(name, folder / f"{name}.urdf", folder / f"{name}.xml", robot) for name, folder, robot in found]


def _angles(seed: int) -> np.ndarray:
    return np.random.default_rng(seed).uniform(0.0, 2 * np.pi, (1000, 2))


@pytest.mark.skipif(shutil.which("check_urdf") is None, reason="needs check_urdf (apt liburdfdom-tools)")
def test_check_urdf_accepts_every_file(robots):
    for name, urdf, _, _ in robots:
        run = subprocess.run(["check_urdf", str(urdf)], capture_output=True, text=True, timeout=60)
        assert run.returncode == 0, run.stdout + run.stderr
        assert f"robot name is: {name}" in run.stdout
        assert "root Link: base_link has 1 child(ren)" in run.stdout
        for link in ("malleable_link", "distal_link", "tool0"):
            assert f"child(1):  {link}" in run.stdout


def test_pinocchio_forward_kinematics_is_fabkits(robots):
    for k, (name, urdf, _, robot) in enumerate(robots):
        model = pinocchio.buildModelFromUrdf(str(urdf))
        data = model.createData()
        assert model.nq == 4 and model.nv == 2, name  # two continuous joints: (cos, sin) each
        frame = model.getFrameId("tool0")
        phi = _angles(k)
        reference = robot.fk(phi[:, 0], phi[:, 1])
        worst = 0.0
        for (a, b), p5 in zip(phi, reference, strict=True):
            q = np.array([np.cos(a), np.sin(a), np.cos(b), np.sin(b)])
            pinocchio.framesForwardKinematics(model, data, q)
            worst = max(worst, float(np.linalg.norm(data.oMf[frame].translation * 1e3 - p5)))
        assert worst < FK_TOLERANCE_MM, (name, worst)


def test_mujoco_forward_kinematics_is_fabkits(robots):
    for k, (name, _, mjcf, robot) in enumerate(robots):
        model = mujoco.MjModel.from_xml_path(str(mjcf))
        data = mujoco.MjData(model)
        site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "tool0")
        phi = _angles(100 + k)
        reference = robot.fk(phi[:, 0], phi[:, 1])
        worst = 0.0
        for (a, b), p5 in zip(phi, reference, strict=True):
            data.qpos[:] = (a, b)
            mujoco.mj_kinematics(model, data)
            worst = max(worst, float(np.linalg.norm(data.site_xpos[site] * 1e3 - p5)))
        assert worst < FK_TOLERANCE_MM, (name, worst)


def test_the_configured_keyframe_puts_tool0_at_the_robot_files_end_effector(robots):
    """For a candidate: at its joint angles for the synthesis's target."""
    name, _, mjcf, robot = robots[0]
    model = mujoco.MjModel.from_xml_path(str(mjcf))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, "configured"))
    mujoco.mj_kinematics(model, data)
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "tool0")
    assert np.linalg.norm(data.site_xpos[site] * 1e3 - robot.points[5]) < FK_TOLERANCE_MM


def test_the_readers_agree_on_masses_and_inertias(robots):
    """Pinocchio and MuJoCo read the same mass, centre of mass and inertia of every body."""
    for name, urdf, mjcf, _ in robots:
        pin_model = pinocchio.buildModelFromUrdf(str(urdf))
        mj_model = mujoco.MjModel.from_xml_path(str(mjcf))
        for body in ("malleable_link", "distal_link"):
            inertia = pin_model.inertias[
                pin_model.getJointId("joint_1" if body == "malleable_link" else "joint_2")
            ]
            b = mujoco.mj_name2id(mj_model, mujoco.mjtObj.mjOBJ_BODY, body)
            assert mj_model.body_mass[b] == pytest.approx(inertia.mass, rel=1e-12), name
            assert np.allclose(mj_model.body_ipos[b], inertia.lever, atol=1e-12), name
            assert np.allclose(
                np.sort(mj_model.body_inertia[b]), np.linalg.eigvalsh(inertia.inertia), rtol=1e-9
            )


def test_an_existing_file_or_foreign_folder_is_not_replaced(run_cli, tmp_path):
    taken = tmp_path / "taken"
    taken.write_text("mine")
    code, _, err = run_cli("robot", "urdf", "-o", taken)
    assert code == 3 and "is not a folder" in err
    folder = tmp_path / "notes"
    folder.mkdir()
    (folder / "notes.txt").write_text("mine")
    code, _, err = run_cli("robot", "urdf", "-o", folder)
    assert code == 3 and "holds files other than a robot description's" in err
    assert taken.read_text() == "mine" and [p.name for p in folder.iterdir()] == ["notes.txt"]


def test_a_bad_robot_file_exits_2_and_writes_nothing(run_cli, tmp_path):
    robot = tmp_path / "robot.toml"
    robot.write_text("[link]\nlength = 900.0\n")
    code, _, err = run_cli("robot", "urdf", robot, "-o", tmp_path / "out")
    assert code == 2 and "link.length: 900 mm is outside the link's range 550-700 mm" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["robot.toml"]


def test_pinocchio_reads_every_mesh_with_its_colour(robots):
    from fabkit.generators.robot_description import COLOURS

    for name, urdf, _, _ in robots:
        model = pinocchio.buildModelFromUrdf(str(urdf))
        visual = pinocchio.buildGeomFromUrdf(
            model, str(urdf), pinocchio.GeometryType.VISUAL, package_dirs=[str(urdf.parent)]
        )
        assert [o.meshPath for o in visual.geometryObjects] == [
            str(urdf.parent / "meshes" / f"{name}_{body}.stl")
            for body in (
                "base_link_base",
                "malleable_link_sheath",
                "malleable_link_terminations",
                "distal_link_distal_tube",
            )
        ]
        for o in visual.geometryObjects:
            kind = next(k for k in COLOURS if o.meshPath.endswith(f"_{k}.stl"))
            assert np.allclose(o.meshColor, COLOURS[kind], atol=1e-6), o.meshPath


def _rpy_matrix(roll, pitch, yaw):
    def turn(axis, angle):
        c, s = np.cos(angle), np.sin(angle)
        i, j = [k for k in range(3) if k != axis]
        m = np.eye(3)
        m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
        return m if axis != 1 else m.T  # about y the sine's sign turns

    return turn(2, yaw) @ turn(1, pitch) @ turn(0, roll)


def test_rpy_gives_the_rotation_back_even_at_the_gimbal_lock():
    from fabkit.exporters.urdf import rpy

    rng = np.random.default_rng(11)
    rotations = [np.linalg.qr(rng.normal(size=(3, 3)))[0] for _ in range(200)]
    rotations = [q * np.sign(np.linalg.det(q)) for q in rotations]
    for pitch in (np.pi / 2, -np.pi / 2, np.pi / 2 - 1e-8, -np.pi / 2 + 3e-9):
        rotations += [_rpy_matrix(a, pitch, b) for a, b in rng.uniform(-np.pi, np.pi, (20, 2))]
    for r in rotations:
        assert np.abs(_rpy_matrix(*rpy(r)) - r).max() < 1e-14


def test_the_readers_tool0_frame_is_fabkits(run_cli, tmp_path):
    """Orientation too: tool0's axes in Pinocchio and MuJoCo are the description's (z along the
    distal link, x along the distal axis)."""
    from fabkit.cli.robot import robot_file_description

    code, _, err = run_cli("robot", "urdf", "-o", tmp_path, "--format", "urdf", "--format", "mjcf")
    assert code == 0, err
    urdf, mjcf = tmp_path / "chapter_robot.urdf", tmp_path / "chapter_robot.xml"
    description = robot_file_description(None)
    model = pinocchio.buildModelFromUrdf(str(urdf))
    data = model.createData()
    mj = mujoco.MjModel.from_xml_path(str(mjcf))
    mj_data = mujoco.MjData(mj)
    site = mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_SITE, "tool0")
    for a, b in _angles(5)[:100]:
        pose = description.tool_pose((a, b))
        pinocchio.framesForwardKinematics(model, data, np.array([np.cos(a), np.sin(a), np.cos(b), np.sin(b)]))
        assert np.abs(data.oMf[model.getFrameId("tool0")].rotation - pose[:3, :3]).max() < 1e-12
        mj_data.qpos[:] = (a, b)
        mujoco.mj_kinematics(mj, mj_data)
        assert np.abs(mj_data.site_xmat[site].reshape(3, 3) - pose[:3, :3]).max() < 1e-12
