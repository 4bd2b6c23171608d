"""The printed parts of the continuum robot as cadquery solids (mm): discs, spines, base, connector.

Pure geometry, nothing written: :func:`printed_parts` returns every part as the link's
:class:`~fabkit.generators.parts.Part` (its material kind, "rigid" PETG or "flexible" TPU, and the
number to print), for the bundle to export with :func:`fabkit.exporters.export` (STEP, 3MF, STL).
Frame as the model's: z along the spine, tendon 1 at +x.
"""

from __future__ import annotations

import math
from typing import Any

from fabkit.derived.continuum import derive_continuum, printed_counts
from fabkit.generators.parts import Part
from fabkit.params.continuum import ContinuumDesign


def _circle_points(radius: float, count: int, offset_deg: float = 0.0) -> list[tuple[float, float]]:
    return [
        (
            radius * math.cos(math.radians(offset_deg) + 2 * math.pi * k / count),
            radius * math.sin(math.radians(offset_deg) + 2 * math.pi * k / count),
        )
        for k in range(count)
    ]


def disc(design: ContinuumDesign) -> Any:
    """One disc: bore, tendon holes at tendons.radius, spine sockets at spines.radius."""
    import cadquery as cq

    d = design.discs
    body = cq.Workplane("XY").circle(d.diameter / 2).extrude(d.thickness)
    if d.bore > 0:
        body = body.faces(">Z").workplane().hole(d.bore)
    body = (
        body.faces(">Z")
        .workplane()
        .pushPoints(_circle_points(design.tendons.radius, design.tendons.count))
        .hole(d.tendon_hole_diameter)
    )
    body = (
        body.faces(">Z")
        .workplane()
        .pushPoints(_circle_points(design.spines.radius, design.spines.count, design.spines.angle_offset))
        .hole(d.socket_diameter)
    )
    return body.val()


def spine(design: ContinuumDesign) -> Any:
    """One TPU spine: a round rod through every disc (the rod length plus a disc thickness)."""
    import cadquery as cq

    length = derive_continuum(design).length_mm + design.discs.thickness
    return cq.Workplane("XY").circle(design.spines.section_diameter / 2).extrude(length).val()


def base(design: ContinuumDesign) -> Any:
    """The base plate: Teflon-tube sockets at the tendon radius (through holes the wire's size below
    them), blind spine sockets, the bore and the mounting bolt holes."""
    import cadquery as cq

    b, t = design.base, design.tendons
    plate = cq.Workplane("XY").circle(b.diameter / 2).extrude(b.thickness)
    if design.discs.bore > 0:
        plate = plate.faces(">Z").workplane().hole(design.discs.bore)
    tubes = _circle_points(t.radius, t.count)
    plate = plate.faces(">Z").workplane().pushPoints(tubes).hole(design.discs.tendon_hole_diameter)
    plate = (
        plate.faces("<Z")
        .workplane()
        .pushPoints([(x, -y) for x, y in tubes])
        .hole(t.tube_outer_diameter + 0.1, b.thickness * 0.6)
    )
    plate = (
        plate.faces(">Z")
        .workplane()
        .pushPoints(_circle_points(design.spines.radius, design.spines.count, design.spines.angle_offset))
        .hole(design.discs.socket_diameter, b.thickness * 0.6)
    )
    plate = (
        plate.faces(">Z")
        .workplane()
        .pushPoints(_circle_points(b.bolt_circle_diameter / 2, b.bolt_count, 45.0))
        .hole(b.bolt_diameter)
    )
    return plate.val()


def connector(design: ContinuumDesign) -> Any:
    """The tendon-to-lead-screw connector: a block with the lead-screw bore and the nut flange's
    screw holes, a slot for the cable seat and the M4 tensioner bolt along the tendon."""
    import cadquery as cq

    c = design.connector
    block = cq.Workplane("XY").box(c.length, c.width, c.height, centered=(True, True, False))
    nut_x = -c.length / 2 + c.nut_flange_diameter / 2 + design.printing.min_wall
    block = block.faces(">Z").workplane().center(nut_x, 0).hole(c.lead_screw_diameter + 0.3)
    screws = [(nut_x + x, y) for x, y in _circle_points(c.nut_bolt_circle / 2, 4, 45.0)]
    block = block.faces(">Z").workplane(centerOption="CenterOfBoundBox").pushPoints(screws).hole(3.2)
    seat_x = c.length / 2 - c.tensioner_travel / 2 - design.printing.min_wall
    slot = (
        cq.Workplane("XY")
        .box(
            c.tensioner_travel,
            c.tensioner_bolt + 2.0,
            c.height - 2 * design.printing.min_wall,
            centered=(True, True, False),
        )
        .translate((seat_x, 0, design.printing.min_wall))
    )
    block = block.cut(slot)
    bolt = (
        cq.Workplane("YZ")
        .circle((c.tensioner_bolt + 0.4) / 2)
        .extrude(c.length)
        .translate((-c.length / 2, 0, c.height / 2))
    )
    return block.cut(bolt).val()


def printed_parts(design: ContinuumDesign) -> list[Part]:
    """Every printed part of the robot with the number to print."""
    n = printed_counts(design)
    return [
        Part("disc", "spine disc (PETG)", "rigid", disc(design), n["disc"]),
        Part("base", "base plate with Teflon-tube sockets (PETG)", "rigid", base(design), n["base"]),
        Part("spine", "compressible spine (TPU)", "flexible", spine(design), n["spine"]),
        Part(
            "connector",
            "tendon-lead-screw connector with cable tensioner (PETG)",
            "rigid",
            connector(design),
            n["connector"],
        ),
    ]
