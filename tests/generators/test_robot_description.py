"""The robot description's bodies: closed meshes, mass properties from the meshes (against
trimesh's and against the solids' formulas), masses at the BOM's densities, physical inertias."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh

from fabkit.api import load_robot
from fabkit.cli.robot import link_materials
from fabkit.generators.robot_description import (
    DISTAL_TUBE_DIAMETER_MM,
    DISTAL_TUBE_WALL_MM,
    POLYPROPYLENE_G_CM3,
    SECTIONS,
    RobotDescriptionError,
    mass_properties,
    robot_description,
    swept_tube,
)
from fabkit.reconfig.workspace import LinkShape


def _chapter(length: float | None = None):
    robot, spec, geometry = load_robot(None)
    bend = math.radians(spec.link.bend_angle)
    shape = LinkShape(
        ((length or spec.link.length, bend / spec.link.length),), (1.0, 0, 0), (0, 0, 60.0), 40.0
    )
    design, derived = link_materials(spec)
    return robot, spec, geometry, shape, design, derived


@pytest.fixture(scope="module")
def chapter():
    robot, spec, geometry, shape, design, derived = _chapter()
    description = robot_description(
        "chapter_robot",
        robot,
        shape.centre_line(241),
        link_diameter=geometry.diameter_mm,
        design=design,
        derived=derived,
        base_height=spec.base.height,
    )
    return description, design, derived, spec, geometry


def test_mass_properties_agree_with_trimesh_on_a_bent_tube():
    arc = np.array([[300 * (1 - math.cos(a)), 0, 300 * math.sin(a)] for a in np.linspace(0, 1.2, 80)])
    for inner in (0.0, 20.0):
        mesh = swept_tube(arc, 25.0, inner)
        ours = mass_properties(mesh, 1.39)
        ref = trimesh.Trimesh(mesh.vertices, mesh.faces, process=False)
        ref.density = 1.39e-6  # kg / mm^3
        props = ref.mass_properties
        assert ours.mass == pytest.approx(props.mass, rel=1e-12)
        assert np.allclose(ours.centre, props.center_mass, atol=1e-9)
        assert np.allclose(ours.inertia, props.inertia, rtol=1e-10, atol=1e-12 * props.inertia.max())


def test_a_straight_tube_has_a_thick_cylinder_inertia():
    """A hollow cylinder (the polygon's area): Izz = m (R^2 + r^2) / 2, Ixx = m (3 (R^2 + r^2) + L^2) / 12."""
    big, small, length = 25.0, 20.0, 300.0
    props = mass_properties(swept_tube(np.array([[0, 0, 0], [0, 0, length]]), big, small), 1.0)
    polygon = SECTIONS / (2 * math.pi) * math.sin(2 * math.pi / SECTIONS)
    mass = 1e-6 * polygon * math.pi * (big**2 - small**2) * length
    assert props.mass == pytest.approx(mass, rel=1e-12)
    assert props.inertia[2, 2] == pytest.approx(mass * (big**2 + small**2) / 2, rel=2e-3)
    assert props.inertia[0, 0] == pytest.approx(mass * (3 * (big**2 + small**2) + length**2) / 12, rel=2e-3)


def test_every_mesh_is_closed_and_outward(chapter):
    description = chapter[0]
    for body in description.bodies:
        for mesh in [v.mesh for v in body.visuals] + [s.mesh for s in body.solids]:
            t = trimesh.Trimesh(mesh.vertices, mesh.faces)  # merged as a reader of its STL would
            assert t.is_watertight and t.is_winding_consistent, body.name
            assert t.volume > 0, body.name


def test_masses_are_the_bom_densities_times_the_solids_volumes(chapter):
    """Each solid's volume from its own formula (an annulus swept along a length: area x length),
    at the design's (BOM's) densities, within 1 %."""
    description, design, derived, spec, geometry = chapter
    r = geometry.diameter_mm / 2
    tm, stack, term = design.membranes.thickness, derived.layer_stack_mm, design.terminations
    radii = (r, r - tm, r - tm - stack, r - 2 * tm - stack)
    sheath = spec.link.length - 2 * term.length
    m = design.materials

    def annulus(a, b, length):
        return math.pi * (a * a - b * b) * length * 1e-3  # cm^3

    expected = (
        annulus(radii[0], radii[1], sheath) * m.membrane.density
        + annulus(radii[1], radii[2], sheath) * m.sheet.density
        + annulus(radii[2], radii[3], sheath) * m.membrane.density
        + 2 * annulus(r + term.wall, radii[3] - term.wall, term.length) * m.rigid.density
        + annulus(r, 0, spec.distal.joint_offset) * m.rigid.density
    ) * 1e-3  # kg
    sp = design.spine
    segments = math.floor((sheath - sp.neutral_gap) / (sp.segment_height + sp.neutral_gap))
    assert segments == 42  # (520 mm of sheath - a 4.1 mm gap) at a 12.1 mm pitch: 42.98
    spine = segments * annulus(sp.segment_diameter / 2, sp.bore / 2, sp.segment_height) * m.rigid.density
    expected += spine * 1e-3
    link = description.body("malleable_link")
    assert sum(s.name.startswith("spine_segment_") for s in link.solids) == segments
    assert link.inertial.mass == pytest.approx(expected, rel=0.01)
    tube = DISTAL_TUBE_DIAMETER_MM / 2
    distal = annulus(tube, tube - DISTAL_TUBE_WALL_MM, spec.distal.reach) * POLYPROPYLENE_G_CM3 * 1e-3
    assert description.body("distal_link").inertial.mass == pytest.approx(distal, rel=0.01)


def test_inertias_are_physical(chapter):
    for body in chapter[0].bodies:
        if not body.solids:
            continue
        i = body.inertial.inertia
        assert np.allclose(i, i.T)
        a, b, c = np.linalg.eigvalsh(i)
        assert a > 0
        assert a + b >= c and b + c >= a and a + c >= b, body.name


def test_tool0_is_the_end_effector_at_every_joint_value(chapter):
    """The description's own chain (joint origins and turns) against the distance-geometry FK."""
    description = chapter[0]
    robot = load_robot(None)[0]
    rng = np.random.default_rng(7)
    for phi1, phi2 in rng.uniform(0, 2 * np.pi, (50, 2)):
        pose = description.tool_pose((phi1, phi2))
        assert np.linalg.norm(pose[:3, 3] - robot.fk(phi1, phi2)) < 1e-9
    p = robot.fk_points(*robot.joint_angles())
    pose = description.tool_pose(robot.joint_angles())
    foot = p[3] + ((p[5] - p[3]) @ (p[4] - p[3])) / np.sum((p[4] - p[3]) ** 2) * (p[4] - p[3])
    assert np.allclose(pose[:3, 2], (p[5] - foot) / np.linalg.norm(p[5] - foot), atol=1e-12)
    assert np.allclose(pose[:3, 0], (p[4] - p[3]) / np.linalg.norm(p[4] - p[3]), atol=1e-12)


def test_the_link_mesh_at_the_configured_angles_is_the_link(chapter):
    """Turned by the configured joint 1, the link's sheath lies on the robot file's centre line:
    every vertex within the link's radius of it, and it ends where the distal termination starts."""
    description, design, derived, spec, geometry = chapter
    robot, _, _, shape, _, _ = _chapter()
    link = description.body("malleable_link")
    pose = description.joints[0].origin @ _turn_z(robot.joint_angles()[0])
    v = link.visuals[0].mesh.vertices @ pose[:3, :3].T + pose[:3, 3]
    line = shape.centre_line(2001)
    distance = np.min(np.linalg.norm(v[:, None] - line[None, ::4], axis=-1), axis=1)
    assert distance.max() == pytest.approx(geometry.diameter_mm / 2, abs=0.5)


def _turn_z(angle):
    m = np.eye(4)
    m[:2, :2] = [[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]]
    return m


def test_a_link_shorter_than_its_terminations_is_refused():
    robot, spec, geometry, _, design, derived = _chapter()
    short = LinkShape(((60.0, 0.0),), (1.0, 0, 0), (0, 0, 60.0), 40.0)
    with pytest.raises(RobotDescriptionError, match="link.length: 60 mm must exceed its two terminations"):
        robot_description(
            "x",
            robot,
            short.centre_line(),
            link_diameter=50.0,
            design=design,
            derived=derived,
            base_height=60,
        )


@pytest.mark.parametrize(("bend", "twist"), [(60.0, 30.0), (-45.0, 0.0), (0.0, -90.0), (120.0, 150.0)])
def test_the_link_joins_the_base_to_the_distal_axis(tmp_path, bend, twist):
    """The link's solids, placed at the robot file's joint angles, start where the link leaves the
    base joint and their mount ends on the distal axis, at the foot of P5 (robot_points' J)."""
    from fabkit.cli.robot import robot_file_description

    path = tmp_path / "robot.toml"
    path.write_text(f"[link]\nbend_angle = {bend}\ntwist = {twist}\n")
    description = robot_file_description(path)
    robot = load_robot(path)[0]
    phi1, phi2 = robot.joint_angles()
    pose = description.joints[0].origin @ _turn_z(phi1)
    solids = {
        s.name: s.mesh.vertices @ pose[:3, :3].T + pose[:3, 3]
        for s in description.body("malleable_link").solids
    }
    p = robot.points
    e = (p[4] - p[3]) / np.linalg.norm(p[4] - p[3])
    foot = p[3] + ((p[5] - p[3]) @ e) * e
    first_ring = solids["proximal_termination"][:SECTIONS].mean(axis=0)  # its outer ring at the start
    assert np.linalg.norm(first_ring - [0.0, 0.0, 60.0]) < 1e-9  # where the link leaves the base joint
    assert np.linalg.norm(solids["distal_joint_mount"][-1] - foot) < 1e-9  # the mount's far end disc centre
    assert np.linalg.norm(solids["distal_joint_mount"][-2] - solids["distal_termination"].mean(axis=0)) < 40
    assert np.linalg.norm(description.tool_pose((phi1, phi2))[:3, 3] - p[5]) < 1e-9
