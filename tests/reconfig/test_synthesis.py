"""Topology synthesis: rebuilt from distances and chirality, the dihedral convention, IK at every
sample (folds included), the link's certificate, the ranking and the workspace measures."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fabkit.api import load_robot as robot_from_file
from fabkit.kinematics.distance import dihedral_angle
from fabkit.kinematics.robot import MalleableRobot
from fabkit.reconfig.synthesis import (
    SynthesisError,
    dihedral_frame,
    distal_link_pose,
    rebuild,
    synthesize_topologies,
)
from tests.reconfig.shapes import integrate


@pytest.fixture(scope="module")
def robot() -> MalleableRobot:
    return robot_from_file(None)[0]


def _targets(robot: MalleableRobot, n: int, seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """Targets the robot itself reaches at random joint angles, P6 towards its distal joint, plus
    random P6 directions."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        pts = robot.fk_points(*rng.uniform(0, 2 * np.pi, 2))
        d = rng.normal(size=3) if rng.uniform() < 0.5 else 0.5 * (pts[3] + pts[4]) - pts[5]
        out.append((pts[5], pts[5] + 120.0 * d / np.linalg.norm(d)))
    return out


def _distal_direction(points: np.ndarray) -> np.ndarray:
    e = (points[4] - points[3]) / np.linalg.norm(points[4] - points[3])
    foot = points[3] + ((points[5] - points[3]) @ e) * e
    return (foot - points[5]) / np.linalg.norm(foot - points[5])


def test_every_candidate_rebuilt_from_its_distances_reaches_the_target(robot):
    count = 0
    for p5, p6 in _targets(robot, 12, 1):
        u = (p6 - p5) / np.linalg.norm(p6 - p5)
        for cand in synthesize_topologies(robot, p5, p6, n_dihedral=72, grid=12):
            again = rebuild(cand, robot)
            assert np.linalg.norm(again.points[5] - p5) < 1e-6
            assert _distal_direction(again.points) @ u > 1 - 1e-12
            # the chirality matters: the mirror image does not reach P5 (unless it is planar)
            other = MalleableRobot.from_distances(
                cand.d13,
                cand.d14,
                cand.d23,
                cand.d24,
                d12=100.0,
                d34=100.0,
                d35=math.sqrt(robot.sq[3, 5]),
                d45=math.sqrt(robot.sq[4, 5]),
                d01=100.0,
                phi1=cand.phi1,
                phi2=cand.phi2,
                mirror=not cand.mirror,
            )
            assert np.linalg.norm(other.points[4] - again.points[4]) > 1e-3
            count += 1
    assert count > 500


def test_dihedral_convention_zero_and_right_hand_turn(robot):
    p5 = np.array([-500.0, 200.0, 600.0])
    p6 = p5 + np.array([60.0, -20.0, -90.0])
    cands = {c.index: c for c in synthesize_topologies(robot, p5, p6, n_dihedral=4, grid=8)}
    u = (p6 - p5) / np.linalg.norm(p6 - p5)
    a0 = cands[0].points[4] - cands[0].points[3]
    # psi = 0: the distal axis points up as far as it can, in the plane of u and +z
    assert a0[2] > 0 and abs(np.cross(u, [0, 0, 1.0]) @ a0) < 1e-9
    up = np.array([0, 0, 1.0]) - u[2] * u
    assert np.isclose(a0 @ up / np.linalg.norm(a0) / np.linalg.norm(up), 1.0)
    # psi = 90 deg: turned by the right-hand rule about P5 -> P6
    a1 = cands[1].points[4] - cands[1].points[3]
    assert np.allclose(a1 / np.linalg.norm(a1), np.cross(u, a0 / np.linalg.norm(a0)), atol=1e-12)
    # in the kinematics' dihedral-angle terms: psi = phi_{5, P5 - z, 6, P5 + a2}
    for k, cand in cands.items():
        a2 = (cand.points[4] - cand.points[3]) / 100.0
        psi = float(dihedral_angle(p5, p5 - [0, 0, 1.0], p6, p5 + a2))
        assert abs(math.remainder(psi - k * math.pi / 2, 2 * math.pi)) < 1e-9


def test_trilateration_places_p3_p4_on_the_rigid_distal_link(robot):
    p5, p6 = _targets(robot, 1, 2)[0]
    u, e1, e2 = dihedral_frame(p5, p6)
    for cand in synthesize_topologies(robot, p5, p6, n_dihedral=72, grid=8):
        a2 = math.cos(cand.dihedral) * e1 + math.sin(cand.dihedral) * e2
        foot = p5 + 450.0 * u
        assert np.allclose(cand.points[3], foot - 50.0 * a2, atol=1e-9)
        assert np.allclose(cand.points[4], foot + 50.0 * a2, atol=1e-9)


def test_ik_returns_the_candidate_angles_at_every_dihedral_sample_folds_included(robot):
    """Regression (issue 14, item 5): at dihedral samples 0 and 180 deg the two elbow branches of
    the distances a synthesis returns merge; the acos lost half the digits and IK returned nothing."""
    missed = []
    for p5, p6 in _targets(robot, 30, 3):
        for cand in synthesize_topologies(robot, p5, p6, n_dihedral=72, grid=8):
            rebuilt = rebuild(cand, robot)
            for sol in (rebuilt.ik(p5), rebuilt.ik(p5[None])[0]):  # scalar and batched paths
                dev = np.abs(np.angle(np.exp(1j * (sol - [cand.phi1, cand.phi2])))).max(axis=1)
                if not np.nanmin(np.where(np.isfinite(dev), dev, 9.0)) < 1e-6:
                    missed.append((cand.index, sol))
    assert not missed, missed[:4]


def test_valid_candidates_carry_a_link_shape_certificate(robot, robot_ws):
    p5, p6 = _targets(robot, 1, 4)[0]
    cands = synthesize_topologies(robot, p5, p6, workspace=robot_ws, keep_invalid=True, grid=8)
    assert any(c.valid for c in cands)
    for c in cands:
        if not c.valid:
            assert c.link_shape is None
            continue
        shape = c.link_shape
        lengths = np.array([[s for s, _ in shape.segments]])
        kappas = np.array([[k for _, k in shape.segments]])
        assert 550 - 1e-9 <= lengths.sum() <= 700 + 1e-9 and kappas.max() <= 1 / 110 + 1e-12
        assert (lengths * kappas).sum() <= 5 + 1e-9
        u, v, theta = integrate(lengths, kappas)
        e = np.array(shape.direction)
        t = math.sin(theta[0]) * e + math.cos(theta[0]) * np.array([0, 0, 1.0])
        joint = u[0] * e + np.array([0, 0, v[0] + 60.0]) + 40.0 * t
        foot = 0.5 * (c.points[3] + c.points[4])
        assert np.linalg.norm(joint - foot) < 1e-6
        assert abs(t @ (c.points[4] - c.points[3])) < 1e-6  # the distal axis is perpendicular to the end


@pytest.mark.cad  # the workspace measures mesh with trimesh
def test_ranking_score_and_workspace_measures(robot):
    p5, p6 = _targets(robot, 1, 5)[0]
    cands = synthesize_topologies(robot, p5, p6, n_dihedral=24, grid=32)
    scores = [c.score for c in cands]
    assert scores == sorted(scores, reverse=True) and all(0 <= s <= 1 for s in scores)
    for c in cands[:3]:
        # independent: the Jacobian's singular values from finite differences of the rebuilt robot
        r = c.robot()
        h = 1e-6
        jac = np.stack(
            [
                (r.fk(c.phi1 + h, c.phi2) - r.fk(c.phi1 - h, c.phi2)) / (2 * h),
                (r.fk(c.phi1, c.phi2 + h) - r.fk(c.phi1, c.phi2 - h)) / (2 * h),
            ],
            1,
        )
        s = np.linalg.svd(jac, compute_uv=False)
        assert abs(c.score - s[1] / s[0]) < 1e-6
        mesh = c.workspace
        assert abs(mesh.area * 1e-6 - c.workspace_area_m2) < 1e-9 * max(1.0, mesh.area)
        assert abs(abs(mesh.volume) * 1e-9 - c.workspace_volume_m3) < 1e-12 + 1e-9 * abs(mesh.volume) * 1e-9
        assert np.allclose(mesh.vertices, r.workspace_grid(32, 32)[0])


def test_distal_pose_is_the_chapters_transform(robot):
    p = robot.points
    m = distal_link_pose(p)
    assert np.allclose(m[:3, 3], p[3])
    assert np.allclose(m[:3, 2], (p[4] - p[3]) / np.linalg.norm(p[4] - p[3]))
    local_p5 = np.linalg.inv(m) @ np.append(p[5], 1.0)
    assert abs(local_p5[1]) < 1e-9 and local_p5[0] > 0  # the roll: P5 in the link frame's x-z plane
    assert np.allclose(m[:3, :3].T @ m[:3, :3], np.eye(3)) and np.isclose(np.linalg.det(m[:3, :3]), 1.0)


def test_unreachable_target_has_no_valid_candidate(robot, robot_ws):
    p5 = np.array([2500.0, 0.0, 100.0])
    assert synthesize_topologies(robot, p5, p5 + [-100.0, 0, 0], workspace=robot_ws) == []


@pytest.mark.parametrize("p6, n, field", [([0, 0, 0], 72, "p6"), ([1, 1, 1], 0, "n_dihedral")])
def test_bad_synthesis_input_names_the_field(robot, p6, n, field):
    with pytest.raises(SynthesisError, match=field):
        synthesize_topologies(robot, np.zeros(3), np.array(p6, dtype=float), n_dihedral=n)


def test_vertical_distal_link_uses_x_as_the_reference(robot):
    """Distal link along the base axis: psi = 0 is the axis direction along +x."""
    p5 = np.array([200.0, 100.0, 1000.0])
    cands = {c.index: c for c in synthesize_topologies(robot, p5, p5 - [0, 0, 100.0], n_dihedral=4, grid=8)}
    a0 = cands[0].points[4] - cands[0].points[3]
    assert np.allclose(a0 / np.linalg.norm(a0), [1.0, 0.0, 0.0], atol=1e-12)
    for c in cands.values():
        assert np.linalg.norm(rebuild(c, robot).points[5] - p5) < 1e-6
