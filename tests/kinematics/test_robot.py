"""MalleableRobot: FK against rotation matrices, IK round trips, residual, classes, conventions."""

from __future__ import annotations

import ast
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from fabkit.kinematics.link import CHAPTER_ROBOT_LINK, LinkShapeError, robot_points
from fabkit.kinematics.robot import CLASSES, MalleableRobot, RobotGeometryError
from tests.kinematics.suites import random_robot, rotate

SEED = 7


def reference_fk(robot: MalleableRobot, phi1, phi2):
    """Independent formulation: rotate P5 about the distal axis, then the chain about the base."""
    p = robot.points
    f1, f2 = robot.joint_angles()
    p5 = rotate(p[5], p[3], p[4] - p[3], np.asarray(phi2) - f2)
    return rotate(p5, p[1], p[2] - p[1], np.asarray(phi1) - f1)


def test_fk_matches_rotation_matrices_on_1000_topologies():
    rng = np.random.default_rng(SEED)
    worst = 0.0
    for n in range(1000):
        robot = random_robot(rng, CLASSES[n % 4])
        phi = rng.uniform(-2 * np.pi, 4 * np.pi, size=(2, 16))
        worst = max(worst, np.abs(robot.fk(*phi) - reference_fk(robot, *phi)).max())
    assert worst <= 1e-6, worst


def test_fk_bilinear_form_is_the_distance_geometry_chain():
    rng = np.random.default_rng(SEED + 1)
    for n in range(200):
        robot = random_robot(rng, CLASSES[n % 4])
        phi = rng.uniform(-7, 7, size=(2, 50))
        chain = robot.fk_points(*phi)[..., 5, :]
        assert np.abs(robot.fk(*phi) - chain).max() < 1e-9
        assert np.abs(robot.fk(float(phi[0, 0]), float(phi[1, 0])) - chain[0]).max() < 1e-9


def test_fk_reproduces_the_current_point_and_broadcasts():
    robot = random_robot(np.random.default_rng(1), "general")
    np.testing.assert_allclose(robot.fk(*robot.joint_angles()), robot.points[5], atol=1e-9)
    assert robot.fk(np.zeros((4, 5)), 0.3).shape == (4, 5, 3)
    assert robot.fk_points(np.zeros(3), np.ones(3)).shape == (3, 6, 3)


def test_joint_angle_convention_is_right_handed():
    robot = random_robot(np.random.default_rng(2), "general")
    p = robot.points
    f1, f2 = robot.joint_angles()
    turned = p.copy()
    turned[3:] = rotate(p[3:], p[1], p[2] - p[1], np.full(3, 0.2))  # +0.2 rad about P1 -> P2
    assert MalleableRobot(turned).joint_angles()[0] == pytest.approx((f1 + 0.2) % (2 * np.pi))
    turned = p.copy()
    turned[5] = rotate(p[5], p[3], p[4] - p[3], np.array(0.3))  # +0.3 rad about P3 -> P4
    assert MalleableRobot(turned).joint_angles()[1] == pytest.approx((f2 + 0.3) % (2 * np.pi))


@pytest.mark.parametrize("cls,branches", [("general", 1), ("spherical", 2), ("puma", 2), ("scara", 2)])
def test_ik_round_trip_and_branch_counts(cls, branches):
    rng = np.random.default_rng(SEED)
    counts, worst = [], 0.0
    for _ in range(200):
        robot = random_robot(rng, cls)
        targets = robot.fk(*rng.uniform(0, 2 * np.pi, size=(2, 20)))
        sol = robot.ik(targets)
        assert sol.shape == (20, 2, 2)
        valid = ~np.isnan(sol[..., 0])
        reached = robot.fk(sol[..., 0], sol[..., 1])
        worst = max(worst, np.abs(reached - targets[:, None])[valid].max())
        counts.append(valid.sum(axis=1))
    counts = np.concatenate(counts)
    assert worst <= 1e-6, worst
    # the scalar path gives the batched answer
    single = np.array([robot.ik(p) for p in targets])
    np.testing.assert_allclose(single, sol, atol=1e-9, equal_nan=True)
    assert counts.min() >= 1  # every FK sample is reached
    assert np.mean(counts == branches) > 0.97, np.bincount(counts)


def test_ik_off_surface_is_nan():
    robot = random_robot(np.random.default_rng(3), "general")
    target = robot.fk(0.4, 1.1) + 5.0 * np.array([0.0, 0.0, 1.0])
    if abs(robot.workspace_residual(target)) > 0.5:
        assert np.isnan(robot.ik(target)).all()


@pytest.mark.parametrize("cls", CLASSES)
def test_residual_zero_on_surface_and_clearly_nonzero_off_it(cls):
    rng = np.random.default_rng(SEED)
    ratios = []
    for _ in range(50):
        robot = random_robot(rng, cls)
        phi = rng.uniform(0, 2 * np.pi, size=(2, 30))
        on = robot.fk(*phi)
        assert np.abs(robot.workspace_residual(on)).max() < 1e-6
        # step 1 mm along the surface normal (finite differences of FK)
        du = robot.fk(phi[0] + 1e-6, phi[1]) - on
        dv = robot.fk(phi[0], phi[1] + 1e-6) - on
        normal = np.cross(du, dv)
        norm = np.linalg.norm(normal, axis=-1, keepdims=True)
        ok = norm[:, 0] > 1e-9
        off = on[ok] + normal[ok] / norm[ok]
        residual = np.abs(robot.workspace_residual(off))
        ratios.append(residual)
    # first-order distance: about the 1 mm step, except where the surface folds close to itself
    ratios = np.concatenate(ratios)
    assert 0.8 < np.median(ratios) < 1.25, np.median(ratios)
    assert np.mean(ratios > 0.25) > 0.97


@pytest.mark.parametrize("cls", CLASSES)
def test_classes_recognised_on_synthetic_suites(cls):
    rng = np.random.default_rng(SEED)
    assert all(random_robot(rng, cls).topology_class() == cls for _ in range(100))


def test_class_specific_surfaces():
    rng = np.random.default_rng(11)
    phi = rng.uniform(0, 2 * np.pi, size=(2, 100))
    sph = random_robot(rng, "spherical")
    r = np.linalg.norm(sph.fk(*phi) - sph.points[1], axis=-1)
    np.testing.assert_allclose(r, np.linalg.norm(sph.points[5] - sph.points[1]), rtol=1e-12)
    puma = random_robot(rng, "puma")
    centre = puma.axes_geometry().foot_on_base_axis
    np.testing.assert_allclose(
        np.linalg.norm(puma.fk(*phi) - centre, axis=-1), np.linalg.norm(puma.points[5] - centre), rtol=1e-9
    )
    scara = random_robot(rng, "scara")
    np.testing.assert_allclose(scara.fk(*phi)[:, 2], scara.points[5, 2], atol=1e-9)


def test_quartic_vanishes_on_general_workspace():
    rng = np.random.default_rng(5)
    robot = random_robot(rng, "general")
    on = robot.fk(*rng.uniform(0, 2 * np.pi, size=(2, 200)))
    scale = np.abs(robot.gamma(on + 10.0)).max()
    assert np.abs(robot.gamma(on)).max() < 1e-9 * scale


def test_quartic_reduces_to_the_chapter_sphere_for_coincident_p1_p3():
    # chapter, spherical case: s13 = 0, s23 = s12, s34 = s14 gives Gamma ~ R - s35
    from fabkit.kinematics._quartic import quartic_coefficients

    s12, s14, s24, s35, s45 = 100.0**2, 300.0**2, 280.0**2, 450.0**2, 500.0**2
    q = quartic_coefficients(s12, 0.0, s14, s12, s24, s14, s35, s45)
    d12 = 100.0
    pts = np.random.default_rng(0).normal(size=(50, 3))
    pts *= 450.0 / np.linalg.norm(pts, axis=1, keepdims=True)
    big_r, z = (pts**2).sum(1), pts[:, 2]
    rho2 = big_r - z**2
    g = q[0] * big_r**2 + q[1] * d12 * z * big_r + q[2] * rho2 + q[3] * z**2 + q[4] * d12 * z + q[5]
    assert np.abs(g).max() < 1e-6 * np.abs(q).max() * 450.0**4


def test_generated_quartic_code_is_current():
    import importlib.util

    root = Path(__file__).resolve().parents[2]
    spec = importlib.util.spec_from_file_location("derive", root / "scripts" / "derive_workspace_quartic.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    text = (root / "fabkit" / "kinematics" / "_quartic.py").read_text()
    assert module.render(module.derive()) == text


def test_from_distances_round_trip():
    robot = MalleableRobot.from_distances(
        420.0, 470.0, 390.0, 430.0, d12=100.0, d34=100.0, d35=450.0, d45=460.0, phi1=0.5, phi2=1.0
    )
    d = np.sqrt(robot.sq)
    np.testing.assert_allclose(
        [d[1, 3], d[1, 4], d[2, 3], d[2, 4], d[3, 5], d[4, 5]], [420, 470, 390, 430, 450, 460], rtol=1e-12
    )
    np.testing.assert_allclose(robot.joint_angles(), (0.5, 1.0), atol=1e-12)


def test_degenerate_robots_are_refused_clearly():
    p = random_robot(np.random.default_rng(4), "general").points.copy()
    p[3] = p[1] + 0.5 * (p[2] - p[1])  # P3 on the base axis
    with pytest.raises(RobotGeometryError, match="degenerate"):
        MalleableRobot.from_points(p)
    with pytest.raises(RobotGeometryError, match="shape"):
        MalleableRobot.from_points(np.zeros((5, 3)))
    q = np.array([[100, 0, 0], [0, 0, 0], [0, 0, 100], [0, 0, 300], [0, 0, 400], [100, 0, 350.0]])
    with pytest.raises(RobotGeometryError):
        MalleableRobot.from_points(q)


def test_link_shape_limits():
    with pytest.raises(LinkShapeError, match="link.length"):
        robot_points(
            CHAPTER_ROBOT_LINK,
            length=800,
            bend=0.5,
            twist=0,
            base_height=60,
            base_axis_points=100,
            base_offset=100,
            joint_offset=40,
            reach=450,
            distal_axis_points=100,
        )
    with pytest.raises(LinkShapeError, match="link.bend_angle"):
        robot_points(
            CHAPTER_ROBOT_LINK,
            length=600,
            bend=math.radians(179),
            twist=0,
            base_height=60,
            base_axis_points=100,
            base_offset=100,
            joint_offset=40,
            reach=450,
            distal_axis_points=100,
        )


def test_kinematics_imports_only_numpy_stdlib_and_fabkit_errors():
    folder = Path(__file__).resolve().parents[2] / "fabkit" / "kinematics"
    for path in folder.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = (
                [a.name for a in node.names]
                if isinstance(node, ast.Import)
                else [node.module or ""]
                if isinstance(node, ast.ImportFrom)
                else []
            )
            for name in names:
                top = name.split(".")[0]
                assert (
                    top == "numpy"
                    or top in sys.stdlib_module_names
                    or name.startswith("fabkit.kinematics")
                    or name == "fabkit.errors"  # the one error root
                ), f"{path.name} imports {name}"
