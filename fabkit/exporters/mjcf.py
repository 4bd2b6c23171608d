"""A robot description as MJCF (MuJoCo's model format).

Metres and radians (``<compiler angle="radian">``), right-handed, +z up as fabkit's base frame.
Each body's frame is placed by ``pos`` and ``xyaxes`` (its x and y axes in the parent's frame,
written exactly, no angle conversion); the joints are unlimited hinges about the body's z, the
tool frame is the site ``tool0``; the meshes are the URDF's STL files (mm, ``scale`` 0.001).
The keyframe ``configured`` holds the joint values the robot is set to.
"""

from __future__ import annotations

from xml.sax.saxutils import quoteattr

import numpy as np

from fabkit.exporters.urdf import MM, number, numbers
from fabkit.generators.robot_description import Body, Joint, RobotDescription, mesh_file
from fabkit.version import __version__


def _place(matrix: np.ndarray) -> str:
    """``pos`` and ``xyaxes`` attributes of a frame (4, 4, mm) in its parent's."""
    axes = np.concatenate([matrix[:3, 0], matrix[:3, 1]])
    return f'pos="{numbers(matrix[:3, 3] * MM)}" xyaxes="{numbers(axes)}"'


def _body(d: RobotDescription, body: Body, joint: Joint | None, depth: int) -> list[str]:
    pad = "  " * depth
    out = []
    if body.solids:
        props = body.inertial
        i = props.inertia * MM * MM
        full = (i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2])
        out.append(
            f'{pad}  <inertial pos="{numbers(props.centre * MM)}" mass="{number(props.mass)}" '
            f'fullinertia="{numbers(full)}"/>\n'
        )
    if joint is not None:
        out.append(
            f'{pad}  <joint name={quoteattr(joint.name)} type="hinge" axis="{numbers(joint.axis)}"/>\n'
        )
    for v in body.visuals:
        mesh = _mesh_name(d, body, v.name)
        out.append(
            f'{pad}  <geom name={quoteattr(mesh)} type="mesh" mesh={quoteattr(mesh)} '
            f"material={quoteattr(v.material.name)}/>\n"
        )
    for child in d.joints:
        if child.parent != body.name:
            continue
        if child.kind == "fixed":
            out.append(f"{pad}  <site name={quoteattr(child.child)} {_place(child.origin)}/>\n")
            continue
        inner = _body(d, d.body(child.child), child, depth + 1)
        out += [
            f"{pad}  <body name={quoteattr(child.child)} {_place(child.origin)}>\n",
            *inner,
            f"{pad}  </body>\n",
        ]
    return out


def _mesh_name(d: RobotDescription, body: Body, visual: str) -> str:
    return f"{body.name}_{visual}"


def mjcf_bytes(description: RobotDescription) -> bytes:
    """The MJCF of ``description`` (UTF-8 XML); its meshes are ``description.mesh_files()``."""
    d = description
    out = [
        f"<!-- written by fabkit {__version__} (fabkit robot urdf, format mjcf); "
        "docs/robot-description.md -->\n"
    ]
    for key, note in d.notes.items():
        out.append(f"<!-- {key}: {note.replace('--', '- -')} -->\n")
    out.append(f'<mujoco model={quoteattr(d.name)}>\n  <compiler angle="radian"/>\n  <asset>\n')
    colours: dict[str, tuple] = {}
    for body in d.bodies:
        for v in body.visuals:
            out.append(
                f"    <mesh name={quoteattr(_mesh_name(d, body, v.name))} "
                f'file={quoteattr(mesh_file(d, body, v))} scale="0.001 0.001 0.001"/>\n'
            )
            colours.setdefault(v.material.name, v.material.rgba)
    for name, rgba in colours.items():
        out.append(f'    <material name={quoteattr(name)} rgba="{numbers(rgba)}"/>\n')
    out.append("  </asset>\n  <worldbody>\n")
    root = d.bodies[0]
    out.append(f"    <body name={quoteattr(root.name)}>\n")
    out += _body(d, root, None, 2)
    out.append("    </body>\n  </worldbody>\n")
    moving = [j.name for j in d.joints if j.kind != "fixed"]
    if all(name in d.configured for name in moving):
        qpos = numbers(d.configured[name] for name in moving)
        out.append(f'  <keyframe>\n    <key name="configured" qpos="{qpos}"/>\n  </keyframe>\n')
    out.append("</mujoco>\n")
    return "".join(out).encode("utf-8")
