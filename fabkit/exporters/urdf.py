"""A robot description as URDF (ROS's Unified Robot Description Format, read by urdfdom's
``check_urdf``, Pinocchio, MoveIt, PyBullet and yourdfpy).

REP 103: metres, radians, right-handed. The meshes are fabkit's STL files in millimetres,
referenced by relative paths (``meshes/NAME.stl``) with ``scale="0.001 0.001 0.001"``; each
visual is also the body's collision geometry. Inertias are about the centre of mass, in the
link's axes (``<inertial><origin rpy="0 0 0">``). Numbers are written with every digit a double
holds (the shortest text that reads back as the same double), so a reader's forward kinematics
agrees with fabkit's to far below a micrometre.
"""

from __future__ import annotations

import math
from xml.sax.saxutils import quoteattr

import numpy as np

from fabkit.generators.robot_description import Body, RobotDescription, mesh_file
from fabkit.version import __version__

MM = 1e-3
"""Metres per millimetre: the description is in mm, the file in metres (REP 103)."""


def number(x: float) -> str:
    """The shortest text that reads back as the double ``x`` (no negative zero)."""
    return repr(float(x) + 0.0)


def numbers(values) -> str:
    return " ".join(number(x) for x in values)


def rpy(rotation: np.ndarray) -> tuple[float, float, float]:
    """URDF's roll, pitch, yaw (rad) of a rotation matrix R = Rz(yaw) Ry(pitch) Rx(roll).

    Yaw first, from the first column; roll and pitch then from M = Rz(-yaw) R = Ry(pitch) Rx(roll),
    whose entries they appear in with unit weight, so the angles give R back to a few 1e-16 even
    near pitch = +-90 deg (where the textbook atan2(r21, r22) for roll divides by cos(pitch))."""
    r = np.asarray(rotation, dtype=float)
    yaw = math.atan2(r[1, 0], r[0, 0])
    c, s = math.cos(yaw), math.sin(yaw)
    pitch = math.atan2(-r[2, 0], c * r[0, 0] + s * r[1, 0])
    roll = math.atan2(-(c * r[1, 2] - s * r[0, 2]), c * r[1, 1] - s * r[0, 1])
    return roll, pitch, yaw


def _origin(matrix: np.ndarray, indent: str) -> str:
    return f'{indent}<origin xyz="{numbers(matrix[:3, 3] * MM)}" rpy="{numbers(rpy(matrix[:3, :3]))}"/>\n'


def _inertial(body: Body) -> str:
    props = body.inertial
    i = props.inertia * MM * MM  # kg mm^2 -> kg m^2
    return (
        "    <inertial>\n"
        f'      <origin xyz="{numbers(props.centre * MM)}" rpy="0 0 0"/>\n'
        f'      <mass value="{number(props.mass)}"/>\n'
        f'      <inertia ixx="{number(i[0, 0])}" ixy="{number(i[0, 1])}" ixz="{number(i[0, 2])}" '
        f'iyy="{number(i[1, 1])}" iyz="{number(i[1, 2])}" izz="{number(i[2, 2])}"/>\n'
        "    </inertial>\n"
    )


def urdf_bytes(description: RobotDescription) -> bytes:
    """The URDF of ``description`` (UTF-8 XML); its meshes are ``description.mesh_files()``."""
    d = description
    out = ['<?xml version="1.0" encoding="utf-8"?>\n']
    out.append(f"<!-- written by fabkit {__version__} (fabkit robot urdf); docs/robot-description.md -->\n")
    for key, note in d.notes.items():
        out.append(f"<!-- {key}: {note.replace('--', '- -')} -->\n")
    out.append(f"<robot name={quoteattr(d.name)}>\n")
    seen: dict[str, tuple] = {}
    for body in d.bodies:
        for v in body.visuals:
            seen.setdefault(v.material.name, v.material.rgba)
    for name, rgba in seen.items():
        out.append(
            f'  <material name={quoteattr(name)}>\n    <color rgba="{numbers(rgba)}"/>\n  </material>\n'
        )
    for body in d.bodies:
        out.append(f"  <link name={quoteattr(body.name)}>\n")
        if body.solids:
            out.append(_inertial(body))
        for v in body.visuals:
            geometry = (
                "      <geometry>\n"
                f'        <mesh filename={quoteattr(mesh_file(d, body, v))} scale="0.001 0.001 0.001"/>\n'
                "      </geometry>\n"
            )
            out.append(f"    <visual name={quoteattr(v.name)}>\n" + _origin(np.eye(4), "      "))
            out.append(geometry + f"      <material name={quoteattr(v.material.name)}/>\n    </visual>\n")
            out.append(f"    <collision name={quoteattr(v.name)}>\n" + _origin(np.eye(4), "      "))
            out.append(geometry + "    </collision>\n")
        out.append("  </link>\n")
    for joint in d.joints:
        out.append(f"  <joint name={quoteattr(joint.name)} type={quoteattr(joint.kind)}>\n")
        out.append(
            f"    <parent link={quoteattr(joint.parent)}/>\n    <child link={quoteattr(joint.child)}/>\n"
        )
        out.append(_origin(joint.origin, "    "))
        if joint.kind != "fixed":
            out.append(f'    <axis xyz="{numbers(joint.axis)}"/>\n')
        out.append("  </joint>\n")
    out.append("</robot>\n")
    return "".join(out).encode("utf-8")
