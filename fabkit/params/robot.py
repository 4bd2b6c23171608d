"""The robot file (TOML): a malleable link's geometry and shape plus the robot's joint and
distal-link dimensions. The built-in default is the chapter's robot (a 550-700 mm link, 450 mm from
the distal joint axis to the end effector)."""

from __future__ import annotations

import json
import math
from pathlib import Path

from pydantic import Field

from fabkit.kinematics.link import CHAPTER_ROBOT_LINK, LinkGeometry, robot_points
from fabkit.params.load import ParameterError, read_toml, validate
from fabkit.params.model import Model, quantity


class RobotLink(Model):
    """The malleable link and the shape it is set to."""

    geometry: str = Field(default="builtin:chapter-robot", max_length=500)
    """Where the link geometry comes from: "builtin:chapter-robot", "preset:NAME" (a fabkit link
    design preset) or the path of a link-geometry.json written by fabkit build (relative to the
    robot file)."""
    length: quantity("mm", gt=0, le=20000) = 600.0
    """Length the link is set to, along its centre line."""
    bend_angle: quantity("deg", ge=-720, le=720) = 60.0
    """Angle the link is bent through, in the plane of the base axis."""
    twist: quantity("deg", ge=-360, le=360) = 30.0
    """Turn of the distal joint axis about the link's end tangent (0: in the bending plane)."""


class RobotBase(Model):
    """The base joint (joint 1, vertical)."""

    height: quantity("mm", ge=0, le=5000) = 60.0
    """From the base point P1 to where the link leaves the base joint, along the base axis."""
    axis_points: quantity("mm", gt=0, le=5000) = 100.0
    """Distance d12 between the two points P1, P2 that stand for the base axis."""
    offset: quantity("mm", gt=0, le=5000) = 100.0
    """Distance d01 of the offset point P0 (joint 1's zero) from P1."""


class RobotDistal(Model):
    """The distal joint (joint 2) and the rigid distal link."""

    joint_offset: quantity("mm", ge=0, le=5000) = 40.0
    """From the link's end to the distal joint axis, along the end tangent."""
    reach: quantity("mm", gt=0, le=20000) = 450.0
    """From the distal joint axis to the end effector (chapter: 450 mm)."""
    axis_points: quantity("mm", gt=0, le=5000) = 100.0
    """Distance d34 between the two points P3, P4 that stand for the distal axis."""


class RobotFile(Model):
    """A 2-DOF malleable robot."""

    link: RobotLink = RobotLink()
    base: RobotBase = RobotBase()
    distal: RobotDistal = RobotDistal()


def link_geometry_from_design(design, derived=None) -> LinkGeometry:
    """The hand-off: what the kinematics needs of a validated link design (``derived``: its
    derived quantities, when already computed)."""
    from fabkit.derived import derive

    d = derive(design) if derived is None else derived
    return LinkGeometry(
        diameter_mm=design.flaps.diameter, length_min_mm=d.length_min_mm,
        length_max_mm=d.length_max_mm, bend_angle_max_rad=math.radians(d.bend_angle_max_deg),
        min_bend_radius_mm=d.min_bend_radius_mm, name=design.meta.name)


def resolve_link_geometry(spec: str, base: Path | None) -> LinkGeometry:
    from fabkit.params.load import load_preset

    if spec == "builtin:chapter-robot":
        return CHAPTER_ROBOT_LINK
    if spec.startswith("preset:"):
        return link_geometry_from_design(load_preset(spec.removeprefix("preset:")))
    path = (base / spec) if base is not None and not Path(spec).is_absolute() else Path(spec)
    try:
        return LinkGeometry.from_dict(json.loads(path.read_text("utf-8")))
    except OSError as exc:
        raise ParameterError([f"link.geometry: cannot read {path} ({exc.strerror})"]) from None
    except (ValueError, TypeError, AttributeError) as exc:
        raise ParameterError([f"link.geometry: {path}: {exc}"]) from None


def robot_from_file(path: str | Path | None):
    """(MalleableRobot, RobotFile, LinkGeometry) from a robot file, or the built-in default."""
    from fabkit.kinematics.link import LinkShapeError
    from fabkit.kinematics.robot import MalleableRobot, RobotGeometryError

    data = read_toml(path) if path is not None else {}
    spec = validate(RobotFile, data, str(path or "builtin"))
    geometry = resolve_link_geometry(spec.link.geometry,
                                     Path(path).parent if path is not None else None)
    try:
        points = robot_points(
            geometry, length=spec.link.length, bend=math.radians(spec.link.bend_angle),
            twist=math.radians(spec.link.twist), base_height=spec.base.height,
            base_axis_points=spec.base.axis_points, base_offset=spec.base.offset,
            joint_offset=spec.distal.joint_offset, reach=spec.distal.reach,
            distal_axis_points=spec.distal.axis_points)
        return MalleableRobot.from_points(points), spec, geometry
    except (LinkShapeError, RobotGeometryError) as exc:
        raise ParameterError([str(exc)], str(path or "builtin")) from None
