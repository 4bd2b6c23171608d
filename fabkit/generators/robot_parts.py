"""The malleable robot's printed parts and its assembly as cadquery solids (mm), from a robot file
and its link design: the two joint housings (servo pocket, bearing seat), joint 1's output flange on
the link termination's own bolt circle, joint 2's mounting plate for the distal termination, the
distal link's two ends, the base plate and joint 2's cover.

Pure geometry, nothing written. The numbers are :mod:`fabkit.derived.robot`'s; the frames are its
joint frame (z the joint's axis). :func:`robot_assembly` places every solid (the bought servo,
bearing and tube as plain bodies of the makers' sizes, and the link's two terminations) where the
robot file puts it, in fabkit's base frame (P1 the origin, z the base axis).
"""

from __future__ import annotations

import math
from typing import Any

import cadquery as cq
import numpy as np

from fabkit.derived.fasteners import ISO_4762_HEAD, M3_INSERT
from fabkit.derived.robot import HOUSING_BOLT, RobotDerived, derive_robot, robot_link_design
from fabkit.generators.parts import Part, bolt_angles, printed_part
from fabkit.params.robot import RobotFile


def _cyl(r: float, z0: float, z1: float, x: float = 0.0, y: float = 0.0) -> cq.Shape:
    return cq.Solid.makeCylinder(r, z1 - z0, cq.Vector(x, y, z0))


def _box(x0: float, x1: float, y0: float, y1: float, z0: float, z1: float) -> cq.Shape:
    return cq.Solid.makeBox(x1 - x0, y1 - y0, z1 - z0, cq.Vector(x0, y0, z0))


def _xcyl(r: float, x0: float, x1: float, z: float) -> cq.Shape:
    """A cylinder along x at (y 0, z)."""
    return cq.Solid.makeCylinder(r, x1 - x0, cq.Vector(x0, 0, z), cq.Vector(1, 0, 0))


def _outline(rd: RobotDerived, z0: float, z1: float) -> cq.Shape:
    """The housing's outline (box, round boss about the axis, the inserts' corner bosses)."""
    body = _box(rd.box_x[0], rd.box_x[1], -rd.box_half_width, rd.box_half_width, z0, z1)
    body = body.fuse(_cyl(rd.boss_radius, z0, z1))
    for x, y in rd.housing_bolt_points:
        body = body.fuse(_cyl(rd.insert_boss_radius, z0, z1, x, y))
    return body.clean()


def _pocket(spec: RobotFile, rd: RobotDerived, z0: float, z1: float) -> cq.Shape:
    x0 = -spec.parts.servo_shaft_offset
    return _box(
        x0 - rd.pocket_length / 2,
        x0 + rd.pocket_length / 2,
        -rd.pocket_width / 2,
        rd.pocket_width / 2,
        z0,
        z1,
    )


def housing(spec: RobotFile, rd: RobotDerived, bottom: float, mount: bool) -> cq.Shape:
    """A joint housing from ``bottom`` (joint frame z) to its top: the servo pocket open below,
    the top wall with the horn's hole and the bearing seat, heat-set insert holes from below at
    the corners for the closing bolts; with ``mount`` (joint 2) the plate the link's distal
    termination bolts to, ``distal.joint_offset`` from the axis along +x."""
    pa = spec.parts
    body = _outline(rd, bottom, rd.housing_top)
    if mount:
        design = robot_link_design(spec)
        zc, h = rd.axis_height, rd.mount_half
        back, face = rd.mount_plate
        body = body.fuse(_box(back, face, -h, h, min(bottom, zc - h), zc + h))
        body = body.fuse(
            _box(rd.box_x[1] - 1.0, back + 0.1, -rd.box_half_width, rd.box_half_width, bottom, rd.housing_top)
        )
        for py, pz in _mount_points(design, rd):
            body = body.fuse(
                cq.Solid.makeCylinder(
                    rd.insert_boss_radius,
                    rd.bolt_boss_height + 0.1,
                    cq.Vector(back + 0.1, py, pz),
                    cq.Vector(-1, 0, 0),
                )
            )
        for py, pz in _mount_points(design, rd):
            body = body.cut(_bolt_hole(design, rd, cq.Vector(face, py, pz), cq.Vector(-1, 0, 0)))
    body = body.cut(_pocket(spec, rd, bottom - 1.0, pa.servo_depth))
    body = body.cut(_cyl(rd.horn_hole / 2, pa.servo_depth - 1.0, rd.housing_top + 1.0))
    body = body.cut(_cyl(rd.seat_diameter / 2, rd.seat_bottom, rd.housing_top + 1.0))
    for x, y in rd.housing_bolt_points:
        body = body.cut(_cyl(M3_INSERT[0] / 2, bottom - 1.0, bottom + M3_INSERT[1] + 0.5, x, y))
    return body.clean()


def _mount_points(design: Any, rd: RobotDerived) -> list[tuple[float, float]]:
    """(y, z) of the distal termination's bolts on joint 2's mounting plate: the termination's
    frame (z along its axis, away from the face) is the joint's +x, its x the joint's +z."""
    r = design.terminations.bolt_circle_diameter / 2
    return [(-r * math.sin(a), rd.axis_height + r * math.cos(a)) for a in bolt_angles(design)]


def _bolt_hole(design: Any, rd: RobotDerived, at: cq.Vector, inward: cq.Vector) -> cq.Shape:
    """The hole a termination bolt goes into from the mounting face at ``at``, along ``inward``:
    a heat-set insert's bore and the bolt tip's hole behind it ("through" mounting), or a
    clearance hole through the plate and its boss (bolts from the joint side)."""
    t = design.terminations
    if t.mounting == "through":
        ins = cq.Solid.makeCylinder(t.insert_diameter / 2, t.insert_length + 0.5, at, inward)
        return ins.fuse(cq.Solid.makeCylinder(t.bolt_diameter / 2, rd.bolt_hole_depth, at, inward))
    return cq.Solid.makeCylinder(
        t.bolt_diameter / 2, rd.flange_thickness + rd.bolt_boss_height + 1.0, at - inward * 0.5, inward
    )


def _horn_screws(spec: RobotFile, rd: RobotDerived, top: float) -> cq.Shape:
    """The horn screws' holes from the spigot's face up, and their counterbores from the head's
    seat up to ``top``: every other of the horn's holes, at 45 deg + k 90 deg."""
    pa = spec.parts
    seat = rd.spigot_bottom + rd.horn_screw_length - rd.horn_screw_engagement
    cut = None
    for k in range(pa.horn_screws):
        a = math.pi / 4 + 2 * math.pi * k / pa.horn_screws
        x, y = pa.horn_screw_circle / 2 * math.cos(a), pa.horn_screw_circle / 2 * math.sin(a)
        hole = _cyl(rd.horn_screw_clearance / 2, rd.spigot_bottom - 1.0, seat + 0.01, x, y)
        hole = hole.fuse(_cyl(rd.horn_screw_head / 2 + rd.fit, seat, top, x, y))
        cut = hole if cut is None else cut.fuse(hole)
    assert cut is not None
    return cut


def _spigot_disc(spec: RobotFile, rd: RobotDerived, radius: float) -> cq.Shape:
    body = _cyl(radius, rd.bearing_top, rd.mounting_face)
    return body.fuse(_cyl(rd.spigot_diameter / 2, rd.spigot_bottom, rd.bearing_top + 0.1))


def output_flange(spec: RobotFile, rd: RobotDerived) -> cq.Shape:
    """Joint 1's output flange: a disc as wide as the link termination's flange on the bearing,
    the spigot down the bearing's bore onto the horn, the horn screws' counterbored holes, and the
    termination's bolt circle with the bosses underneath that hold the bolts' inserts and tips."""
    design = robot_link_design(spec)
    body = _spigot_disc(spec, rd, rd.flange_radius)
    r = design.terminations.bolt_circle_diameter / 2
    points = [(r * math.cos(a), r * math.sin(a)) for a in bolt_angles(design)]
    for x, y in points:
        body = body.fuse(
            _cyl(rd.insert_boss_radius, rd.bearing_top - rd.bolt_boss_height, rd.bearing_top + 0.1, x, y)
        )
    body = body.cut(_horn_screws(spec, rd, rd.mounting_face + 1.0))
    for x, y in points:
        body = body.cut(_bolt_hole(design, rd, cq.Vector(x, y, rd.mounting_face), cq.Vector(0, 0, -1)))
    return body.clean()


def distal_end(spec: RobotFile, rd: RobotDerived) -> cq.Shape:
    """The distal link's proximal end, joint 2's output: the disc on the bearing with the spigot
    onto the horn, and on it the tube's socket along -x with its centre line through the axis at
    the joint centre; the horn screws go in through access holes in the socket's top."""
    pa = spec.parts
    body = _spigot_disc(spec, rd, pa.bearing_outer / 2)
    x0, x1 = rd.tube_end_x - pa.socket_depth, rd.tube_end_x + pa.wall
    body = body.fuse(_xcyl(rd.socket_radius, x0, x1, rd.axis_height))
    body = body.fuse(
        _box(x0, x1, -rd.socket_radius, rd.socket_radius, rd.mounting_face - 0.1, rd.axis_height)
    )
    body = body.cut(_xcyl(rd.socket_bore / 2, x0 - 1.0, rd.tube_end_x, rd.axis_height))
    body = body.cut(_horn_screws(spec, rd, rd.axis_height + rd.socket_radius + 1.0))
    return body.clean()


def tip(spec: RobotFile, rd: RobotDerived) -> cq.Shape:
    """The distal link's tip end: a cap on the tube, its outer face (z = 0) the end effector."""
    pa = spec.parts
    body = _cyl(rd.socket_radius, 0.0, pa.tip_thickness + pa.socket_depth)
    return body.cut(
        _cyl(rd.socket_bore / 2, pa.tip_thickness, pa.tip_thickness + pa.socket_depth + 1.0)
    ).clean()


def _closing(spec: RobotFile, rd: RobotDerived, z0: float, z1: float) -> cq.Shape:
    """Holes for the closing bolts through a plate (z0 .. z1) with the heads' counterbores below."""
    head = ISO_4762_HEAD[HOUSING_BOLT][0] / 2 + rd.fit
    cut = None
    for x, y in rd.housing_bolt_points:
        hole = _cyl(1.7, z0 - 1.0, z1 + 1.0, x, y).fuse(_cyl(head, z0 - 1.0, z0 + rd.counterbore_depth, x, y))
        cut = hole if cut is None else cut.fuse(hole)
    assert cut is not None
    return cut


def base_plate(spec: RobotFile, rd: RobotDerived) -> cq.Shape:
    """The base plate, in the joint frame of joint 1 shifted so that its lower face (the table
    top) is z = 0: the servo's pocket down to the floor (through when there is none), the closing
    bolts' holes and the table screws' holes."""
    pa = spec.parts
    t = pa.base_plate_thickness
    body = _box(rd.plate_x[0], rd.plate_x[1], -rd.plate_half_width, rd.plate_half_width, 0.0, t)
    floor = max(rd.base_floor, 0.0)
    body = body.cut(_pocket(spec, rd, floor if floor > 0 else -1.0, t + 1.0))
    body = body.cut(_closing(spec, rd, 0.0, t))
    for x, y in rd.table_holes:
        body = body.cut(_cyl(rd.table_hole / 2, -1.0, t + 1.0, x, y))
    return body.clean()


def cover(spec: RobotFile, rd: RobotDerived) -> cq.Shape:
    """Joint 2's cover under its housing (z -thickness .. 0): the servo stands on it."""
    t = rd.cover_thickness
    return _outline(rd, -t, 0.0).cut(_closing(spec, rd, -t, 0.0)).clean()


def servo_body(spec: RobotFile) -> cq.Shape:
    """The servo as the maker draws its outline: the body and the horn on its output face."""
    pa = spec.parts
    x0 = -pa.servo_shaft_offset
    body = _box(
        x0 - pa.servo_length / 2,
        x0 + pa.servo_length / 2,
        -pa.servo_width / 2,
        pa.servo_width / 2,
        0,
        pa.servo_depth,
    )
    return body.fuse(_cyl(pa.horn_diameter / 2, pa.servo_depth, pa.servo_depth + pa.horn_thickness)).clean()


def bearing_body(spec: RobotFile, rd: RobotDerived) -> cq.Shape:
    """The thrust bearing as its catalogue sizes: a ring d x D x H on the seat's floor."""
    pa = spec.parts
    top = rd.seat_bottom + pa.bearing_height
    return _cyl(pa.bearing_outer / 2, rd.seat_bottom, top).cut(
        _cyl(pa.bearing_bore / 2, rd.seat_bottom - 1, top + 1)
    )


def robot_parts(spec: RobotFile) -> list[Part]:
    """Every printed part of the robot with the number to print, each in its print orientation:
    :func:`~fabkit.generators.parts.printed_part` (as the link's parts: the face that rests on the
    bed and needs the least support), with the transform from the frame it was modelled in
    (``Part.placement``, which :func:`robot_assembly` undoes)."""
    rd = derive_robot(spec)
    base_bottom = spec.parts.base_plate_thickness - rd.base_floor
    modelled = [
        ("base-plate", "base plate, screwed to the table", base_plate(spec, rd)),
        ("base-housing", "joint 1 housing (servo and bearing)", housing(spec, rd, base_bottom, False)),
        (
            "base-flange",
            "joint 1 output flange, the link's proximal termination bolts on",
            output_flange(spec, rd),
        ),
        (
            "distal-housing",
            "joint 2 housing, bolted to the link's distal termination",
            housing(spec, rd, 0.0, True),
        ),
        ("distal-cover", "joint 2 cover under its servo", cover(spec, rd)),
        ("distal-end", "distal link end on joint 2's output (tube socket)", distal_end(spec, rd)),
        ("distal-tip", "distal link tip end (the end effector)", tip(spec, rd)),
    ]
    return [printed_part(name, role, "rigid", solid) for name, role, solid in modelled]


def _moved(m: np.ndarray, shape: Any) -> Any:
    """``shape`` moved by the (4, 4) rigid transform ``m``."""
    from OCP.gp import gp_Trsf

    trsf = gp_Trsf()
    trsf.SetValues(*(float(m[i, j]) for i in range(3) for j in range(4)))
    return shape.moved(cq.Location(trsf))


def joint2_frame(spec: RobotFile, rd: RobotDerived, points: np.ndarray) -> np.ndarray:
    """(4, 4): joint 2's frame in the base frame: z the distal axis P3 -> P4, x = -t (from the
    joint centre J away from P5), its origin on the axis ``axis_height`` below J."""
    j = (points[3] + points[4]) / 2
    z = (points[4] - points[3]) / np.linalg.norm(points[4] - points[3])
    x = -(points[5] - j) / np.linalg.norm(points[5] - j)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = x, np.cross(z, x), z, j - rd.axis_height * z
    return m


def robot_assembly(
    spec: RobotFile, parts: list[Part], terminations: list[Part], points: np.ndarray
) -> list[Part]:
    """Every solid of the robot placed as the robot file's points ``points`` (6, 3) mm put it:
    the printed ``parts`` (:func:`robot_parts`), the link's ``terminations`` (proximal,
    distal), the servos, bearings and the tube, as named parts (material "rigid" for the printed
    ones, else "servo", "bearing", "tube"). The link's sheath and spine between the two
    terminations are left out (they bend; their geometry is the link's bundle)."""
    rd = derive_robot(spec)
    by = {
        p.name: p.solid if p.placement is None else _moved(np.linalg.inv(p.placement), p.solid) for p in parts
    }
    term = {p.name.rsplit("-", 1)[-1]: p.solid for p in terminations}
    lift = np.eye(4)
    lift[2, 3] = rd.base_floor  # joint 1's frame: its servo's bottom face on the floor
    j2 = joint2_frame(spec, rd, points)

    at = _moved

    up = np.eye(4)
    up[2, 3] = spec.base.height
    # the distal termination: its z (away from its face) the joint's +x, its x the joint's +z
    face = np.eye(4)
    face[:3, 0], face[:3, 1], face[:3, 2] = (0, 0, 1), (0, -1, 0), (1, 0, 0)
    face[:3, 3] = (rd.mount_plate[1], 0.0, rd.axis_height)
    tube_r = spec.parts.tube_diameter / 2
    x_far = rd.tube_end_x - rd.tube_length
    tube = _xcyl(tube_r, x_far, rd.tube_end_x, rd.axis_height).cut(
        _xcyl(tube_r - spec.parts.tube_wall, x_far - 1, rd.tube_end_x + 1, rd.axis_height)
    )
    tipm = np.eye(4)
    tipm[:3, 0], tipm[:3, 1], tipm[:3, 2] = (0, 0, 1), (0, -1, 0), (1, 0, 0)
    tipm[:3, 3] = (x_far - spec.parts.tip_thickness, 0.0, rd.axis_height)
    servo, bearing = servo_body(spec), bearing_body(spec, rd)
    placed = [
        ("base-plate", np.eye(4), by["base-plate"], "rigid"),
        ("base-housing", lift, by["base-housing"], "rigid"),
        ("base-servo", lift, servo, "servo"),
        ("base-bearing", lift, bearing, "bearing"),
        ("base-flange", lift, by["base-flange"], "rigid"),
        ("proximal-termination", up, term["proximal"], "rigid"),
        ("distal-termination", j2 @ face, term["distal"], "rigid"),
        ("distal-housing", j2, by["distal-housing"], "rigid"),
        ("distal-cover", j2, by["distal-cover"], "rigid"),
        ("distal-servo", j2, servo, "servo"),
        ("distal-bearing", j2, bearing, "bearing"),
        ("distal-end", j2, by["distal-end"], "rigid"),
        ("distal-tube", j2, tube, "tube"),
        ("distal-tip", j2 @ tipm, by["distal-tip"], "rigid"),
    ]
    return [Part(name, kind, kind, at(m, shape)) for name, m, shape, kind in placed]
