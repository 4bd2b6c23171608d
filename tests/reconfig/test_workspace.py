"""The reconfigurable workspace: the chapter's curves, the boundary against its closed-form pieces,
soundness and completeness by sampling, the mesh and the volume, the certificates."""

from __future__ import annotations

import io
import math

import numpy as np
import pytest
import trimesh

from fabkit.exporters import export
from fabkit.kinematics.link import CHAPTER_ROBOT_LINK
from fabkit.reconfig import ReconfigurableWorkspace, WorkspaceError
from fabkit.reconfig.curves import chapter_cycloid, chapter_involute, cycloid, involute
from fabkit.reconfig.scene import region_mesh, region_scene
from tests.reconfig.shapes import integrate, random_shapes, to_3d

R, LMIN, LMAX, A = 110.0, 550.0, 700.0, 5.0


def _arc_then_straight(t: np.ndarray, length: float) -> np.ndarray:
    u, v, _ = integrate(np.stack([R * t, length - R * t], 1), np.stack([np.full_like(t, 1 / R), 0 * t], 1))
    return np.stack([u, v], 1)


def _straight_then_arc(tau: np.ndarray, length: float) -> np.ndarray:
    u, v, _ = integrate(
        np.stack([length - R * tau, R * tau], 1), np.stack([0 * tau, np.full_like(tau, 1 / R)], 1)
    )
    return np.stack([u, v], 1)


def test_chapter_involute_is_the_bend_first_link_of_length_r_a():
    t = np.linspace(0, A, 501)
    assert R * A == LMIN  # the chapter's values: the involute's link is the shortest one
    np.testing.assert_allclose(chapter_involute(t, R, A), _arc_then_straight(t, R * A), atol=1e-9)
    np.testing.assert_allclose(involute(t, R, LMIN), chapter_involute(t, R, A), atol=1e-9)


def test_chapter_cycloid_is_the_straight_first_link():
    t = np.linspace(-A, 0, 501)
    np.testing.assert_allclose(chapter_cycloid(t, R, LMIN), _straight_then_arc(-t, LMIN), atol=1e-9)
    np.testing.assert_allclose(cycloid(t, R, LMAX), _straight_then_arc(-t, LMAX), atol=1e-9)


def _pieces(n: int = 4001) -> dict[str, np.ndarray]:
    """The closed-form pieces of the chapter's joint region (no offset), in (u, v)."""
    t = np.linspace(0, A, n)
    lam = np.linspace(0, 1, n)
    arc_end = np.array([R * (1 - math.cos(A)), R * math.sin(A)])
    m2 = LMAX - R * A
    chord = arc_end + m2 * (
        (1 - lam)[:, None] * np.array([0.0, 1.0]) + lam[:, None] * np.array([math.sin(A), math.cos(A)])
    )
    return {
        "involute L_max": _arc_then_straight(t, LMAX),
        "cycloid L_min": _straight_then_arc(t, LMIN),
        "cycloid L_max": _straight_then_arc(t, LMAX),
        "bend-limit chord": chord,
    }


def _distance_to_polyline(points: np.ndarray, curve: np.ndarray) -> np.ndarray:
    from scipy.spatial import cKDTree

    _, idx = cKDTree(curve).query(points)
    best = np.full(len(points), np.inf)
    for shift in (-1, 0):
        i = np.clip(idx + shift, 0, len(curve) - 2)
        a, b = curve[i], curve[i + 1]
        d = b - a
        s = np.clip(((points - a) * d).sum(1) / np.maximum((d * d).sum(1), 1e-300), 0, 1)
        best = np.minimum(best, np.linalg.norm(points - a - s[:, None] * d, axis=1))
    return best


def test_joint_boundary_lies_on_its_closed_form_pieces(chapter_ws):
    loops = chapter_ws.boundary("joint")
    pts = np.concatenate(loops)
    off_axis = pts[pts[:, 0] > 0]
    # the curves' fine polylines are within (spacing^2 / 8 / radius) of the curves: refine by
    # using a dense sampling (sagitta below 1e-7 mm)
    pieces = _pieces(200001)
    dist = np.min(
        [
            _distance_to_polyline(
                off_axis, np.abs(c) * [1, 1] if False else np.column_stack([np.abs(c[:, 0]), c[:, 1]])
            )
            for c in pieces.values()
        ],
        axis=0,
    )
    assert dist.max() < 1e-6, dist.max()
    # and every piece is used: a stretch of each lies on the boundary
    for name, c in _pieces(2001).items():
        near = _distance_to_polyline(np.column_stack([np.abs(c[:, 0]), c[:, 1]]), pts) < 1e-3
        assert near.sum() > 50, name
    # the axis runs: straight links [L_min, L_max], and the part of the axis the curled links cover
    on_axis = pts[pts[:, 0] == 0, 1]
    assert np.isclose(on_axis.max(), LMAX) and np.any(np.isclose(on_axis, LMIN, atol=1e-6))


def test_boundary_curves_separate_inside_from_outside(chapter_ws):
    """Points on the L_max involute are inside; pushed 1e-3 mm outwards (away from the curvature
    centre, the arc's end A(t)) they are outside (t < 3.5: beyond that the involute crosses the
    axis and its outside is covered by links bent the other way)."""
    t = np.linspace(0.2, 3.5, 200)
    p = involute(t, R, LMAX)
    centre = np.stack([R * (1 - np.cos(t)), R * np.sin(t)], 1)
    out = p + 1e-3 * (p - centre) / np.linalg.norm(p - centre, axis=1)[:, None]
    phi = np.linspace(0, 2 * np.pi, len(t))
    assert chapter_ws.contains(to_3d(p[:, 0], p[:, 1], phi, 0.0), "joint").all()
    assert not chapter_ws.contains(to_3d(out[:, 0], out[:, 1], phi, 0.0), "joint").any()


@pytest.mark.parametrize("which", ["joint", "p5", "p5_free"])
def test_random_link_shapes_never_end_outside(robot_ws, which):
    rng = np.random.default_rng(14)
    n = 100_000
    lengths, kappa = random_shapes(rng, n, R, LMIN, LMAX, A)
    u, v, theta = integrate(lengths, kappa)
    assert (lengths * kappa).sum(1).max() <= A + 1e-9 and kappa.max() <= 1 / R
    c = robot_ws.joint_offset + (robot_ws.reach if which == "p5" else 0.0)
    u, v = u + c * np.sin(theta), v + c * np.cos(theta)
    pts = to_3d(u, v, rng.uniform(0, 2 * np.pi, n), robot_ws.base_height)
    if which == "p5_free":
        d = rng.normal(size=(n, 3))
        pts = pts + robot_ws.reach * d / np.linalg.norm(d, axis=1)[:, None]
    inside = robot_ws.contains(pts, which)
    assert inside.all(), pts[~inside][:5]


def _check_certificate(ws: ReconfigurableWorkspace, shape, point: np.ndarray, which: str) -> None:
    lengths = np.array([[s for s, _ in shape.segments]])
    kappas = np.array([[k for _, k in shape.segments]])
    assert LMIN - 1e-9 <= lengths.sum() <= LMAX + 1e-9
    assert kappas.min() >= 0 and kappas.max() <= 1 / R + 1e-12
    assert (lengths * kappas).sum() <= A + 1e-9
    u, v, theta = integrate(lengths, kappas)
    e = np.array(shape.direction)
    tangent = math.sin(theta[0]) * e + math.cos(theta[0]) * np.array([0, 0, 1.0])
    end = u[0] * e + np.array([0, 0, v[0] + ws.base_height])
    joint = end + ws.joint_offset * tangent
    if which == "joint":
        reached = joint
    elif which == "p5":
        reached = joint + ws.reach * tangent
    else:
        assert abs(np.linalg.norm(point - joint) - ws.reach) < 1e-6
        axis = np.array(shape.joint_axis)
        link = (point - joint) / np.linalg.norm(point - joint)
        assert abs(axis @ tangent) < 1e-7 and abs(axis @ link) < 1e-7
        return
    assert np.linalg.norm(reached - point) < 1e-6, np.linalg.norm(reached - point)


@pytest.mark.parametrize("which", ["joint", "p5", "p5_free"])
def test_every_part_of_the_region_is_reached_by_a_shape(robot_ws, which):
    rng = np.random.default_rng(15)
    e = robot_ws.extent(which)
    pts = rng.uniform([-e, -e, robot_ws.base_height - e], [e, e, robot_ws.base_height + e], (4000, 3))
    inside = robot_ws.contains(pts, which)
    chosen = pts[inside][:150]
    # boundary points too: the hardest ones
    loops = robot_ws.boundary(which)
    b = np.concatenate(loops)
    b = b[rng.choice(len(b), 80, replace=False)]
    az = rng.uniform(0, 2 * np.pi, len(b))
    chosen = np.vstack([chosen, np.stack([b[:, 0] * np.cos(az), b[:, 0] * np.sin(az), b[:, 1]], 1)])
    for p in chosen:
        shape = robot_ws.link_shape(p, None, which)
        assert shape is not None, p
        _check_certificate(robot_ws, shape, p, which)


def test_outside_points_get_no_shape(robot_ws):
    rng = np.random.default_rng(16)
    pts = rng.uniform([-800, -800, -700], [800, 800, 800], (400, 3))
    outside = pts[~robot_ws.contains(pts, "joint")][:60]
    assert all(robot_ws.link_shape(p) is None for p in outside)


def test_link_shape_honours_the_joint_axis(robot_ws):
    rng = np.random.default_rng(17)
    done = 0
    for _ in range(200):
        p = rng.uniform([-600, -600, -300], [600, 600, 800])
        axis = rng.normal(size=3)
        shape = robot_ws.link_shape(p, axis)
        if shape is None:
            continue
        _check_certificate(robot_ws, shape, p, "joint")
        assert abs(shape.end_tangent @ axis) < 1e-9 * np.linalg.norm(axis)
        done += 1
    assert done > 20


@pytest.mark.parametrize("which", ["joint", "p5", "p5_free"])
def test_mesh_is_watertight_and_its_volume_matches(robot_ws, which):
    mesh = robot_ws.mesh(which)
    assert mesh.is_watertight and mesh.is_winding_consistent
    computed = robot_ws.volume_m3(which)
    assert mesh.volume > 0
    assert abs(mesh.volume * 1e-9 - computed) <= 0.005 * computed
    # Monte Carlo with contains(): the exact test and the polylines agree
    rng = np.random.default_rng(18)
    e = robot_ws.extent(which)
    n = 200_000
    rho = e * np.sqrt(rng.uniform(size=n))
    phi = rng.uniform(0, 2 * np.pi, n)
    z = rng.uniform(robot_ws.base_height - e, robot_ws.base_height + e, n)
    frac = robot_ws.contains(np.stack([rho * np.cos(phi), rho * np.sin(phi), z], 1), which).mean()
    mc = frac * math.pi * e**2 * 2 * e * 1e-9
    assert abs(mc - computed) <= 0.012 * computed, (mc, computed)


@pytest.mark.parametrize("file_type", ["stl", "ply", "glb"])
def test_exports_read_back_watertight(robot_ws, file_type):
    region = region_scene if file_type == "glb" else region_mesh
    data = export(region(robot_ws, "p5", segments=48), file_type)
    loaded = trimesh.load(io.BytesIO(data), file_type=file_type, force="mesh")
    loaded.merge_vertices()
    assert loaded.is_watertight
    scale = 1e9 if file_type == "glb" else 1.0  # glTF is in metres
    assert abs(loaded.volume * scale * 1e-9 - robot_ws.volume_m3("p5")) < 0.01 * robot_ws.volume_m3("p5")


def test_the_bend_limit_binds_only_above_r_min_a():
    """With L_max = r a the limit a changes nothing; with a longer link it cuts the region."""
    short = ReconfigurableWorkspace(R, 500.0, 550.0, A)
    loose = ReconfigurableWorkspace(R, 500.0, 550.0, 2 * math.pi)
    assert abs(short.volume_m3() - loose.volume_m3()) < 1e-6
    tight = ReconfigurableWorkspace(R, LMIN, LMAX, 3.0)
    looser = ReconfigurableWorkspace(R, LMIN, LMAX, 4.0)
    assert looser.volume_m3() > tight.volume_m3() * 1.01


def test_from_link_reads_the_link_geometry():
    ws = ReconfigurableWorkspace.from_link(CHAPTER_ROBOT_LINK, base_height=60, joint_offset=40)
    assert (
        ws.r_min == CHAPTER_ROBOT_LINK.min_bend_radius_mm
        and ws.bend_max == CHAPTER_ROBOT_LINK.bend_angle_max_rad
    )
    assert (ws.length_min, ws.length_max) == (550.0, 700.0)


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"r_min": 0.0}, "r_min"),
        ({"length_max": 500.0}, "length_max"),
        ({"bend_max": 7.0}, "bend_max"),
        ({"bend_max": float("nan")}, "bend_max"),
        ({"reach": -1.0}, "reach"),
        ({"joint_offset": -1.0}, "joint_offset"),
    ],
)
def test_bad_limits_name_the_field(kwargs, field):
    args = {"r_min": R, "length_min": LMIN, "length_max": LMAX, "bend_max": A}
    extra = {k: kwargs.pop(k) for k in list(kwargs) if k in ("reach", "joint_offset")}
    args.update(kwargs)
    with pytest.raises(WorkspaceError, match=field):
        ReconfigurableWorkspace(**args, **extra)


def test_reconfig_imports_no_output_side_module():
    """Layering: fabkit.reconfig needs numpy, scipy, trimesh and fabkit.kinematics only."""
    import subprocess
    import sys

    code = (
        "import sys, fabkit.reconfig, fabkit.reconfig.scene; "
        "bad = [m for m in sys.modules if m.startswith(('fabkit.bundle', 'fabkit.cli', 'fabkit.generators', "
        "'fabkit.exporters', 'cadquery', 'reportlab', 'matplotlib'))]; print(bad); sys.exit(bool(bad))"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert run.returncode == 0, run.stdout + run.stderr


def test_other_limits_stay_sound_watertight_and_complete():
    """A short, tightly bending link that can curl past a full half-turn (a = 6 rad > pi)."""
    ws = ReconfigurableWorkspace(50.0, 300.0, 400.0, 6.0, reach=200.0)
    rng = np.random.default_rng(19)
    lengths, kappa = random_shapes(rng, 20_000, 50.0, 300.0, 400.0, 6.0)
    u, v, theta = integrate(lengths, kappa)
    c = ws.reach
    pts = to_3d(u + c * np.sin(theta), v + c * np.cos(theta), rng.uniform(0, 2 * np.pi, len(u)), 0.0)
    assert ws.contains(pts, "p5").all()
    mesh = ws.mesh("p5")
    assert mesh.is_watertight and abs(mesh.volume * 1e-9 / ws.volume_m3("p5") - 1) < 0.005
    q = rng.uniform(-600, 600, (600, 3))
    for p in q[ws.contains(q, "p5")][:40]:
        shape = ws.link_shape(p, None, "p5")
        assert shape is not None
        reached = shape.end_point + (shape.joint_offset + ws.reach) * shape.end_tangent
        assert np.linalg.norm(reached - p) < 1e-6
